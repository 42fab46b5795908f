// The viewer page in a real browser (headless Debian chromium via playwright-core), run by
// tests/server/http/viewer_browser_test.cc:
//
//   node viewer_test.js --url http://127.0.0.1:P/ --screenshot OUT.png --profile DIR [--samples N]
//                       [--resolution R] [--continuous 1|0] [--photo FILE] [--photo-screenshot OUT.png]
//                       [--client-screenshot OUT.png]
//
// Asserts: the page loads and streams; moving a slider changes the displayed image; the FPS
// readout is live and > 0; no page errors. Then "Create from photo": FILE (default skimage's
// astronaut) through the file input gives a new identity, streamed and displayed; a uniform grey
// PNG gives an error naming spec.photo in the status line; a file over 10 MiB is refused by the
// page without sending it; prints "photo_ms create=… first_frame=…" (click → identity event →
// first frame of it displayed). Measures interaction latency (slider input event →
// first displayed frame that reflects it) over N slider moves at R² (default: the page's 384²),
// with continuous streaming on (default) or off, and prints "latency_ms median=… p95=…
// samples=N resolution=R …" and the server's share (socket receipt → frame sent) as
// "server_ms median=… p95=…"; writes the screenshot; prints
// "viewer_test: ok" last. Client-side rendering: the format GAUSSIANS_Q renders a turned head with
// an open jaw in WebGL2 within PSNR ≥ 40 dB and ≤ 1 % of pixels > 3 levels of the server's PNG of
// the same frame ("client_side psnr=… worst=… over3=…%"), its FPS and bytes/s readouts are live
// ("client_side fps=… kib_per_second=… static_bytes=… decode_ms=… upload_ms=… sort_ms=… draw_ms=…"), and an
// orbit drag redraws in the page without sending a frame. Every step is logged with its start time; a step that does not finish
// within kStepTimeoutMs (a hang guard, not a speed limit: each takes well under a second on an idle
// machine) fails the run naming the step and printing the page's state. Exits 1 naming the
// failed check or step.
'use strict';

const { chromium } = require('playwright-core');

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  if (i >= 0 && i + 1 < process.argv.length) return process.argv[i + 1];
  if (fallback === undefined) throw new Error(`missing --${name}`);
  return fallback;
}

const kStepTimeoutMs = 120000;
const startedAt = Date.now();
let currentStep = 'launch chromium';

function step(name) {
  currentStep = name;
  console.log(`[${((Date.now() - startedAt) / 1000).toFixed(1)} s] step: ${name}`);
}

// What the page knows, for a failure message.
async function pageState(page) {
  return page.evaluate(() => {
    const v = window.gaiaViewer || {};
    return JSON.stringify({
      framesDisplayed: v.framesDisplayed, lastSequence: v.lastSequence, lastSent: v.lastSent, streaming: v.streaming,
      latencies: (v.latencies || []).length, errors: v.errors, lastFormat: v.lastFormat,
      status: document.getElementById('status')?.textContent, live: document.getElementById('live')?.checked,
    });
  }, null, { timeout: 5000 }).catch((e) => `unavailable (${e.message})`);
}

function check(ok, what) {
  if (!ok) throw new Error(`check failed: ${what}`);
  console.log(`ok: ${what}`);
}

const percentile = (sorted, p) => sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];

// SHA-256 of the canvas pixels, as hex.
function canvasDigest(page) {
  return page.evaluate(async () => {
    const c = document.getElementById('view');
    const pixels = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const digest = await crypto.subtle.digest('SHA-256', pixels);
    return [...new Uint8Array(digest)].map((b) => b.toString(16).padStart(2, '0')).join('');
  });
}

// The pixels of canvas `id` (2D or WebGL2, drawn through a 2D canvas) as RGBA bytes.
function canvasPixels(page, id) {
  return page.evaluate((canvasId) => {
    const c = document.getElementById(canvasId);
    const copy = Object.assign(document.createElement('canvas'), { width: c.width, height: c.height });
    const g = copy.getContext('2d');
    g.drawImage(c, 0, 0);
    return Array.from(g.getImageData(0, 0, c.width, c.height).data);
  }, id);
}

