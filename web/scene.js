// SPDX-License-Identifier: MIT
// The 3D scene (three.js): the subject's body as the body model reports it,
// coloured by motion energy with intensities of red (DataView, thesis
// 3.4.2); the creatures of every animation engine in the frame (the bee with
// its wings, the graphical bodies of the direct, mirror and puppet mappings);
// the stage and the bee's circle. Z is up, centimetres, as in the frames.
import * as THREE from './lib/three.module.js';

const UP = new THREE.Vector3(0, 0, 1);
const Y = new THREE.Vector3(0, 1, 0);
const GREY = new THREE.Color(0.74, 0.75, 0.78);
const STALE = new THREE.Color(0.55, 0.55, 0.58);
/// Where the subject is drawn: beside the stage, its first torso centre
/// moved to (0, SUBJECT_SIDE_CM, SUBJECT_TORSO_CM) (the body model's origin is
/// the transmitter, at mid-torso height).
const SUBJECT_SIDE_CM = -280;
const SUBJECT_TORSO_CM = 115;
/// The bee is drawn this many times its size (angles unchanged).
const BEE_SCALE = 4;
/// What the camera frames, in stage cm ([x, y]): the subject's outstretched
/// far arm (y ≈ SUBJECT_SIDE_CM − 95, x ≈ 0) and the bee's wing on the near
/// right of its 150 cm circle; half the height from the hands to above the
/// head; the share of the width they may use.
const FRAME_LEFT_CM = [0, SUBJECT_SIDE_CM - 95];
const FRAME_RIGHT_CM = [150, 185];
const FRAME_HALF_HEIGHT_CM = 110;
const FRAME_MARGIN = 0.92;
/// The animation engine camera's default distance (docs/director.md § Frames).
const ENGINE_DISTANCE_CM = 600;

/// Grey at 0, pure red at 1: the colour of a segment of energy e.
export function energyColor(e, out = new THREE.Color()) {
  const k = Math.min(1, Math.max(0, e || 0));
  return out.setRGB(GREY.r + (1 - GREY.r) * k, GREY.g * (1 - k), GREY.b * (1 - k));
}

/// A cylinder from `from` to `to` (arrays, cm) of radius r.
function placeCylinder(mesh, from, to, r) {
  const a = new THREE.Vector3(...from);
  const b = new THREE.Vector3(...to);
  const d = b.clone().sub(a);
  const len = d.length();
  mesh.position.copy(a).addScaledVector(d, 0.5);
  if (len > 1e-6) mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(len));
  mesh.scale.set(r, Math.max(len, 1e-3), r);
}

/// The world direction a placed cylinder points along (its local +Y).
function axisOf(mesh) {
  return Y.clone().applyQuaternion(mesh.quaternion);
}

function degreesBetween(u, v) {
  const c = u.dot(v) / (u.length() * v.length());
  return THREE.MathUtils.radToDeg(Math.acos(Math.min(1, Math.max(-1, c))));
}

