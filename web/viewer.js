// GAIA viewer page (docs/viewer.md): one WebSocket to gaia-server; sends ViewerRequest JSON
// (viewer.proto), draws the JPEG/PNG frames that come back and measures interaction latency:
// from a control's input event to the first displayed frame whose parameters include it.
// With the format GAUSSIANS_Q the server sends quantized Gaussians instead and the page renders
// them itself (client-side): gaussians_q.js decodes (zstd by npm's fzstd, /modules/fzstd.js),
// splat_view.js sorts and splats them in WebGL2; orbiting then redraws here, without the server.
'use strict';

const $ = (id) => document.getElementById(id);
const kExprSliders = 10, kShapeSliders = 5, kLatencySamples = 200;
const kMaxPhotoBytes = 10 * 1024 * 1024;  // IdentitySpec.photo's limit (docs/photo.md)

const state = {
  expr: new Array(kExprSliders).fill(0), shape: new Array(kShapeSliders).fill(0),
  jaw: 0, eyelids: 0, gazeYaw: 0, gazePitch: 0,
  headPitch: 0, headYaw: 0, headRoll: 0, tx: 0, ty: 0, tz: 0,
  camera: { yaw: 0, pitch: 0, radius: 1 },
};
const viewer = {               // read by the browser test (tests/server/http/browser/viewer_test.js)
  model: null, identityId: '', streaming: false, framesDisplayed: 0, lastSequence: -1, lastSent: 0,
  latencies: [], serverMs: [], errors: [], fps: 0, lastFormat: '',
  streamIdentityId: '', displayedIdentityId: '',  // the identity of the accepted stream / of the frame shown
  bytesPerSecond: 0,                               // binary bytes received over the last second
  client: { frames: 0, draws: 0, staticBytes: 0, decodeMs: 0, uploadMs: 0, sortMs: 0, drawMs: 0 },  // client-side rendering
};
window.gaiaViewer = viewer;

let socket = null, sequence = 0, pendingInfo = null, pendingInput = null, demo = null, demoStart = 0;
let pendingStatic = null;   // a gaussian_static event whose binary message comes next
const frameTimes = [], received = [];  // display times; [time, bytes] of binary messages
const canvas = $('view'), context2d = canvas.getContext('2d');
const glCanvas = $('view-gl');
// Client-side rendering: the stream's decoded static part, the newest decoded frame, the renderer.
const client = { staticPart: null, gaussians: null, view: null, background: [1, 1, 1], loading: null, redraw: false };

// ---- controls -------------------------------------------------------------------------------

function addSlider(parent, id, label, min, max, value, onInput) {
  const l = document.createElement('label');
  l.htmlFor = id;
  l.textContent = label;
  l.title = label;
  const input = Object.assign(document.createElement('input'), { type: 'range', id, min, max, step: (max - min) / 200, value });
  const out = document.createElement('output');
  out.textContent = Number(value).toFixed(2);
  input.addEventListener('input', () => {
    out.textContent = Number(input.value).toFixed(2);
    onInput(Number(input.value));
  });
  parent.append(l, input, out);
}