// Per-pixel differences of two RGBA images: PSNR over RGB, the largest channel difference, the
// share of pixels whose largest channel difference is over `levels`.
function compareImages(a, b, levels) {
  let sq = 0, worst = 0, over = 0;
  const pixels = a.length / 4;
  for (let i = 0; i < a.length; i += 4) {
    let pixelWorst = 0;
    for (let c = 0; c < 3; ++c) {
      const d = Math.abs(a[i + c] - b[i + c]);
      sq += d * d;
      pixelWorst = Math.max(pixelWorst, d);
    }
    worst = Math.max(worst, pixelWorst);
    if (pixelWorst > levels) ++over;
  }
  const mse = sq / (3 * pixels);
  return { psnr: mse === 0 ? Infinity : 10 * Math.log10(255 * 255 / mse), worst, overShare: over / pixels };
}

// Client-side rendering: the server's PNG of a turned head with an open jaw, then the same frame
// as GAUSSIANS_Q splatted here in WebGL2; they must agree. Then the readouts, and an orbit drag
// that redraws here without asking the server. Ends back on JPEG.
async function clientSideRendering(page, clientScreenshot) {
  step('client-side: pose a turned head with an open jaw, PNG from the server');
  await setContinuous(page, false);
  for (const [id, v] of [['head-yaw', 0.25], ['jaw', 0.15], ['expr-1', 1.0]]) await timedMove(page, id, v);
  await page.selectOption('#format', 'PNG');
  await page.waitForFunction(() => window.gaiaViewer.lastFormat === 'PNG' && window.gaiaViewer.lastSequence >= window.gaiaViewer.lastSent,
                             null, { polling: 50 });
  const server = await canvasPixels(page, 'view');
  step('client-side: switch to GAUSSIANS_Q, wait for a frame rendered here');
  await page.selectOption('#format', 'GAUSSIANS_Q');
  await page.waitForFunction(() => window.gaiaViewer.lastFormat === 'GAUSSIANS_Q' && window.gaiaViewer.lastSequence >= window.gaiaViewer.lastSent,
                             null, { polling: 50 });
  check(await page.locator('#view-gl').isVisible() && !(await page.locator('#view').isVisible()), 'the WebGL2 canvas replaces the image canvas');
  const here = await canvasPixels(page, 'view-gl');
  check(here.length === server.length, `the WebGL2 canvas has the stream's size (${here.length / 4} pixels)`);
  const d = compareImages(server, here, 3);
  console.log(`client_side psnr=${d.psnr.toFixed(2)} worst=${d.worst} over3=${(100 * d.overShare).toFixed(3)}%`);
  check(d.psnr >= 40 && d.overShare <= 0.01, `the WebGL2 render matches the server's PNG of the same frame ` +
        `(PSNR ${d.psnr.toFixed(1)} dB ≥ 40, ${(100 * d.overShare).toFixed(2)}% of pixels > 3 levels off ≤ 1%)`);

  // The control: the same Gaussians with band 1 left in canonical axes (not turned with the head)
  // must miss the PNG, or the match above would not show that the buffers carry the turn.
  await page.evaluate(() => {
    const shown = client.gaussians, canonical = client.staticPart.sh;
    const unturned = { ...shown, sh: shown.sh.slice() };
    for (let i = 0; i < shown.count; ++i) for (let k = 3; k < 12; ++k) unturned.sh[12 * i + k] = canonical[12 * i + k];
    client.view.setGaussians(unturned);
    drawClient();
    client.view.setGaussians(shown);
  });
  const control = compareImages(server, await canvasPixels(page, 'view-gl'), 3);
  console.log(`client_side control_unturned_band1 psnr=${control.psnr.toFixed(2)} over3=${(100 * control.overShare).toFixed(3)}%`);
  check(control.overShare > 5 * Math.max(d.overShare, 0.001), 'the control (band 1 not turned with the head) misses the PNG on many more pixels');
  await page.evaluate(() => drawClient());

  step('client-side: continuous streaming, readouts');
  await setContinuous(page, true);
  const frames0 = await page.evaluate(() => window.gaiaViewer.client.frames);
  await page.waitForFunction((n) => window.gaiaViewer.client.frames >= n + 3, frames0, { polling: 50 });
  const v = await (await page.waitForFunction(() => {
    const fps = Number(document.getElementById('fps').textContent), rate = Number(document.getElementById('rate').textContent);
    return fps > 0 && rate > 0 && { ...window.gaiaViewer.client, fps, rate };
  }, null, { polling: 50 })).jsonValue();
  check(true, `FPS (${v.fps}) and received KiB/s (${v.rate}) readouts are live`);
  if (clientScreenshot) await page.screenshot({ path: clientScreenshot });
  console.log(`client_side fps=${v.fps} kib_per_second=${v.rate} static_bytes=${v.staticBytes} decode_ms=${v.decodeMs.toFixed(1)} ` +
              `upload_ms=${v.uploadMs.toFixed(1)} sort_ms=${v.sortMs.toFixed(1)} draw_ms=${v.drawMs.toFixed(1)}`);

  step('client-side: orbit drag redraws here, nothing sent');
  await setContinuous(page, false);
  await settled(page);
  const sent = await page.evaluate(() => window.gaiaViewer.lastSent);
  const draws = await page.evaluate(() => window.gaiaViewer.client.draws);
  const still = await canvasPixels(page, 'view-gl');
  const box = await page.locator('#view-gl').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 10, { steps: 6 });
  await page.mouse.up();
  await page.waitForFunction((n) => window.gaiaViewer.client.draws > n, draws, { polling: 20 });
  const turned = await canvasPixels(page, 'view-gl');
  check(compareImages(still, turned, 3).overShare > 0.01, 'the orbit drag turned the view');
  check(await page.evaluate(() => window.gaiaViewer.lastSent) === sent, 'the drag sent no frame to the server');
  await page.dblclick('#view-gl');
  await setContinuous(page, true);
  await page.selectOption('#format', 'JPEG');
  await page.waitForFunction(() => window.gaiaViewer.lastFormat === 'JPEG', null, { polling: 50 });
  check(true, 'back to JPEG frames');
}

