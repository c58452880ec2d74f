// SPDX-License-Identifier: MIT
// The static analyzer report: draws window.DIRECTOR_ANALYSIS (analysis.js,
// written by `director analyze --report`) with the analyzer's plots; the
// series shown can be changed, the segmentation cannot (it needs the server).
(function () {
  'use strict';
  const $ = (id) => document.getElementById(id);
  const data = window.DIRECTOR_ANALYSIS;
  const hello = data.hello;
  const a = data.analysis;
  const view = { parts: ['left.hand', 'right.hand'], partQuantity: 'speed',
                 joints: ['left.shoulder.elevation', 'right.shoulder.elevation'], jointQuantity: 'angle' };
  $('title').textContent = 'Analyzer report: ' + hello.file;
  document.title = $('title').textContent;
  $('summary').textContent = `region ${a.region[0].toFixed(2)}–${a.region[1].toFixed(2)} s of `
    + `${hello.duration.toFixed(2)} s, ${a.frames} frames`;
  const plots = new window.AnalyzerPlots({
    partsEl: $('parts-plot'), jointsEl: $('joints-plot'), streamsEl: $('streams-plot') });
  const draw = () => plots.show(a, view);
  const make = (el, names, key) => {
    for (const n of names) {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.value = n;
      box.checked = view[key].includes(n);
      box.addEventListener('change', () => {
        view[key] = [...el.querySelectorAll('input:checked')].map((b) => b.value);
        draw();
      });
      label.append(box, ' ' + n);
      el.appendChild(label);
    }
  };
  make($('part-list'), hello.parts, 'parts');
  make($('joint-list'), hello.joints, 'joints');
  $('part-quantity').addEventListener('change', () => { view.partQuantity = $('part-quantity').value; draw(); });
  $('joint-quantity').addEventListener('change', () => { view.jointQuantity = $('joint-quantity').value; draw(); });
  $('stream-model').textContent = `(${a.settings.model}, threshold ${a.threshold})`;
  $('segment-count').textContent = `(${a.kept} kept, ${a.discarded} discarded)`;
  window.AnalyzerPlots.fillSegmentTable($('segment-rows'), a.segments);
  $('segmenter-file').textContent = data.segmenterFile;
  draw();
  window.directorReport = { plots, analysis: a, drawn: () => plots.draws };
})();