export class Scene {
  constructor(container) {
    this.container = container;
    // No multisampling: where WebGL is software (headless, no GPU) it would
    // cost more than the rest of the page.
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdfe4ea);
    this.camera = new THREE.PerspectiveCamera(45, 1, 5, 5000);
    this.camera.up.copy(UP);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(300, 200, 600);
    this.scene.add(sun);
    this.cylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
    this.sphere = new THREE.SphereGeometry(1, 16, 12);
    this.box = new THREE.BoxGeometry(1, 1, 1);
    this.addStage();
    this.subject = new THREE.Group();
    this.subjectMeshes = new Map();
    this.scene.add(this.subject);
    this.subjectOffset = null;
    this.creatures = new Map();  // name -> {group, kind, meshes: Map}
    this.gaze = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
      new THREE.LineBasicMaterial({ color: 0xe0a100 }));
    this.subject.add(this.gaze);
    this.head = new THREE.Mesh(this.sphere, new THREE.MeshStandardMaterial({ color: GREY }));
    this.nose = new THREE.Mesh(this.sphere, new THREE.MeshStandardMaterial({ color: 0x8a8f99 }));
    this.subject.add(this.head, this.nose);
    // What the tests read back: the scene as drawn.
    this.drawn = { shoulderDeg: { left: null, right: null }, wingDeg: { left: null, right: null },
                   colors: {}, subjectSegments: 0, creatures: [] };
    // The camera follows the animation engine's camera unless the user drags.
    this.orbit = { azimuth: 0, elevation: 20, distance: 600, target: [0, 0, 100], user: false };
    this.bindMouse();
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  addStage() {
    const grid = new THREE.GridHelper(1200, 24, 0x9aa3ad, 0xc4cad1);
    grid.rotation.x = Math.PI / 2;  // into the XY plane (Z up)
    this.scene.add(grid);
    const circle = [];
    for (let i = 0; i <= 96; ++i) {
      const a = (i / 96) * Math.PI * 2;
      circle.push(new THREE.Vector3(150 * Math.cos(a), 150 * Math.sin(a), 100));
    }
    this.scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(circle),
                                  new THREE.LineDashedMaterial({ color: 0x9aa3ad })));
  }

  bindMouse() {
    const el = this.renderer.domElement;
    let last = null;
    el.addEventListener('pointerdown', (e) => { last = [e.clientX, e.clientY]; this.orbit.user = true; });
    window.addEventListener('pointerup', () => { last = null; });
    window.addEventListener('pointermove', (e) => {
      if (!last) return;
      this.orbit.azimuth -= (e.clientX - last[0]) * 0.4;
      this.orbit.elevation = Math.min(85, Math.max(-5, this.orbit.elevation + (e.clientY - last[1]) * 0.3));
      last = [e.clientX, e.clientY];
      this.cameraMoved = true;
    });
    el.addEventListener('wheel', (e) => {
      this.orbit.user = true;
      this.orbit.distance = Math.min(3000, Math.max(100, this.orbit.distance * (e.deltaY > 0 ? 1.1 : 0.9)));
      this.cameraMoved = true;
      e.preventDefault();
    }, { passive: false });
    el.addEventListener('dblclick', () => { this.orbit.user = false; this.cameraMoved = true; });
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.cameraMoved = true;
  }

  mesh(map, group, name, geometry) {
    let m = map.get(name);
    if (!m) {
      m = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color: GREY, roughness: 0.7 }));
      m.name = name;
      map.set(name, m);
      group.add(m);
    }
    m.visible = true;
    return m;
  }

  /// The subject from a frame's `subject` (positions in the body model's
  /// world frame, moved beside the stage).
  drawSubject(subject) {
    if (!subject) {
      this.subject.visible = false;
      return;
    }
    this.subject.visible = true;
    const spine = subject.segments.find((s) => s.name === 'spine');
    if (!this.subjectOffset && spine) {
      this.subjectOffset = new THREE.Vector3(-spine.from[0], SUBJECT_SIDE_CM - spine.from[1],
                                             SUBJECT_TORSO_CM - spine.from[2]);
      this.subject.position.copy(this.subjectOffset);
    }
    const seen = new Set();
    const colors = {};
    for (const s of subject.segments) {
      seen.add(s.name);
      if (s.name === 'head') continue;  // drawn as a head below
      const m = this.mesh(this.subjectMeshes, this.subject, s.name, this.cylinder);
      placeCylinder(m, s.from, s.to, s.r);
      if (s.stale) m.material.color.copy(STALE);
      else energyColor(s.energy, m.material.color);
      // The red intensity as drawn, read back from the material.
      colors[s.name] = s.stale ? 0 : 1 - m.material.color.g / GREY.g;
    }
    for (const [name, m] of this.subjectMeshes) if (!seen.has(name)) m.visible = false;
    const head = subject.segments.find((s) => s.name === 'head');
    this.head.visible = !!head;
    this.nose.visible = !!head;
    if (head) {
      const top = new THREE.Vector3(...head.to);
      const up = new THREE.Vector3(...subject.head.up);
      const face = new THREE.Vector3(...subject.head.normal);
      this.head.position.copy(top).addScaledVector(up, -11);
      this.head.scale.set(9.5, 9.5, 12);
      this.head.quaternion.setFromUnitVectors(UP, up.clone().normalize());
      this.nose.position.copy(this.head.position).addScaledVector(face, 9.5);
      this.nose.scale.set(2, 2, 2);
    }
    if (subject.gaze) {
      const from = new THREE.Vector3(...subject.gaze.from);
      const to = from.clone().addScaledVector(new THREE.Vector3(...subject.gaze.dir), 150);
      this.gaze.geometry.setFromPoints([from, to]);
      this.gaze.visible = true;
    } else {
      this.gaze.visible = false;
    }
    // The shoulder elevation as drawn: the upper arm's angle from hanging
    // down the spine.
    const spineMesh = this.subjectMeshes.get('spine');
    for (const side of ['left', 'right']) {
      const arm = this.subjectMeshes.get(side + '.upperarm');
      this.drawn.shoulderDeg[side] =
        spineMesh && arm && arm.visible && spineMesh.visible
          ? degreesBetween(axisOf(arm), axisOf(spineMesh).negate()) : null;
    }
    this.drawn.colors = colors;
    this.drawn.subjectSegments = subject.segments.length;
  }

  /// Every creature of every animation engine in the frame.
  drawStages(stages) {
    const seen = new Set();
    const drawnCreatures = [];
    for (const stage of stages || []) {
      if (stage.camera && !this.orbit.user) {
        this.orbit.azimuth = stage.camera.azimuth;
        this.orbit.elevation = stage.camera.elevation;
        this.orbit.distance = stage.camera.distance;
        this.orbit.target = stage.camera.target;
      }
      for (const c of stage.creatures || []) {
        seen.add(c.name);
        const entry = this.creature(c);
        entry.group.visible = c.visible;
        if (c.visible) drawnCreatures.push(c.name);
        if (c.kind === 'bee') this.drawBee(entry, c);
        else this.drawBody(entry, c);
      }
    }
    for (const [name, entry] of this.creatures) if (!seen.has(name)) entry.group.visible = false;
    this.drawn.creatures = drawnCreatures;
  }

  creature(c) {
    let entry = this.creatures.get(c.name);
    if (!entry) {
      entry = { group: new THREE.Group(), kind: c.kind, meshes: new Map() };
      this.creatures.set(c.name, entry);
      this.scene.add(entry.group);
    }
    return entry;
  }

  drawBody(entry, c) {
    for (const s of c.segments) {
      const eye = s.name.endsWith('.eye');
      const m = this.mesh(entry.meshes, entry.group, s.name, eye ? this.sphere : this.cylinder);
      if (eye) {
        m.position.set(...s.joint);
        m.scale.set(1.6, 1.6, 1.6);
      } else {
        const r = s.name === 'trunk' ? 9 : s.name === 'head' ? 8 : s.name.includes('thumb') ? 1.2 : 3.5;
        placeCylinder(m, s.joint, s.end, r);
      }
      energyColor(s.color, m.material.color);
    }
  }

  drawBee(entry, c) {
    const body = c.segments.find((s) => s.name === 'body');
    if (!body) return;
    // The bee is 10 cm across the wings: drawn BEE_SCALE times its size
    // about its body's joint, so it can be seen from the camera's distance.
    // Angles are unchanged.
    const origin = new THREE.Vector3(...body.joint);
    const at = (p) => new THREE.Vector3(...p).sub(origin).multiplyScalar(BEE_SCALE).add(origin);
    for (const s of c.segments) {
      const isWing = s.name.endsWith('wing');
      const m = this.mesh(entry.meshes, entry.group, s.name, isWing ? this.box : this.sphere);
      const q = new THREE.Quaternion(s.q[1], s.q[2], s.q[3], s.q[0]);
      const a = at(s.joint);
      const b = at(s.end);
      m.quaternion.copy(q);
      if (isWing) {
        // A flat wing from the joint to the end of its bone: the bone's
        // direction in the wing's own frame, its length, 6 cm wide.
        const len = Math.max(1e-3, a.distanceTo(b));
        const local = b.clone().sub(a).applyQuaternion(q.clone().invert()).normalize();
        m.position.copy(a).lerp(b, 0.5);
        const across = (k) => BEE_SCALE * 6 * (1 - Math.abs(k));
        m.scale.set(Math.abs(local.x) * len + across(local.x), Math.abs(local.y) * len + across(local.y),
                    BEE_SCALE * 0.3);
        m.material.color.set(0xb9d7f0);
        m.material.transparent = true;
        m.material.opacity = 0.85;
        m.userData.bone = local;
      } else if (s.name === 'body') {
        m.position.copy(a).lerp(b, 0.5);
        m.scale.set(BEE_SCALE * 3.6 * s.scale[0], BEE_SCALE * 2.3 * s.scale[1], BEE_SCALE * 2.3 * s.scale[2]);
        m.material.color.set(0xe8b830);
      } else {
        m.position.copy(a).lerp(b, 0.5);
        m.scale.set(BEE_SCALE * 1.8, BEE_SCALE * 1.8, BEE_SCALE * 1.8);
        m.material.color.set(0x3b3b3b);
      }
    }
    // The wing angle as drawn: the drawn wing's bone against the bee
    // body's horizontal plane (positive raised).
    const bodyMesh = entry.meshes.get('body');
    for (const side of ['left', 'right']) {
      const wing = entry.meshes.get(side + '.wing');
      if (!wing || !bodyMesh || !wing.userData.bone) {
        this.drawn.wingDeg[side] = null;
        continue;
      }
      const dir = wing.userData.bone.clone().applyQuaternion(wing.quaternion).normalize();
      const up = UP.clone().applyQuaternion(bodyMesh.quaternion).normalize();
      this.drawn.wingDeg[side] = THREE.MathUtils.radToDeg(Math.asin(Math.min(1, Math.max(-1, dir.dot(up)))));
    }
  }

  render() {
    const o = this.orbit;
    const az = THREE.MathUtils.degToRad(o.azimuth);
    const el = THREE.MathUtils.degToRad(o.elevation);
    const t = new THREE.Vector3(...o.target);
    // The stage and the subject beside it both in view, as large as the
    // window allows: seen from the engine camera's side (azimuth 0), the
    // subject's far arm and the bee on the near side of its circle are the
    // extremes; the camera sits where both just fit the width (perspective
    // makes the near bee look wider), from farther when the engine camera
    // is farther than its default ("animate the view" and zooms still act).
    const vHalf = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const k = Math.tan(vHalf) * this.camera.aspect * FRAME_MARGIN;
    const [lx, ly] = FRAME_LEFT_CM, [rx, ry] = FRAME_RIGHT_CM;
    const depth = Math.max(((ry - ly) / k + lx + rx) / 2,
                           FRAME_HALF_HEIGHT_CM / (Math.tan(vHalf) * FRAME_MARGIN));
    const d = (depth / Math.cos(el)) * (o.distance / ENGINE_DISTANCE_CM);
    const look = new THREE.Vector3(t.x, ly + k * (depth - lx), t.z);
    this.camera.position.set(look.x + d * Math.cos(el) * Math.cos(az),
                             look.y + d * Math.cos(el) * Math.sin(az),
                             look.z + d * Math.sin(el));
    this.camera.lookAt(look);
    this.renderer.render(this.scene, this.camera);
  }
}