// Turns the page's continuous streaming on or off.
async function setContinuous(page, on) {
  await page.evaluate((v) => {
    const live = document.getElementById('live');
    live.checked = v;
    live.dispatchEvent(new Event('change'));
  }, on);
}

// Waits until the newest frame the page sent is on the canvas.
async function settled(page) {
  await page.waitForFunction(() => window.gaiaViewer.lastSequence >= window.gaiaViewer.lastSent, null, { polling: 50 });
}

// Waits until a frame newer than the one displayed now is on the canvas.
async function nextFrame(page) {
  const shown = await page.evaluate(() => window.gaiaViewer.framesDisplayed);
  await page.waitForFunction((n) => window.gaiaViewer.framesDisplayed > n, shown, { polling: 50 });
}

// Drags the range input `selector` from its left end to `fraction` of its width with the mouse.
async function dragSlider(page, selector, fraction) {
  const box = await page.locator(selector).boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + 1, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * fraction, y, { steps: 8 });
  await page.mouse.up();
}

// Sets a slider through its input event (what a drag does) and waits for the latency sample.
async function timedMove(page, id, value) {
  const samples = await page.evaluate(() => window.gaiaViewer.latencies.length);
  await page.evaluate(([sliderId, v]) => {
    const input = document.getElementById(sliderId);
    input.value = v;
    input.dispatchEvent(new Event('input'));
  }, [id, value]);
  await page.waitForFunction((n) => window.gaiaViewer.latencies.length > n, samples, { polling: 50 });
}

