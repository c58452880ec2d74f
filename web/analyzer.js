// SPDX-License-Identifier: MIT
// The analyzer page: one client of the analyzer's request/reply protocol
// (docs/analyzer.md § Protocol). Every change of a setting, of the region or
// of the plotted series asks the server to segment the region again with the
// real segmenter; the reply's plots and segments replace the old at once
// (one request in flight, the newest settings sent when it returns). What the
// page shows is window.directorAnalyzer, for tests and the console.
const PROTOCOL = 'director-analyzer';
const VERSION = 1;
const $ = (id) => document.getElementById(id);
const PAIRS = window.AnalyzerPlots.PAIRS;

const plots = new window.AnalyzerPlots({
  partsEl: $('parts-plot'), jointsEl: $('joints-plot'), streamsEl: $('streams-plot'),
  onSelect: (from, to) => setRegion(from, to),
});

const analyzer = {
  protocol: PROTOCOL,
  hello: null,
  connected: false,
  analysis: null,        // the latest analysis shown
  analyses: 0,           // analyses shown
  replies: [],           // the last 100 replies
  errors: [],            // problems the page noticed (a refused request's reason)
  lastSaved: null,       // the last save's reply: path and text
  region: [0, 0],
  view: { parts: ['left.hand', 'right.hand'], partQuantity: 'speed',
          joints: ['left.shoulder.elevation', 'right.shoulder.elevation'], jointQuantity: 'angle' },
  nextId: 1,
  /// The settings the form holds, as the protocol and the segmenter file name them.
  settings: () => settingsFromForm(),
  request(message) {
    const id = this.nextId++;
    send({ ...message, id });
    return this.waitFor(() => this.replies.find((r) => r.id === id), 20000);
  },
  /// Resolves with the first truthy value of predicate(), checked after
  /// every message; rejects after timeoutMs.
  waitFor(predicate, timeoutMs = 5000) {
    return new Promise((resolve, reject) => {
      const check = () => {
        let v;
        try { v = predicate(); } catch (e) { v = undefined; }
        if (v) { waiters.delete(check); clearTimeout(timer); resolve(v); }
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
window.directorAnalyzer = analyzer;
const notify = () => { for (const w of [...waiters]) w(); };

// --- the connection -----------------------------------------------------------
let socket = null;
function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}
function connect() {
  socket = new WebSocket(`ws://${location.host}/stream`);
  socket.addEventListener('open', () => { analyzer.connected = true; setConnection('connected'); });
  socket.addEventListener('message', (e) => {
    let m;
    try { m = JSON.parse(e.data); } catch (err) { analyzer.errors.push('not JSON'); return; }
    handle(m);
    notify();
  });
  socket.addEventListener('close', () => {
    analyzer.connected = false;
    inFlight = false;
    setConnection('disconnected, reconnecting…', true);
    setTimeout(connect, 1000);
  });
}
function setConnection(text, down = false) {
  $('connection').textContent = text;
  $('connection').classList.toggle('down', down);
}

const replyHandlers = new Map();
function handle(m) {
  if (m.type === 'hello') {
    if (m.protocol !== PROTOCOL || m.version !== VERSION)
      analyzer.errors.push(`server speaks ${m.protocol} v${m.version}, the page ${PROTOCOL} v${VERSION}`);
    const first = !analyzer.hello;
    analyzer.hello = m;
    $('title').textContent = 'Analyzer: ' + m.file;
    document.title = $('title').textContent;
    $('summary').textContent = `${m.frameCount} updates, ${m.duration.toFixed(2)} s, ${m.rateHz.toFixed(1)} Hz`
      + (m.problem ? ` (${m.problem})` : '');
    if (first) {
      buildChoices(m);
      fillForm(m.settings);
      $('file-path').value = m.segmenterFile;
      for (const id of ['region-from', 'region-to']) $(id).max = String(m.duration);
      setRegion(0, m.duration);
    } else {
      analyze();
    }
    return;
  }
  if (m.type === 'reply') {
    analyzer.replies.push(m);
    if (analyzer.replies.length > 100) analyzer.replies.shift();
    if (!m.ok) analyzer.errors.push(`${m.request}: ${m.reason}`);
    const h = replyHandlers.get(m.id);
    if (h) { replyHandlers.delete(m.id); h(m); }
    return;
  }
  analyzer.errors.push('unknown message type ' + m.type);
}
function ask(message, onReply) {
  const id = analyzer.nextId++;
  replyHandlers.set(id, onReply);
  send({ ...message, id });
}

// --- the plotted series ---------------------------------------------------------
function buildChoices(hello) {
  const make = (el, names, chosen, key) => {
    el.textContent = '';
    for (const n of names) {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.value = n;
      box.checked = chosen.includes(n);
      box.addEventListener('change', () => {
        analyzer.view[key] = [...el.querySelectorAll('input:checked')].map((b) => b.value);
        redraw();
      });
      label.append(box, ' ' + n);
      el.appendChild(label);
    }
  };
  make($('part-list'), hello.parts, analyzer.view.parts, 'parts');
  make($('joint-list'), hello.joints, analyzer.view.joints, 'joints');
}
$('part-quantity').addEventListener('change', () => { analyzer.view.partQuantity = $('part-quantity').value; redraw(); });
$('joint-quantity').addEventListener('change', () => { analyzer.view.jointQuantity = $('joint-quantity').value; redraw(); });
function redraw() {
  if (analyzer.analysis) plots.show(analyzer.analysis, analyzer.view);
}

// --- the settings -------------------------------------------------------------
const num = (id) => ($(id).value.trim() === '' ? null : Number($(id).value));
function settingsFromForm() {
  const pairs = (prefix) => Object.fromEntries(PAIRS.map((p) => [p, num(`${prefix}-${p}`)]));
  return {
    segmenter: 1,
    model: $('model').value,
    threshold: num('threshold'),
    cutoff_hz: num('cutoff'),
    min_length_s: num('min-length'),
    max_length_s: num('max-length'),
    velocity_span_ms: num('span'),
    weights: pairs('weight'),
    masses: pairs('mass'),
  };
}
function fillForm(s) {
  $('model').value = s.model;
  $('threshold').value = String(s.threshold);
  $('threshold-slider').value = String(Math.log10(s.threshold));
  $('cutoff').value = String(s.cutoff_hz);
  $('min-length').value = String(s.min_length_s);
  $('max-length').value = String(s.max_length_s);
  $('span').value = String(s.velocity_span_ms);
  for (const p of PAIRS) {
    $(`weight-${p}`).value = String(s.weights[p]);
    $(`mass-${p}`).value = String(s.masses[p]);
  }
}
$('settings').addEventListener('submit', (e) => e.preventDefault());
$('settings').addEventListener('change', (e) => {
  if (e.target.id === 'model' && analyzer.hello) {
    // Each model has its own units: start from its default threshold.
    const t = analyzer.hello.defaultThresholds[$('model').value];
    $('threshold').value = String(t);
    $('threshold-slider').value = String(Math.log10(t));
  }
  if (e.target.id === 'threshold' && num('threshold') > 0)
    $('threshold-slider').value = String(Math.log10(num('threshold')));
  analyze();
});
$('threshold-slider').addEventListener('input', () => {
  $('threshold').value = String(Number((10 ** Number($('threshold-slider').value)).toPrecision(3)));
  analyze();
});

// --- the region -----------------------------------------------------------------
function setRegion(from, to) {
  const d = analyzer.hello ? analyzer.hello.duration : to;
  from = Math.max(0, Math.min(from, d));
  to = Math.max(0, Math.min(to, d));
  if (to < from) [from, to] = [to, from];
  analyzer.region = [from, to];
  $('region-from').value = String(from);
  $('region-to').value = String(to);
  $('region-from-text').textContent = from.toFixed(2) + ' s';
  $('region-to-text').textContent = to.toFixed(2) + ' s';
  analyze();
}
for (const id of ['region-from', 'region-to'])
  $(id).addEventListener('input', () => setRegion(Number($('region-from').value), Number($('region-to').value)));
$('region-all').addEventListener('click', () => setRegion(0, analyzer.hello.duration));

// --- segmenting: one request in flight, the newest settings next ---------------
let inFlight = false;
let again = false;
function analyze() {
  if (!analyzer.hello) return;
  if (inFlight) { again = true; return; }
  inFlight = true;
  again = false;
  const points = Math.min(4000, Math.max(400, Math.round($('plots').clientWidth * 1.5)));
  ask({ type: 'analyze', settings: settingsFromForm(), region: analyzer.region, points }, (r) => {
    inFlight = false;
    const el = $('settings-reply');
    if (r.ok) {
      const a = r.analysis;
      analyzer.analysis = a;
      analyzer.analyses++;
      plots.show(a, analyzer.view);
      window.AnalyzerPlots.fillSegmentTable($('segment-rows'), a.segments);
      $('segment-count').textContent = `(${a.kept} kept, ${a.discarded} discarded)`;
      $('stream-model').textContent = `(${a.settings.model}, threshold ${a.threshold})`;
      el.textContent = `${a.frames} frames in ${a.region[0].toFixed(2)}–${a.region[1].toFixed(2)} s segmented`;
      el.classList.remove('error');
    } else {
      el.textContent = r.reason;
      el.classList.add('error');
    }
    if (again) analyze();
  });
}

// --- the segmenter file ---------------------------------------------------------
function fileReply(text, error = false) {
  $('file-reply').textContent = text;
  $('file-reply').classList.toggle('error', error);
}
$('save').addEventListener('click', () => {
  ask({ type: 'save', path: $('file-path').value, settings: settingsFromForm() }, (r) => {
    if (r.ok) { analyzer.lastSaved = { path: r.path, text: r.text }; fileReply('saved ' + r.path); }
    else fileReply(r.reason, true);
  });
});
function loaded(r) {
  if (!r.ok) { fileReply(r.reason, true); return; }
  fillForm(r.settings);
  fileReply('loaded ' + r.path);
  analyze();
}
$('load').addEventListener('click', () => ask({ type: 'load', path: $('file-path').value }, loaded));
$('file-upload').addEventListener('change', () => {
  const f = $('file-upload').files[0];
  if (!f) return;
  f.text().then((text) => ask({ type: 'load', text, name: f.name }, loaded));
  $('file-upload').value = '';
});

connect();
