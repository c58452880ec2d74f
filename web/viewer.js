// SPDX-License-Identifier: MIT
// The viewer page: one client of the frame stream (docs/viewer-stream.md).
// It draws the newest frame on every animation frame of the browser, keeps
// bounded windows of what it plots, sends typed utterances and DataView's
// controls, and exposes what it shows as window.directorViewer for tests and
// for anyone at the console.
import { Scene } from './scene.js';
import { Plots } from './plots.js';

const PROTOCOL = 'director-viewer';
const VERSION = 1;
const $ = (id) => document.getElementById(id);

const scene = new Scene($('scene'));
const plots = new Plots({ energyEl: $('energy-plot'), rateEl: $('rate-plot'), stripCanvas: $('strip') });

/// The page's state, read by tests (through the DevTools protocol) and
/// usable from the console.
const viewer = {
  protocol: PROTOCOL,
  hello: null,
  mode: null,
  connected: false,
  latest: null,          // the newest frame message
  drawnFrame: null,      // the frame the scene shows (drawnPosition: its DataView position)
  framesReceived: 0,
  framesDrawn: 0,
  arrivals: [],          // performance.now() of the last 600 frames
  status: null,
  dataview: null,
  track: null,           // DataView: the whole recording under the selected model
  events: [],            // the last 500 strip events
  replies: [],           // the last 100 replies
  errors: [],            // protocol problems the page noticed
  drawn: scene.drawn,    // the scene as drawn: shoulderDeg, wingDeg, colors, creatures
  nextId: 1,
  /// Frames received per second over the last `ms` milliseconds.
  rate(ms = 2000) {
    const now = performance.now();
    const n = this.arrivals.filter((t) => t >= now - ms).length;
    return (n * 1000) / ms;
  },
  /// Sends a request; resolves with its reply.
  request(message) {
    const id = this.nextId++;
    send({ ...message, id });
    return this.waitFor(() => this.replies.find((r) => r.id === id), 5000);
  },
  /// Resolves with the first truthy value of `predicate()`, checked after
  /// every message and every drawn frame; rejects after `timeoutMs`.
  waitFor(predicate, timeoutMs = 5000) {
    return new Promise((resolve, reject) => {
      const check = () => {
        let v;
        try { v = predicate(); } catch (e) { v = undefined; }
        if (v) {
          waiters.delete(check);
          clearTimeout(timer);
          resolve(v);
        }
      };
      const timer = setTimeout(() => {
        waiters.delete(check);
        reject(new Error('waitFor: timed out after ' + timeoutMs + ' ms'));
      }, timeoutMs);
      waiters.add(check);
      check();
    });
  },
};
const waiters = new Set();
window.directorViewer = viewer;

function notify() {
  for (const w of [...waiters]) w();
}

let socket = null;
let reconnectTimer = null;

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

function connect() {
  socket = new WebSocket(`ws://${location.host}/stream`);
  socket.addEventListener('open', () => {
    viewer.connected = true;
    setConnection('connected');
  });
  socket.addEventListener('message', (e) => {
    let m;
    try {
      m = JSON.parse(e.data);
    } catch (err) {
      viewer.errors.push('not JSON: ' + String(e.data).slice(0, 80));
      return;
    }
    handle(m);
    notify();
  });
  socket.addEventListener('close', () => {
    viewer.connected = false;
    setConnection('disconnected, reconnecting…', true);
    clearTimeout(reconnectTimer);
    reconnectTimer = setTimeout(connect, 1000);
  });
}

function setConnection(text, down = false) {
  const el = $('connection');
  el.textContent = text;
  el.classList.toggle('down', down);
}

function handle(m) {
  switch (m.type) {
    case 'hello':
      if (m.protocol !== PROTOCOL || m.version !== VERSION) {
        viewer.errors.push(`server speaks ${m.protocol} v${m.version}, the page ${PROTOCOL} v${VERSION}`);
      }
      viewer.hello = m;
      viewer.mode = m.mode;
      $('title').textContent = (m.mode === 'dataview' ? 'DataView: ' : 'Director: ') + m.title;
      document.title = $('title').textContent;
      $('player').hidden = m.mode !== 'dataview';
      // A recording takes no speech and has no devices.
      $('speech').hidden = m.mode === 'dataview';
      for (const id of ['rate-title', 'rate-plot']) $(id).hidden = m.mode === 'dataview';
      if (m.mode === 'dataview') $('status').textContent = 'a recording: no devices';
      break;
    case 'frame':
      viewer.latest = m;
      viewer.framesReceived++;
      viewer.arrivals.push(performance.now());
      if (viewer.arrivals.length > 600) viewer.arrivals.shift();
      plots.addEnergy(m.position ?? m.t, m.energy, { rewind: m.position !== undefined });
      if (m.energy) $('energy-model').textContent = `(${m.energy.model}, threshold ${m.energy.threshold})`;
      break;
    case 'status':
      viewer.status = m;
      showStatus(m);
      plots.addStatus(m);
      break;
    case 'event':
      viewer.events.push(m);
      if (viewer.events.length > 500) viewer.events.shift();
      if (m.kind === 'segment') plots.addSegment(m);
      else plots.addStrip(m);
      logEvent(m);
      break;
    case 'dataview':
      viewer.dataview = m;
      showPlayer(m);
      break;
    case 'track':
      viewer.track = m;
      plots.setTrack(m);
      break;
    case 'reply':
      viewer.replies.push(m);
      if (viewer.replies.length > 100) viewer.replies.shift();
      if (m.request === 'utterance') {
        const el = $('speech-reply');
        el.textContent = m.ok ? 'sent' : m.reason;
        el.classList.toggle('error', !m.ok);
      } else if (!m.ok) {
        viewer.errors.push(m.reason);
      }
      break;
    default:
      viewer.errors.push('unknown message type ' + m.type);
  }
}