function buildControls(model) {
  const names = model.expr_names || [];
  for (let i = 0; i < kExprSliders; ++i) {
    addSlider($('expr'), `expr-${i}`, `ψ${i} ${names[i] || ''}`, -3, 3, 0, (v) => { state.expr[i] = v; changed(); });
  }
  const face = $('face');
  addSlider(face, 'jaw', 'jaw open', 0, 0.5, 0, (v) => { state.jaw = v; changed(); });
  addSlider(face, 'eyelids', 'eyelids', 0, 1, 0, (v) => { state.eyelids = v; changed(); });
  addSlider(face, 'gaze-yaw', 'gaze yaw', -0.5, 0.5, 0, (v) => { state.gazeYaw = v; changed(); });
  addSlider(face, 'gaze-pitch', 'gaze pitch', -0.4, 0.4, 0, (v) => { state.gazePitch = v; changed(); });
  const pose = $('pose');
  addSlider(pose, 'head-pitch', 'head pitch', -0.6, 0.6, 0, (v) => { state.headPitch = v; changed(); });
  addSlider(pose, 'head-yaw', 'head yaw', -0.8, 0.8, 0, (v) => { state.headYaw = v; changed(); });
  addSlider(pose, 'head-roll', 'head roll', -0.5, 0.5, 0, (v) => { state.headRoll = v; changed(); });
  addSlider(pose, 'tx', 'translation x', -0.05, 0.05, 0, (v) => { state.tx = v; changed(); });
  addSlider(pose, 'ty', 'translation y', -0.05, 0.05, 0, (v) => { state.ty = v; changed(); });
  addSlider(pose, 'tz', 'translation z', -0.05, 0.05, 0, (v) => { state.tz = v; changed(); });
  const shapeNames = model.shape_names || [];
  for (let i = 0; i < kShapeSliders; ++i) {
    addSlider($('shape'), `shape-${i}`, `β${i} ${shapeNames[i] || ''}`, -2, 2, 0, (v) => { state.shape[i] = v; });
  }
  const max = model.info.max_resolution || 2048;
  for (const r of [128, 256, 384, 512, 768, 1024].filter((r) => r <= max)) {
    $('resolution').add(new Option(`${r} × ${r}`, r, r === 384, r === 384));
  }
}

function orbit(target) {
  let drag = null;
  target.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; target.setPointerCapture(e.pointerId); });
  target.addEventListener('pointerup', () => { drag = null; });
  target.addEventListener('pointermove', (e) => {
    if (!drag) return;
    state.camera.yaw = Math.max(-3, Math.min(3, state.camera.yaw - (e.clientX - drag.x) * 0.01));
    state.camera.pitch = Math.max(-1.2, Math.min(1.2, state.camera.pitch + (e.clientY - drag.y) * 0.01));
    drag = { x: e.clientX, y: e.clientY };
    cameraChanged();
  });
  target.addEventListener('wheel', (e) => {
    e.preventDefault();
    state.camera.radius = Math.max(0.4, Math.min(4, state.camera.radius * Math.exp(e.deltaY * 0.001)));
    cameraChanged();
  }, { passive: false });
  target.addEventListener('dblclick', () => { state.camera = { yaw: 0, pitch: 0, radius: 1 }; cameraChanged(); });
}

// The view moved: the server renders it (images), or this page redraws its Gaussians (client-side).
function cameraChanged() {
  if (!clientSide()) return changed();
  if (client.redraw) return;
  client.redraw = true;
  requestAnimationFrame(() => {
    client.redraw = false;
    if (client.gaussians) drawClient();
  });
}

// ---- messages -------------------------------------------------------------------------------

function send(request) { if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(request)); }

function currentFrame() {
  let frame;
  if (demo) {
    const track = demo.frames;
    frame = { ...track[Math.floor((performance.now() - demoStart) / 1000 * demo.fps) % track.length] };
    frame.expr = (frame.expr || []).slice(0, viewer.model.info.expr_dim);
  } else {
    const gaze = [state.gazePitch, state.gazeYaw, 0];
    frame = {
      expr: state.expr, jaw_pose: [state.jaw, 0, 0], eyelids: [state.eyelids, state.eyelids],
      eyes_pose: [...gaze, ...gaze], rotation: [state.headPitch, state.headYaw, state.headRoll],
      translation: [state.tx, state.ty, state.tz],
    };
  }
  frame.camera = { orbit: state.camera };
  return frame;
}

function sendFrame() {
  if (!viewer.streaming) return;
  const frame = currentFrame();
  frame.sequence = ++sequence;
  viewer.lastSent = sequence;
  send({ frame });
}

// A control moved: send now (the server keeps only the newest), time it until displayed.
function changed() {
  if (!pendingInput) pendingInput = { t0: performance.now(), sequence: sequence + 1 };
  sendFrame();
}

