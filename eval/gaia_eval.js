#!/usr/bin/env node
// ./gaia eval after the build: renders the evaluation set (gaia-tool render-set), streams the
// demo track through gaia-server to gaia-client replay, judges every image with face-api's nets
// (judge.js, in parallel processes) and writes the report (docs/EVALUATION.md describes it all).
//
//   node eval/gaia_eval.js [--build build/release] [--out out/eval] [--jobs 2] [--models DIR]
//       [--head-model procedural|FILE.npz] [--generator procedural|neural] [--weights W.safetensors]
//       [--uv-resolution T] [--baseline OLD/report.json] [--docs]
//
// --head-model, --generator, --weights and --uv-resolution go to gaia-tool and gaia-server alike.
// --docs also writes docs/EVALUATION.md, docs/EVALUATION.json and docs/images/eval-landmarks.png.
// Usage errors exit 2, failures 1 (naming the step).
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const { evaluationSet, renderList, SEEDS, STREAM_SEED, RESOLUTION } = require('./lib/eval_set');
const { judgeAll } = require('./lib/judge_pool');
const { checkImages, judgeCheck } = require('./lib/judge_check');
const metrics = require('./lib/metrics');
const { streamMetrics } = require('./lib/stream_metrics');
const { readNpz } = require('./lib/npz');
const { readRgb } = require('./lib/images');
const { writeLandmarkPicture } = require('./lib/landmark_picture');
const { markdown, targetRows } = require('./lib/report');

const ROOT = path.resolve(__dirname, '..');
const STREAM_FPS = 25;

function usage(message) {
  process.stderr.write(`gaia eval: ${message}\n`);
  process.exit(2);
}

function parseArgs(argv) {
  const a = { build: 'build/release', out: 'out/eval', jobs: 2, models: null, head_model: 'procedural', generator: 'procedural',
              weights: '', uv_resolution: 256, baseline: null, docs: false };
  const flags = { '--build': 'build', '--out': 'out', '--jobs': 'jobs', '--models': 'models', '--head-model': 'head_model',
                  '--generator': 'generator', '--weights': 'weights', '--uv-resolution': 'uv_resolution', '--baseline': 'baseline' };
  for (let i = 0; i < argv.length; ++i) {
    let [flag, value] = argv[i].split(/=(.*)/s);
    if (flag === '--docs') { a.docs = true; continue; }
    if (!(flag in flags)) usage(`unknown flag '${flag}' (see eval/gaia_eval.js)`);
    if (value === undefined) value = i + 1 < argv.length ? argv[++i] : usage(`${flag}: missing value`);
    a[flags[flag]] = value;
  }
  a.jobs = Number(a.jobs);
  if (!Number.isInteger(a.jobs) || a.jobs < 1 || a.jobs > 64) usage(`--jobs: '${a.jobs}', must be an integer in [1, 64]`);
  return a;
}

// Flags that gaia-tool and gaia-server share.
function sceneFlags(a) {
  return ['--head-model', a.head_model, '--generator', a.generator, '--uv-resolution', String(a.uv_resolution),
          ...(a.weights ? ['--weights', a.weights] : [])];
}

