// SPDX-License-Identifier: MIT
// The live plots (uPlot): the four joint-pair streams with the threshold
// and the kept segments, each device's delivered rate, and the strip of
// utterances, segments and bee commands on the same time axis as the
// streams. Every buffer is bounded (a window of seconds).
import uPlot from './lib/uPlot.esm.js';

export const PAIRS = ['shoulder', 'elbow', 'wrist', 'finger'];
const PAIR_COLORS = { shoulder: '#c0392b', elbow: '#d68910', wrist: '#1f77b4', finger: '#2e8b57' };
/// The energy plot's floor (log scale).
const FLOOR = 0.01;
const DEVICE_COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f'];

/// A ring of samples: times and one array per series, at most `max` long.
class Window {
  constructor(series, max) {
    this.max = max;
    this.data = [[], ...series.map(() => [])];
  }
  push(t, values) {
    this.data[0].push(t);
    values.forEach((v, i) => this.data[i + 1].push(v));
    if (this.data[0].length > this.max) for (const a of this.data) a.shift();
  }
  trimBefore(t) {
    while (this.data[0].length && this.data[0][0] < t) for (const a of this.data) a.shift();
  }
  clear() {
    for (const a of this.data) a.length = 0;
  }
}

function sizeOf(el, height) {
  return { width: Math.max(200, el.clientWidth), height };
}

export class Plots {
  constructor({ energyEl, rateEl, stripCanvas, windowS = 20 }) {
    this.windowS = windowS;
    this.energyEl = energyEl;
    this.rateEl = rateEl;
    this.strip = stripCanvas;
    this.energy = new Window([...PAIRS, 'threshold'], 60 * 120);
    this.segments = [];   // {start, end, pair}
    this.track = false;   // DataView: the whole recording is plotted
    this.cursor = null;   // DataView: the position
    this.open = null;     // {pair, since}
    this.strips = [];     // events: {kind, t, start, end, text, pair}
    this.devices = [];
    this.rates = null;
    this.threshold = 20;
    this.origin = null;   // live: the first frame's t, so axes start near 0
    this.dirty = false;
    this.makeEnergyPlot();
    new ResizeObserver(() => this.resize()).observe(energyEl);
  }

  /// Seconds on the plots' axis from a stream time.
  x(t) {
    return this.origin === null ? t : t - this.origin;
  }

  makeEnergyPlot() {
    const plots = this;
    const opts = {
      ...sizeOf(this.energyEl, 170),
      legend: { show: true, live: false },
      cursor: { show: false },
      // Log energy: the threshold (20 units) and a flap (hundreds) on one
      // plot. Values below FLOOR are drawn at it.
      scales: { x: { time: false },
                y: { distr: 3, log: 10,
                     range: (u, lo, hi) => [FLOOR, Math.max(hi * 1.5, plots.threshold * 10)] } },
      axes: [{ size: 24 }, { size: 40 }],
      series: [
        {},
        ...PAIRS.map((p) => ({ label: p, stroke: PAIR_COLORS[p], width: 1.5, points: { show: false } })),
        { label: 'threshold', stroke: '#555', dash: [6, 4], width: 1, points: { show: false } },
      ],
      hooks: {
        // Kept segments (and the open one) as bands behind the streams;
        // DataView's position as a line over them.
        drawClear: [(u) => plots.drawSegments(u)],
        draw: [(u) => plots.drawCursor(u)],
      },
    };
    this.energyPlot = new uPlot(opts, this.energy.data, this.energyEl);
  }