const clientSide = () => $('format').value === 'GAUSSIANS_Q';

async function startStream() {
  viewer.streaming = false;
  const size = Number($('resolution').value);
  canvas.hidden = clientSide();
  glCanvas.hidden = !clientSide();
  client.staticPart = null;
  client.gaussians = null;
  if (clientSide() && !(await clientReady())) return;
  send({ config: { identity_id: viewer.identityId, policy: 'LATEST', camera: { orbit: state.camera },
                   output: { format: $('format').value, width: size, height: size } } });
}

function createIdentity() {
  setStatus('creating identity…');
  send({ create_identity: { seed: String($('seed').value || 0), shape: state.shape } });
}

// The chosen file's bytes as base64 (the proto3 JSON of bytes) in IdentitySpec.photo; the server
// fits the face and answers with an `identity` event, or an error naming spec.photo.
function createFromPhoto() {
  const file = $('photo').files[0];
  if (!file) return setStatus('error: photo: choose a JPEG or PNG file first', true);
  if (file.size === 0) return setStatus(`error: photo: ${file.name} is empty`, true);
  if (file.size > kMaxPhotoBytes) {
    return setStatus(`error: photo: ${file.name} is ${file.size} bytes, the limit is ${kMaxPhotoBytes} (10 MiB)`, true);
  }
  const reader = new FileReader();
  reader.onerror = () => setStatus(`error: photo: ${file.name} could not be read (${reader.error})`, true);
  reader.onload = () => {
    const photo = reader.result.slice(reader.result.indexOf(',') + 1);  // data:<type>;base64,<photo>
    setStatus('creating identity from photo…');
    $('create-photo').disabled = true;
    send({ create_identity: { seed: String($('seed').value || 0), shape: state.shape, photo } });
  };
  reader.readAsDataURL(file);
}

function onEvent(event) {
  if (event.model) {
    viewer.model = event.model;
    buildControls(event.model);
    createIdentity();
  } else if (event.identity) {
    viewer.identityId = event.identity.id;
    $('identity').textContent = event.identity.id.slice(0, 16) + '…';
    $('identity').title = event.identity.id;
    const photo = (event.identity.spec || {}).photo_sha256;
    $('identity-source').textContent = photo ? 'from a photo' : '';
    $('identity-source').title = photo ? `photo SHA-256 ${photo}` : '';
    $('create-photo').disabled = false;
    startStream();
  } else if (event.config) {
    viewer.streaming = true;
    viewer.streamIdentityId = event.config.identity_id;
    const bg = event.config.output.background || [];
    client.background = bg.length === 3 ? bg.map(Number) : [1, 1, 1];
    setStatus(`streaming ${event.config.output.width}×${event.config.output.height} ${event.config.output.format}, ` +
              `${viewer.model.info.gaussians} Gaussians`);
    sendFrame();
  } else if (event.frame) {
    pendingInfo = event.frame;
  } else if (event.gaussian_static) {
    pendingStatic = event.gaussian_static;
  } else if (event.error) {
    viewer.errors.push(event.error.message);
    $('create-photo').disabled = false;
    if (event.error.stream_ended) viewer.streaming = false;
    setStatus(`error: ${event.error.message}${event.error.stream_ended ? ' (stream ended: change a setting to retry)' : ''}`, true);
  }
}

// Frames decode concurrently but are drawn in arrival order: createImageBitmap may finish a later
// frame first, and drawing in completion order could leave an older frame on the canvas for good
// once the controls stop moving. A frame that fails to decode or draw is reported and skipped.
let drawn = Promise.resolve();

function onBinary(buffer) {
  received.push([performance.now(), buffer.byteLength]);
  if (pendingStatic) return onStatic(buffer);
  if (pendingInfo && pendingInfo.format === 'GAUSSIANS_Q') return onGaussians(buffer);
  onImage(buffer);
}