function run(step, bin, args) {
  const r = spawnSync(bin, args, { stdio: ['ignore', 'inherit', 'inherit'] });
  if (r.error) throw new Error(`${step}: ${bin}: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`${step}: ${path.basename(bin)} exited with status ${r.status}`);
}

function timed(fn) {
  const start = process.hrtime.bigint();
  const result = fn();
  const seconds = () => Number(process.hrtime.bigint() - start) / 1e9;
  return result instanceof Promise ? result.then((v) => [v, seconds()]) : [result, seconds()];
}

function renderSet(a, dir) {
  const set = evaluationSet();
  fs.mkdirSync(dir, { recursive: true });
  const list = path.join(dir, '..', 'set.json');
  fs.writeFileSync(list, JSON.stringify(renderList(set), null, 1) + '\n');
  run('render', path.join(a.build, 'tools', 'gaia-tool'), ['render-set', list, '--out', dir, '--resolution', String(RESOLUTION), ...sceneFlags(a)]);
  const records = JSON.parse(fs.readFileSync(path.join(dir, 'renders.json'), 'utf8')).renders;
  set.forEach((r, i) => { r.render = records[i]; r.file = path.join(dir, records[i].image); });
  return set;
}

async function waitForAddress(log, child) {
  for (let i = 0; i < 600; ++i) {
    const text = fs.existsSync(log) ? fs.readFileSync(log, 'utf8') : '';
    const m = /listening on ([0-9.]+:[0-9]+)/.exec(text);
    if (m) return m[1];
    if (child.exitCode !== null) throw new Error(`stream: gaia-server exited (${child.exitCode}):\n${text}`);
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error('stream: gaia-server did not report its address within 60 s');
}

// gaia-server on loopback, the demo track replayed losslessly as JPEG frames.
async function stream(a, dir) {
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  const log = path.join(dir, 'server.log');
  const out = fs.openSync(log, 'w');
  const server = spawn(path.join(a.build, 'server', 'gaia-server'), ['--host', '127.0.0.1', '--port', '0', ...sceneFlags(a)],
                       { stdio: ['ignore', out, out] });
  const stopped = new Promise((r) => server.on('exit', r));
  try {
    const address = await waitForAddress(log, server);
    const client = path.join(a.build, 'client', 'gaia-client');
    const track = path.join(dir, 'demo-track.npz'), frames = path.join(dir, 'frames');
    run('stream', client, ['make-demo-track', track, '--fps', String(STREAM_FPS)]);
    run('stream', client, ['--server', address, 'replay', track, '--seed', String(STREAM_SEED), '--out', frames,
                           '--resolution', String(RESOLUTION), '--policy', 'lossless']);
    const files = fs.readdirSync(frames).filter((f) => f.endsWith('.jpg')).sort();
    return { track: readNpz(track), frames: files.map((f) => path.join(frames, f)) };
  } finally {
    server.kill('SIGTERM');
    await stopped;
    fs.closeSync(out);
  }
}

// CPU seconds of this process and of its waited-for children (the tools, the server, the judges):
// /proc/self/stat utime, stime, cutime, cstime (Linux clock ticks, 100 per second).
function cpuSeconds() {
  try {
    const fields = fs.readFileSync('/proc/self/stat', 'utf8').split(') ')[1].split(' ');
    return fields.slice(11, 15).reduce((s, x) => s + Number(x), 0) / 100;
  } catch (e) {
    return NaN;
  }
}

function describeMachine() {
  const cpus = os.cpus();
  return `${cpus.length} × ${cpus[0] ? cpus[0].model.trim() : 'unknown CPU'}, ${(os.totalmem() / 2 ** 30).toFixed(0)} GiB`;
}

function commit() {
  const head = spawnSync('git', ['-C', ROOT, 'rev-parse', '--short', 'HEAD'], { encoding: 'utf8' });
  const dirty = spawnSync('git', ['-C', ROOT, 'status', '--porcelain', '--untracked-files=no'], { encoding: 'utf8' });
  return `${(head.stdout || 'unknown').trim()}${dirty.stdout && dirty.stdout.trim() ? ' (with local changes)' : ''}`;
}

function picture(set, file) {
  const pick = (seed, what) => set.find((r) => r.seed === seed && (r.expression === what || r.view === what));
  const tiles = [];
  const [a, b, c] = SEEDS;
  for (const seed of [a, b]) for (const e of ['neutral', 'smile', 'surprise', 'frown']) tiles.push(pick(seed, e));
  for (const v of ['yaw-45', 'yaw-30', 'yaw+30', 'yaw+45']) tiles.push(pick(c, v));
  writeLandmarkPicture(file, tiles.map((r) => ({ image: readRgb(r.file), face: r.judge.face, caption: `${r.seed} ${r.expression || r.view}` })),
                       { columns: 4, tile: 352 });
  return [a, b, c];
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const baseline = a.baseline ? JSON.parse(fs.readFileSync(a.baseline, 'utf8')) : null;
  const t0 = process.hrtime.bigint();
  fs.mkdirSync(a.out, { recursive: true });
  const [set, render_s] = timed(() => renderSet(a, path.join(a.out, 'renders')));
  const [streamed, stream_s] = await timed(() => stream(a, path.join(a.out, 'stream')));
  const check = checkImages(path.join(a.out, 'judge-check'));
  const tasks = [...set.map((r) => ({ file: r.file, nets: r.nets })), ...streamed.frames.map((f) => ({ file: f, nets: 'all' })),
                 ...Object.values(check).map((f) => ({ file: f, nets: 'all' }))];
  process.stderr.write(`gaia eval: judging ${tasks.length} images in ${a.jobs} processes\n`);
  const [results, judge_s] = await timed(() => judgeAll(tasks, { jobs: a.jobs, workDir: path.join(a.out, 'judge'), models: a.models }));
  set.forEach((r, i) => { r.judge = results[i]; });
  const frames = results.slice(set.length, set.length + streamed.frames.length);
  const checkResults = Object.fromEntries(Object.keys(check).map((k, i) => [k, results[set.length + frames.length + i]]));

  const reference = set.find((r) => r.seed === STREAM_SEED && r.expression === 'neutral');
  const report = {
    config: { head_model: a.head_model, generator: a.generator, weights: a.weights || null, uv_resolution: Number(a.uv_resolution),
              resolution: RESOLUTION, seeds: SEEDS, stream_seed: STREAM_SEED, jobs: a.jobs, commit: commit(), machine: describeMachine() },
    renders: set.length,
    judge_check: judgeCheck(checkResults),
    detection: metrics.detection(set), diversity: metrics.diversity(set), consistency: metrics.consistency(set),
    expression: metrics.expression(set), jaw: metrics.jawSweep(set), eyelids: metrics.eyelidSweep(set),
    pose: metrics.pose(set), embedding_fit: metrics.embeddingFit(set),
    stream: streamMetrics(streamed.track, frames, reference, STREAM_FPS),
  };
  report.picture_seeds = picture(set, path.join(a.out, 'eval-landmarks.png'));
  report.targets = targetRows(report);
  report.timing = { render_s, stream_s, judge_s, total_s: Number(process.hrtime.bigint() - t0) / 1e9, cpu_s: cpuSeconds() };

  fs.writeFileSync(path.join(a.out, 'report.json'), JSON.stringify(report, null, 1) + '\n');
  fs.writeFileSync(path.join(a.out, 'report.md'), markdown(report, { picture: 'eval-landmarks.png', baseline }));
  if (a.docs) {
    fs.writeFileSync(path.join(ROOT, 'docs', 'EVALUATION.md'), markdown(report, { picture: 'images/eval-landmarks.png', baseline }));
    fs.writeFileSync(path.join(ROOT, 'docs', 'EVALUATION.json'), JSON.stringify(report, null, 1) + '\n');
    fs.copyFileSync(path.join(a.out, 'eval-landmarks.png'), path.join(ROOT, 'docs', 'images', 'eval-landmarks.png'));
  }
  for (const t of report.targets) {
    process.stdout.write(`${t.met ? 'met   ' : 'missed'}  ${t.metric}: ${Number.isFinite(t.measured) ? +t.measured.toFixed(3) : '—'} (target ${t.target})\n`);
  }
  process.stdout.write(`gaia eval: wrote ${path.join(a.out, 'report.md')} and report.json in ${report.timing.total_s.toFixed(0)} s` +
                       `${report.judge_check.pass ? '' : ' — the judge check FAILED'}\n`);
}

main().catch((e) => {
  process.stderr.write(`gaia eval: ${e.message}\n`);
  process.exit(1);
});