function showStatus(m) {
  const el = $('status');
  el.textContent = '';
  for (const d of m.devices) {
    const span = document.createElement('span');
    span.textContent =
      `${d.name}: ${d.state || '-'} ${d.rateHz.toFixed(1)} Hz, lost ${d.lost}, resyncs ${d.resyncs}, resets ${d.resets}   `;
    if (d.stale) span.classList.add('stale');
    el.appendChild(span);
  }
  if (!m.devices.length) el.textContent = 'no devices';
}

function logEvent(m) {
  const li = document.createElement('li');
  li.className = m.kind;
  const what = m.kind === 'command' ? `${m.text}  → ${m.reply}`
    : m.kind === 'decision' ? `${m.decision}${m.rule ? ' ' + m.rule : ''}: ${m.text}`
    : m.text;
  li.textContent = `${m.kind.padEnd(9)} ${what}`;
  const log = $('log');
  log.prepend(li);
  while (log.children.length > 60) log.lastChild.remove();
}

// --- the text box ---------------------------------------------------------
$('speech').addEventListener('submit', (e) => {
  e.preventDefault();
  const input = $('utterance');
  const text = input.value.trim();
  if (!text) return;
  send({ type: 'utterance', text, id: viewer.nextId++ });
  input.value = '';
});

// --- DataView's player ------------------------------------------------------
let seeking = false;
function showPlayer(s) {
  $('play').textContent = s.playing ? 'Pause' : 'Play';
  const seek = $('seek');
  seek.max = String(s.duration);
  if (!seeking) seek.value = String(s.position);
  $('position').textContent = `${s.position.toFixed(2)} / ${s.duration.toFixed(2)} s`;
  $('speed').value = String(s.speed);
  $('loop').checked = s.loop;
  $('model').value = s.model;
}
$('play').addEventListener('click', () => {
  send({ type: viewer.dataview && viewer.dataview.playing ? 'pause' : 'play', id: viewer.nextId++ });
});
$('seek').addEventListener('input', () => {
  seeking = true;
  send({ type: 'seek', position: Number($('seek').value), id: viewer.nextId++ });
});
$('seek').addEventListener('change', () => {
  seeking = false;
  send({ type: 'seek', position: Number($('seek').value), id: viewer.nextId++ });
});
$('speed').addEventListener('change', () => {
  send({ type: 'speed', factor: Number($('speed').value), id: viewer.nextId++ });
});
$('loop').addEventListener('change', () => {
  send({ type: 'loop', on: $('loop').checked, id: viewer.nextId++ });
});
$('model').addEventListener('change', () => {
  send({ type: 'model', name: $('model').value, id: viewer.nextId++ });
});

// --- drawing ----------------------------------------------------------------
let drawnSeq = null;
let renderedSeq = null;
let lastPlot = 0;
function animate(now) {
  requestAnimationFrame(animate);
  const m = viewer.latest;
  if (m && m.seq !== drawnSeq) {
    drawnSeq = m.seq;
    scene.drawSubject(m.subject);
    scene.drawStages(m.stages);
    viewer.framesDrawn++;
    viewer.drawnFrame = m;
    viewer.drawnSeq = m.seq;
    viewer.drawnPosition = m.position;
    if (viewer.dataview && m.position !== undefined) {
      $('position').textContent = `${m.position.toFixed(2)} / ${viewer.dataview.duration.toFixed(2)} s`;
      if (!seeking) $('seek').value = String(m.position);
    }
  }
  if (now - lastPlot > 100) {
    lastPlot = now;
    plots.redraw();
  }
  // Render only what changed: a new frame, or the camera moved by hand.
  if (drawnSeq !== renderedSeq || scene.cameraMoved) {
    renderedSeq = drawnSeq;
    scene.cameraMoved = false;
    scene.render();
  }
  notify();
}

connect();
requestAnimationFrame(animate);