function onImage(buffer) {
  const info = pendingInfo, identity = viewer.streamIdentityId;
  pendingInfo = null;
  if (!info) return;
  const type = info.format === 'PNG' ? 'image/png' : 'image/jpeg';
  const decoded = createImageBitmap(new Blob([buffer], { type }));
  drawn = drawn.then(() => decoded).then((bitmap) => {
    if (canvas.width !== bitmap.width) { canvas.width = bitmap.width; canvas.height = bitmap.height; }
    context2d.drawImage(bitmap, 0, 0);
    bitmap.close();
    viewer.displayedIdentityId = identity;
    displayed(info);
  }).catch((e) => {
    viewer.errors.push(`frame ${info.sequence}: ${e.message || e}`);
    setStatus(`error: frame ${info.sequence} did not decode (${e.message || e})`, true);
    if ($('live').checked || demo) sendFrame();
  });
}

// ---- client-side rendering (GAUSSIANS_Q) ---------------------------------------------------

// Loads npm's fzstd (served by gaia-server from --web-modules) and WebGL2, once; false, with the
// reason on the status line, when either is missing.
function clientReady() {
  if (!client.loading) {
    client.loading = new Promise((resolve, reject) => {
      if (globalThis.fzstd) return resolve();
      const script = Object.assign(document.createElement('script'), { src: '/modules/fzstd.js' });
      script.onload = resolve;
      script.onerror = () => reject(new Error('/modules/fzstd.js did not load (gaia-server --web-modules: deploy/fetch-web-modules.sh installs it)'));
      document.head.append(script);
    }).then(() => { client.view = new SplatView(glCanvas); });
  }
  return client.loading.then(() => true, (e) => {
    client.loading = null;
    viewer.errors.push(`client-side rendering: ${e.message}`);
    setStatus(`error: client-side rendering: ${e.message}`, true);
    return false;
  });
}

function onStatic(buffer) {
  const info = pendingStatic;
  pendingStatic = null;
  try {
    client.staticPart = GaussiansQ.readStatic(new Uint8Array(buffer));
    viewer.client.staticBytes = Number(info.bytes);
  } catch (e) {
    viewer.errors.push(`static part: ${e.message}`);
    setStatus(`error: static part: ${e.message}`, true);
  }
}

function onGaussians(buffer) {
  const info = pendingInfo, identity = viewer.streamIdentityId;
  pendingInfo = null;
  if (!client.staticPart || !client.view) return;
  try {
    const t0 = performance.now();
    client.gaussians = GaussiansQ.decodeFrame(client.staticPart, new Uint8Array(buffer));
    const t1 = performance.now();
    client.view.setGaussians(client.gaussians);
    viewer.client.decodeMs = t1 - t0;
    viewer.client.uploadMs = performance.now() - t1;
    viewer.client.frames++;
    drawClient();
    viewer.displayedIdentityId = identity;
    displayed(info);
  } catch (e) {
    viewer.errors.push(`frame ${info.sequence}: ${e.message}`);
    setStatus(`error: frame ${info.sequence}: ${e.message}`, true);
    if ($('live').checked || demo) sendFrame();
  }
}

// Draws the newest decoded Gaussians at the page's own orbit camera.
function drawClient() {
  const size = Number($('resolution').value);
  const camera = SplatView.OrbitCamera(viewer.model.framing, state.camera, size, size);
  const { sortMs, drawMs } = client.view.draw(camera, client.background);
  Object.assign(viewer.client, { sortMs, drawMs });
  viewer.client.draws++;
  const c = viewer.client;
  $('render').textContent = (c.decodeMs + c.uploadMs + sortMs + drawMs).toFixed(1);
  $('render').title = `here: decode ${c.decodeMs.toFixed(1)} + upload ${c.uploadMs.toFixed(1)} + sort ${sortMs.toFixed(1)} + ` +
                      `draw ${drawMs.toFixed(1)} ms`;
}