// "Create from photo" (Identity panel): a portrait, a photo without a face, a file over the limit.
async function createFromPhoto(page, photoRequests) {
  const photo = option('photo', '/usr/lib/python3/dist-packages/skimage/data/astronaut.png');
  const photoScreenshot = option('photo-screenshot', '');
  step('Reset the pose');
  await page.click('#reset');
  await nextFrame(page);
  await nextFrame(page);  // rendered after the reset (continuous streaming)
  const seedIdentity = await page.evaluate(() => window.gaiaViewer.identityId);
  const seedImage = await canvasDigest(page);
  await page.evaluate(() => {  // every status the page shows from now on
    window.statusLog = [];
    new MutationObserver(() => window.statusLog.push(document.getElementById('status').textContent))
      .observe(document.getElementById('status'), { childList: true, characterData: true, subtree: true });
  });

  step(`Create from photo: ${photo}`);
  await page.click('summary:has-text("Identity")');
  await page.setInputFiles('#photo', photo);
  const clicked = Date.now();
  await page.click('#create-photo');
  await page.waitForFunction((seed) => window.gaiaViewer.identityId !== seed, seedIdentity, { polling: 20 });
  const created = Date.now();
  step('wait for the photo identity\'s first displayed frame');
  await page.waitForFunction(() => window.gaiaViewer.displayedIdentityId === window.gaiaViewer.identityId, null,
                             { polling: 20 });
  const shown = Date.now();
  const identity = await page.evaluate(() => window.gaiaViewer.identityId);
  check(/^[0-9a-f]{64}$/.test(identity) && identity !== seedIdentity, `a new identity from the photo (${identity.slice(0, 16)}…)`);
  check((await page.evaluate(() => window.statusLog)).includes('creating identity from photo…'),
        'the status said "creating identity from photo…" meanwhile');
  check(await page.locator('#identity-source').textContent() === 'from a photo', 'the id is marked "from a photo"');
  check(await canvasDigest(page) !== seedImage, 'the photo identity is displayed (the canvas changed)');
  check(photoRequests() === 1, 'one create_identity with a photo was sent');
  console.log(`photo_ms create=${created - clicked} first_frame=${shown - clicked}`);
  await nextFrame(page);
  if (photoScreenshot) await page.screenshot({ path: photoScreenshot });

  step('Create from photo: a uniform grey PNG (no face)');
  const grey = await page.evaluate(() => {
    const c = Object.assign(document.createElement('canvas'), { width: 256, height: 256 });
    const g = c.getContext('2d');
    g.fillStyle = '#808080';
    g.fillRect(0, 0, 256, 256);
    return c.toDataURL('image/png').split(',')[1];
  });
  await page.setInputFiles('#photo', { name: 'grey.png', mimeType: 'image/png', buffer: Buffer.from(grey, 'base64') });
  const errorsBefore = await page.evaluate(() => window.gaiaViewer.errors.length);
  await page.click('#create-photo');
  await page.waitForFunction((n) => window.gaiaViewer.errors.length > n, errorsBefore, { polling: 20 });
  const noFace = await page.locator('#status').textContent();
  check(noFace.startsWith('error: spec.photo: '), `no face: the status line shows "${noFace}"`);
  check(await page.evaluate(() => window.gaiaViewer.identityId) === identity, 'the photo identity stays');
  await nextFrame(page);
  check(true, 'frames go on after the error');

  step('Create from photo: a file over 10 MiB');
  await page.setInputFiles('#photo', { name: 'big.png', mimeType: 'image/png', buffer: Buffer.alloc(10 * 1024 * 1024 + 1) });
  await page.click('#create-photo');
  const big = await page.locator('#status').textContent();
  check(big === 'error: photo: big.png is 10485761 bytes, the limit is 10485760 (10 MiB)', `over 10 MiB: the status line shows "${big}"`);
  check(photoRequests() === 2, 'the page did not send it (2 photo requests in all)');
}

