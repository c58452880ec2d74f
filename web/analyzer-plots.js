// SPDX-License-Identifier: MIT
// The analyzer's plots (uPlot), shared by the analyzer page (analyzer.js)
// and the static report (analyzer-report.js): selected body parts' speed or
// kinetic energy, selected joints' angle or kinetic energy, and the selected
// attention model's four streams with the threshold, all on one time axis
// with the segments as bands (kept: the pair's colour; discarded: grey).
// Dragging across a plot selects a region (onSelect(from, to)).
// A classic script (window.AnalyzerPlots) so that the report opens from
// disk, where browsers refuse module scripts.
(function () {
  'use strict';
  const PAIRS = ['shoulder', 'elbow', 'wrist', 'finger'];
  const PAIR_COLORS = { shoulder: '#c0392b', elbow: '#d68910', wrist: '#1f77b4', finger: '#2e8b57' };
  const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf',
                   '#7f7f7f', '#bcbd22', '#ff7f0e'];
  const FLOOR = 0.01;  // the streams plot is logarithmic
  const UNITS = {
    speed: 'cm/s', 'part-energy': 'units (½·m·(v/10 cm/s)²)',
    angle: '°', 'joint-energy': 'units (½·m·d²·(θ̇/10 °/s)²)',
  };

  function sizeOf(el, height) {
    return { width: Math.max(300, el.clientWidth || 300), height };
  }

  class AnalyzerPlots {
    /// partsEl, jointsEl, streamsEl: containers; onSelect(from, to): a
    /// region dragged with the mouse (omit for a plot without selection).
    constructor({ partsEl, jointsEl, streamsEl, onSelect, height = 190 }) {
      this.els = { parts: partsEl, joints: jointsEl, streams: streamsEl };
      this.onSelect = onSelect || null;
      this.height = height;
      this.plots = {};
      this.keys = {};
      this.analysis = null;
      this.draws = 0;
      if (typeof ResizeObserver !== 'undefined') {
        const ro = new ResizeObserver(() => this.resize());
        for (const el of Object.values(this.els)) ro.observe(el);
      }
    }

    /// Draws `analysis` (a reply's analysis object) with the chosen series:
    /// view = {parts: [names], partQuantity: 'speed'|'energy',
    ///         joints: [names], jointQuantity: 'angle'|'energy'}.
    show(analysis, view) {
      this.analysis = analysis;
      const t = analysis.t;
      const parts = view.parts.filter((p) => analysis.parts[p]);
      const joints = view.joints.filter((j) => analysis.joints[j]);
      this.plot('parts', view.partQuantity === 'energy' ? 'part-energy' : 'speed', parts,
                [t, ...parts.map((p) => analysis.parts[p][view.partQuantity === 'energy' ? 'energy' : 'speed'])]);
      this.plot('joints', view.jointQuantity === 'energy' ? 'joint-energy' : 'angle', joints,
                [t, ...joints.map((j) => analysis.joints[j][view.jointQuantity === 'energy' ? 'energy' : 'angle'])]);
      const floor = (a) => a.map((v) => (v === null ? null : Math.max(FLOOR, v)));
      this.plot('streams', 'streams', [...PAIRS, 'threshold'],
                [t, ...PAIRS.map((p) => floor(analysis.streams[p])), t.map(() => analysis.threshold)]);
      this.draws++;
    }

    plot(which, quantity, names, data) {
      const key = quantity + '|' + names.join(',');
      const el = this.els[which];
      if (this.plots[which] && this.keys[which] === key) {
        this.plots[which].setData(data);
        return;
      }
      if (this.plots[which]) this.plots[which].destroy();
      el.textContent = '';
      const self = this;
      const series = [{ label: 's' }, ...names.map((n, i) => {
        const color = which === 'streams' ? (PAIR_COLORS[n] || '#555') : PALETTE[i % PALETTE.length];
        return n === 'threshold'
          ? { label: 'threshold', stroke: '#555', dash: [6, 4], width: 1, points: { show: false } }
          : { label: n, stroke: color, width: 1.4, points: { show: false }, spanGaps: false };
      })];
      const y = which === 'streams'
        ? { distr: 3, log: 10, range: (u, lo, hi) => [FLOOR, Math.max((hi || 1) * 1.5, (self.analysis ? self.analysis.threshold : 20) * 10)] }
        : {};
      const opts = {
        ...sizeOf(el, this.height),
        legend: { show: true, live: true },
        cursor: { sync: { key: 'director-analyzer' }, drag: { x: !!this.onSelect, y: false, setScale: false } },
        select: { show: !!this.onSelect },
        scales: { x: { time: false }, y },
        axes: [{ size: 28, label: which === 'streams' ? 's' : undefined },
               { size: 52, label: UNITS[quantity] || '' }],
        series,
        hooks: {
          drawClear: [(u) => self.drawSegments(u)],
          setSelect: [(u) => {
            if (!self.onSelect || u.select.width < 3) return;
            const from = u.posToVal(u.select.left, 'x');
            const to = u.posToVal(u.select.left + u.select.width, 'x');
            u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
            self.onSelect(from, to);
          }],
        },
      };
      this.plots[which] = new uPlot(opts, data, el);
      this.keys[which] = key;
    }

    /// The segments as bands behind the series.
    drawSegments(u) {
      const a = this.analysis;
      if (!a) return;
      const ctx = u.ctx;
      for (const s of a.segments) {
        const x0 = u.valToPos(s.start, 'x', true);
        const x1 = u.valToPos(s.end, 'x', true);
        const left = Math.max(x0, u.bbox.left);
        const right = Math.min(x1, u.bbox.left + u.bbox.width);
        if (right <= left) continue;
        ctx.globalAlpha = s.kept ? 0.16 : 0.07;
        ctx.fillStyle = s.kept ? (PAIR_COLORS[s.pair] || '#888') : '#555';
        ctx.fillRect(left, u.bbox.top, right - left, u.bbox.height);
        ctx.globalAlpha = 1;
        if (s.kept) {
          ctx.fillStyle = PAIR_COLORS[s.pair] || '#888';
          ctx.fillRect(left, u.bbox.top, Math.max(1, right - left), 3 * (window.devicePixelRatio || 1));
        }
      }
    }

    resize() {
      for (const [which, p] of Object.entries(this.plots)) p.setSize(sizeOf(this.els[which], this.height));
    }
  }

  /// A table body of the segments: id, pair, start, end, length, peak, kept.
  function fillSegmentTable(tbody, segments) {
    tbody.textContent = '';
    for (const s of segments) {
      const tr = document.createElement('tr');
      tr.className = s.kept ? 'kept' : 'discarded';
      for (const v of [s.id, s.pair, s.start.toFixed(2), s.end.toFixed(2), s.length.toFixed(2),
                       s.peak.toFixed(1), s.kept ? (s.truncated ? 'kept (truncated)' : 'kept') : 'discarded']) {
        const td = document.createElement('td');
        td.textContent = String(v);
        tr.appendChild(td);
      }
      tbody.appendChild(tr);
    }
  }

  window.AnalyzerPlots = AnalyzerPlots;
  window.AnalyzerPlots.PAIRS = PAIRS;
  window.AnalyzerPlots.fillSegmentTable = fillSegmentTable;
})();