  drawCursor(u) {
    if (this.cursor === null || this.cursor === undefined) return;
    const x = u.valToPos(this.x(this.cursor), 'x', true);
    if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) return;
    u.ctx.fillStyle = '#26303b';
    u.ctx.fillRect(x - 1, u.bbox.top, 2, u.bbox.height);
  }

  drawSegments(u) {
    const ctx = u.ctx;
    const top = u.bbox.top;
    const h = u.bbox.height;
    const band = (start, end, pair, alpha) => {
      const x0 = u.valToPos(this.x(start), 'x', true);
      const x1 = u.valToPos(this.x(end), 'x', true);
      if (x1 < u.bbox.left || x0 > u.bbox.left + u.bbox.width) return;
      ctx.fillStyle = PAIR_COLORS[pair] || '#888';
      ctx.globalAlpha = alpha;
      ctx.fillRect(Math.max(x0, u.bbox.left), top, Math.max(1, x1 - Math.max(x0, u.bbox.left)), h);
      ctx.globalAlpha = 1;
    };
    for (const s of this.segments) band(s.start, s.end, s.pair, 0.14);
    const last = this.energy.data[0].length ? this.energy.data[0][this.energy.data[0].length - 1] : null;
    if (this.open && last !== null) band(this.open.since, last + (this.origin ?? 0), this.open.pair, 0.08);
  }

  /// DataView: the whole recording under one model; the plot then shows it
  /// all, with the position as a cursor.
  setTrack(track) {
    this.track = true;
    this.origin = 0;
    this.threshold = track.threshold;
    const data = [track.t, ...PAIRS.map((p) => track.streams[p].map((v) => Math.max(FLOOR, v))),
                  track.t.map(() => track.threshold)];
    this.energy.data = data;
    this.setSegments(track.segments);
    this.energyPlot.setData(data);
  }

  /// One frame's energy block (live), or DataView's position.
  addEnergy(t, energy, { rewind = false } = {}) {
    if (!energy) return;
    if (this.track) {
      this.cursor = t;
      this.open = null;
      this.dirty = true;
      return;
    }
    if (this.origin === null && !rewind) this.origin = t;
    if (rewind) this.origin = 0;
    const x = this.x(t);
    const data = this.energy.data[0];
    // DataView can jump backwards (seek, loop): start the window again.
    if (data.length && x < data[data.length - 1]) this.energy.clear();
    this.threshold = energy.threshold;
    this.energy.push(x, [...PAIRS.map((p) => Math.max(FLOOR, energy.streams[p])), energy.threshold]);
    this.energy.trimBefore(x - this.windowS);
    this.open = energy.open;
    this.now = x;
    this.dirty = true;
  }

  addSegment(s) {
    this.segments.push({ start: s.start, end: s.end, pair: s.pair });
    if (this.segments.length > 200) this.segments.shift();
    this.dirty = true;
  }

  setSegments(list) {
    this.segments = list.map((s) => ({ start: s.start, end: s.end, pair: s.pair }));
    this.dirty = true;
  }

  addStrip(e) {
    this.strips.push(e);
    if (this.strips.length > 300) this.strips.shift();
    this.dirty = true;
  }

  /// A status message: one series per device, delivered records per second.
  addStatus(status) {
    const names = status.devices.map((d) => d.name);
    if (!this.rates || names.join() !== this.devices.join()) {
      this.devices = names;
      this.rates = new Window(names, 600);
      this.rateEl.textContent = '';
      this.ratePlot = new uPlot({
        ...sizeOf(this.rateEl, 130),
        legend: { show: true, live: false },
        cursor: { show: false },
        scales: { x: { time: false }, y: { range: (u, lo, hi) => [0, Math.max(10, hi * 1.15)] } },
        axes: [{ size: 24 }, { size: 40 }],
        series: [{}, ...names.map((n, i) => ({
          label: n, stroke: DEVICE_COLORS[i % DEVICE_COLORS.length], width: 1.5, points: { show: false } }))],
      }, this.rates.data, this.rateEl);
    }
    if (this.origin === null) this.origin = status.t;
    const x = this.x(status.t);
    this.rates.push(x, status.devices.map((d) => d.rateHz));
    this.rates.trimBefore(x - 120);
    this.ratePlot.setData(this.rates.data);
  }

  resize() {
    this.energyPlot.setSize(sizeOf(this.energyEl, 170));
    if (this.ratePlot) this.ratePlot.setSize(sizeOf(this.rateEl, 130));
    this.dirty = true;
  }

  /// Redraws what changed (called a few times a second, not per frame).
  redraw() {
    if (!this.dirty) return;
    this.dirty = false;
    if (this.track) this.energyPlot.redraw(false, false);
    else this.energyPlot.setData(this.energy.data);
    this.drawStrip();
  }

  /// Three lanes on the energy plot's time axis: utterances, segments,
  /// bee commands.
  drawStrip() {
    const c = this.strip;
    const w = (c.width = Math.max(200, c.clientWidth));
    const h = c.height;
    const ctx = c.getContext('2d');
    ctx.clearRect(0, 0, w, h);
    const u = this.energyPlot;
    const x0 = u.scales.x.min;
    const x1 = u.scales.x.max;
    if (x0 === undefined || x1 === undefined || x1 <= x0) return;
    const left = u.bbox.left / (window.devicePixelRatio || 1);
    const width = u.bbox.width / (window.devicePixelRatio || 1);
    const px = (t) => left + ((this.x(t) - x0) / (x1 - x0)) * width;
    const lanes = { utterance: 0, segment: 1, command: 2 };
    const laneH = h / 3;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'middle';
    ctx.fillStyle = '#59636e';
    ctx.fillText('speech', 2, laneH * 0.5);
    ctx.fillText('segments', 2, laneH * 1.5);
    ctx.fillText('bee', 2, laneH * 2.5);
    // Segments come from the segment list (live: the segment events).
    const items = [...this.strips.filter((e) => e.kind !== 'segment'),
                   ...this.segments.map((s) => ({ kind: 'segment', ...s, text: s.pair }))];
    for (const e of items) {
      const lane = lanes[e.kind];
      if (lane === undefined) continue;
      const y = laneH * lane + 3;
      if (e.kind === 'command') {
        const x = px(e.t);
        if (x < left || x > left + width) continue;
        ctx.fillStyle = '#0b6b3a';
        ctx.fillRect(x, y, 2, laneH - 6);
        ctx.fillText(e.text, x + 4, y + (laneH - 6) / 2);
      } else {
        const a = Math.max(left, px(e.start));
        const b = Math.min(left + width, px(e.end));
        if (b < left || a > left + width) continue;
        ctx.fillStyle = e.kind === 'utterance' ? '#c9dcf5' : (PAIR_COLORS[e.pair] || '#888') + '55';
        ctx.fillRect(a, y, Math.max(2, b - a), laneH - 6);
        ctx.fillStyle = '#1d232b';
        ctx.fillText(e.text, a + 3, y + (laneH - 6) / 2);
      }
    }
  }
}