async function main() {
  const url = option('url'), screenshot = option('screenshot'), profile = option('profile');
  const samples = Number(option('samples', '40'));
  const wantedResolution = option('resolution', '');
  const continuous = option('continuous', '1') === '1';
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync'],
    viewport: { width: 1280, height: 820 },
  });
  try {
    const page = context.pages()[0] || await context.newPage();
    page.setDefaultTimeout(kStepTimeoutMs);
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    let photoRequests = 0;  // create_identity messages with a photo the page sent
    page.on('websocket', (ws) => ws.on('framesent', ({ payload }) => {
      if (typeof payload === 'string' && payload.startsWith('{"create_identity"') && payload.includes('"photo":"')) ++photoRequests;
    }));

    step('load the page');
    await page.goto(url);
    check(await page.title() === 'GAIA viewer', 'page loaded (title "GAIA viewer")');
    step('wait for 3 streamed frames');
    await page.waitForFunction(() => window.gaiaViewer.framesDisplayed >= 3, null, { polling: 50 });
    check(true, 'frames stream onto the canvas');
    if (wantedResolution) {
      step(`switch to ${wantedResolution}²`);
      await page.selectOption('#resolution', wantedResolution);
      await page.waitForFunction((r) => document.getElementById('view').width === r, Number(wantedResolution),
                                 { polling: 50 });
    }
    const resolution = await page.evaluate(() => document.getElementById('view').width);

    // Move the jaw slider with the mouse; the canvas must show a different image.
    step('continuous streaming off, wait for the newest frame');
    await setContinuous(page, false);
    await settled(page);
    const before = await canvasDigest(page);
    const movedAt = await page.evaluate(() => window.gaiaViewer.latencies.length);
    step('drag the jaw slider');
    await dragSlider(page, '#jaw', 0.95);
    const jaw = Number(await page.locator('#jaw').inputValue());
    check(jaw > 0.3, `jaw slider moved to ${jaw.toFixed(3)}`);
    step('wait for the frame reflecting the drag, then the newest');
    await page.waitForFunction((n) => window.gaiaViewer.latencies.length > n, movedAt, { polling: 50 });
    await settled(page);
    const after = await canvasDigest(page);
    check(after !== before, 'the displayed image changed after the slider moved');

    // The FPS readout: > 0 and live (continuous streaming on).
    step('continuous streaming on, wait for FPS > 0 and 5 more frames');
    await setContinuous(page, true);
    await page.waitForFunction(() => Number(document.getElementById('fps').textContent) > 0, null, { polling: 50 });
    const fps1 = Number(await page.locator('#fps').textContent());
    const shown = await page.evaluate(() => window.gaiaViewer.framesDisplayed);
    await page.waitForFunction((n) => window.gaiaViewer.framesDisplayed >= n + 5, shown, { polling: 50 });
    check(fps1 > 0, `FPS readout is ${fps1} > 0`);
    check(true, 'FPS readout is live (5 more frames displayed while it reads > 0)');

    // Interaction latency over `samples` slider moves.
    step(`${samples} timed slider moves`);
    await setContinuous(page, continuous);
    await page.evaluate(() => { window.gaiaViewer.latencies.length = 0; window.gaiaViewer.serverMs.length = 0; });
    for (let i = 0; i < samples; ++i) await timedMove(page, 'expr-1', i % 2 ? 2.5 : -1.5);
    const { latencies, serverMs } = await page.evaluate(() => window.gaiaViewer);
    const browser = latencies.slice().sort((a, b) => a - b), server = serverMs.slice().sort((a, b) => a - b);
    console.log(`latency_ms median=${percentile(browser, 0.5).toFixed(1)} p95=${percentile(browser, 0.95).toFixed(1)} ` +
                `samples=${browser.length} resolution=${resolution} continuous=${continuous ? 1 : 0} ` +
                `fps=${await page.locator('#fps').textContent()}`);
    console.log(`server_ms median=${percentile(server, 0.5).toFixed(1)} p95=${percentile(server, 0.95).toFixed(1)}`);
    await setContinuous(page, true);

    // The buttons: play the demo track, switch to PNG, download the current avatar as a .ply.
    step('play the demo track, wait for 11 frames');
    await page.click('#play');
    await page.waitForFunction(() => document.getElementById('play').classList.contains('on'), null, { polling: 50 });
    await nextFrame(page);
    const demoFirst = await canvasDigest(page);
    for (let i = 0; i < 10; ++i) await nextFrame(page);
    check(await canvasDigest(page) !== demoFirst, 'the demo track animates the avatar');
    step('stop the demo, switch to PNG');
    await page.click('#play');
    await page.selectOption('#format', 'PNG');
    await page.waitForFunction(() => window.gaiaViewer.lastFormat === 'PNG', null, { polling: 50 });
    check(true, 'PNG frames after switching the format');
    step('switch to JPEG, download the .ply');
    await page.selectOption('#format', 'JPEG');
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
    const ply = require('fs').readFileSync(await download.path());
    const gaussians = await page.evaluate(() => window.gaiaViewer.model.info.gaussians);
    check(ply.subarray(0, 4).toString() === 'ply\n' && ply.includes(`element vertex ${gaussians}\n`),
          `Download .ply gives a 3DGS .ply (${download.suggestedFilename()}, ${ply.length} bytes)`);

    // A pleasant pose for the screenshot.
    step('pose and screenshot');
    for (const [id, v] of [['expr-1', 1.2], ['expr-3', 0.8], ['jaw', 0.12], ['head-yaw', 0.25], ['gaze-yaw', 0.15]]) {
      await timedMove(page, id, v);
    }
    await nextFrame(page);
    await page.screenshot({ path: screenshot });
    check((await page.evaluate(() => window.gaiaViewer.errors)).length === 0, 'no error events from the server');

    await clientSideRendering(page, option('client-screenshot', ''));
    await createFromPhoto(page, () => photoRequests);
    check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
    console.log('viewer_test: ok');
  } catch (e) {
    const page = context.pages()[0];
    throw new Error(`in step "${currentStep}": ${e.message}\npage state: ${page ? await pageState(page) : 'no page'}`);
  } finally {
    await context.close();
  }
}

main().catch((e) => {
  console.error(`viewer_test: ${e.message}`);
  process.exit(1);
});