function displayed(info) {
  const now = performance.now();
  viewer.framesDisplayed++;
  viewer.lastSequence = Number(info.sequence);
  viewer.lastFormat = info.format;
  if (pendingInput && Number(info.sequence) >= pendingInput.sequence) {
    viewer.latencies.push(now - pendingInput.t0);
    viewer.serverMs.push(info.server_ms || 0);
    if (viewer.latencies.length > kLatencySamples) { viewer.latencies.shift(); viewer.serverMs.shift(); }
    pendingInput = null;
  }
  frameTimes.push(now);
  const t = info.timings || {};
  if (!clientSide()) $('render').textContent = (t.render_ms || 0).toFixed(1);
  $('size').textContent = `${(Number(info.bytes) / 1024).toFixed(0)} KiB`;
  showStats();
  if ($('live').checked || demo) sendFrame();
}

function percentile(values, p) {
  if (!values.length) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
}

function showStats() {
  const now = performance.now();
  while (frameTimes.length && now - frameTimes[0] > 1000) frameTimes.shift();
  viewer.fps = frameTimes.length;
  $('fps').textContent = String(viewer.fps);
  while (received.length && now - received[0][0] > 1000) received.shift();
  viewer.bytesPerSecond = received.reduce((sum, r) => sum + r[1], 0);
  $('rate').textContent = (viewer.bytesPerSecond / 1024).toFixed(0);
  const l = viewer.latencies;
  $('latency').textContent = l.length ? `${percentile(l, 0.5).toFixed(0)} / ${percentile(l, 0.95).toFixed(0)}` : '–';
}

function setStatus(text, error = false) {
  $('status').textContent = text;
  $('status').classList.toggle('error', error);
}

// ---- buttons --------------------------------------------------------------------------------

async function togglePlay() {
  if (demo) {
    demo = null;
    $('play').textContent = '▶ Play demo track';
    $('play').classList.remove('on');
    return;
  }
  const response = await fetch('/api/demo_track');
  demo = await response.json();
  demoStart = performance.now();
  $('play').textContent = '■ Stop demo';
  $('play').classList.add('on');
  sendFrame();
}

async function downloadPly() {
  const frame = currentFrame();
  delete frame.camera;
  const response = await fetch('/api/avatar.ply', { method: 'POST', body: JSON.stringify({ identity_id: viewer.identityId, frame }) });
  if (!response.ok) return setStatus(`error: ${await response.text()}`, true);
  const link = Object.assign(document.createElement('a'), {
    href: URL.createObjectURL(await response.blob()), download: `gaia-${viewer.identityId.slice(0, 12)}.ply`,
  });
  link.click();
  URL.revokeObjectURL(link.href);
}

function reset() {
  for (const input of document.querySelectorAll('.sliders input[type=range]')) {
    if (input.id.startsWith('shape-')) continue;
    input.value = 0;
    input.dispatchEvent(new Event('input'));
  }
  state.camera = { yaw: 0, pitch: 0, radius: 1 };
  changed();
}

function connect() {
  socket = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  socket.binaryType = 'arraybuffer';
  socket.onmessage = (m) => (typeof m.data === 'string' ? onEvent(JSON.parse(m.data)) : onBinary(m.data));
  socket.onclose = (e) => { viewer.streaming = false; setStatus(`disconnected (${e.code}${e.reason ? ' ' + e.reason : ''})`, true); };
}

$('create').addEventListener('click', createIdentity);
$('create-photo').addEventListener('click', createFromPhoto);
$('resolution').addEventListener('change', startStream);
$('format').addEventListener('change', startStream);
$('live').addEventListener('change', sendFrame);
$('play').addEventListener('click', togglePlay);
$('download').addEventListener('click', downloadPly);
$('reset').addEventListener('click', reset);
setInterval(showStats, 250);
orbit(canvas);
orbit(glCanvas);
connect();
