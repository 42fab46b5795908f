// The metrics of docs/EVALUATION.md, items 1–6 and 8, from the evaluation set with each render's
// gaia-tool record (`render`, renders.json) and judge result (`judge`) attached. Every function
// returns plain JSON for report.json. Item 7 is lib/stream_metrics.js.
'use strict';
const { EXPRESSIONS, SEEDS } = require('./eval_set');
const { EXPRESSIONS: CLASSES, descriptorDistance, topExpression } = require('./face_judge');
const { mouthOpening, eyeAspectRatio, mean, pearson, stepMonotonicity, dist } = require('./face_measures');
const { solvePnp, yawPitch, matMul } = require('./pnp');

const SAME_PERSON = 0.6;  // face-api / dlib descriptor threshold
const face = (r) => r.judge && r.judge.face;
const ratio = (n, d) => (d ? n / d : NaN);
const bySeed = (set, seed, pred) => set.filter((r) => r.seed === seed && pred(r));
const neutral = (set, seed) => bySeed(set, seed, (r) => r.kind === 'expression' && r.expression === 'neutral')[0];
const isCoreView = (r) => Math.abs(r.yaw_deg) <= 30 && Math.abs(r.pitch_deg) <= 15;

// The frontal neutral render counts as the view "frontal".
function views(set) {
  return set.filter((r) => r.kind === 'view' || (r.kind === 'expression' && r.expression === 'neutral'))
    .map((r) => ({ ...r, view: r.kind === 'view' ? r.view : 'frontal' }));
}

function detection(set) {
  const v = views(set);
  const names = [...new Set(v.map((r) => r.view))];
  const by_view = {};
  for (const name of names) {
    const rs = v.filter((r) => r.view === name);
    const hits = rs.filter(face);
    by_view[name] = { yaw: rs[0].yaw_deg, pitch: rs[0].pitch_deg, detected: hits.length, total: rs.length,
                      rate: ratio(hits.length, rs.length), mean_score: mean(hits.map((r) => face(r).score)) };
  }
  const rate = (rs) => ratio(rs.filter(face).length, rs.length);
  return { by_view, core_rate: rate(v.filter(isCoreView)), wide_rate: rate(v.filter((r) => !isCoreView(r))) };
}

function diversity(set) {
  const d = SEEDS.map((s) => neutral(set, s)).filter(face).map((r) => ({ seed: r.seed, descriptor: face(r).descriptor }));
  const distances = [];
  for (let i = 0; i < d.length; ++i) {
    for (let j = i + 1; j < d.length; ++j) distances.push(descriptorDistance(d[i].descriptor, d[j].descriptor));
  }
  return { seeds: SEEDS.length, detected: d.length, pairs: distances.length,
           different_fraction: ratio(distances.filter((x) => x > SAME_PERSON).length, distances.length),
           mean_distance: mean(distances), min_distance: Math.min(...distances), max_distance: Math.max(...distances) };
}

// Per seed: its neutral frontal render against each other expression (frontal) and each view;
// a render without a detected face counts as not the same person.
function consistency(set) {
  const rows = [];
  for (const seed of SEEDS) {
    const ref = face(neutral(set, seed));
    for (const r of bySeed(set, seed, (x) => (x.kind === 'expression' && x.expression !== 'neutral') || x.kind === 'view')) {
      const d = ref && face(r) ? descriptorDistance(ref.descriptor, face(r).descriptor) : null;
      rows.push({ seed, what: r.kind === 'view' ? r.view : r.expression, core: r.kind === 'expression' || isCoreView(r), distance: d });
    }
  }
  const summary = (rs) => ({ comparisons: rs.length, same_fraction: ratio(rs.filter((x) => x.distance !== null && x.distance < SAME_PERSON).length, rs.length),
                             mean_distance: mean(rs.filter((x) => x.distance !== null).map((x) => x.distance)),
                             undetected: rs.filter((x) => x.distance === null).length });
  const by_what = {};
  for (const what of [...new Set(rows.map((x) => x.what))]) by_what[what] = summary(rows.filter((x) => x.what === what));
  return { core: summary(rows.filter((x) => x.core)), wide: summary(rows.filter((x) => !x.core)), by_what };
}

// Confusion matrix of the commanded expressions (rows) against the expression net's top-1
// (columns: the 7 classes, then "no face"), frontal renders.
function expression(set) {
  const rows = {};
  for (const e of EXPRESSIONS) {
    const counts = Object.fromEntries([...CLASSES, 'no face'].map((c) => [c, 0]));
    const rs = set.filter((r) => r.kind === 'expression' && r.expression === e.name);
    let hits = 0;
    for (const r of rs) {
      const top = face(r) ? topExpression(face(r).expressions) : 'no face';
      counts[top] += 1;
      hits += e.expect.includes(top) ? 1 : 0;
    }
    rows[e.name] = { label: e.label || e.name, expect: e.expect, total: rs.length, counts, accuracy: ratio(hits, rs.length),
                     mean_expect_probability: mean(rs.filter(face).map((r) => e.expect.reduce((s, c) => s + face(r).expressions[c], 0))) };
  }
  return rows;
}

// A sweep per seed: the commanded values (the neutral render first) against a landmark measure.
function sweep(set, kind, command, measure) {
  const per_seed = [];
  for (const seed of SEEDS) {
    const points = [neutral(set, seed), ...bySeed(set, seed, (r) => r.kind === kind)]
      .map((r) => ({ x: r.kind === kind ? r[command] : 0, y: face(r) ? measure(face(r).landmarks) : null }));
    const ok = points.filter((p) => p.y !== null);
    per_seed.push({ seed, commanded: points.map((p) => p.x), measured: points.map((p) => p.y), undetected: points.length - ok.length,
                    r: ok.length === points.length ? pearson(ok.map((p) => p.x), ok.map((p) => p.y)) : NaN,
                    monotonic: ok.length === points.length ? stepMonotonicity(ok.map((p) => p.y)) : NaN });
  }
  const valid = per_seed.filter((s) => Number.isFinite(s.r));
  return { seeds: per_seed.length, complete: valid.length, mean_r: mean(valid.map((s) => s.r)), min_r: Math.min(...valid.map((s) => s.r)),
           monotonic_seeds: ratio(per_seed.filter((s) => s.monotonic === 1).length, per_seed.length),
           mean_step_monotonicity: mean(valid.map((s) => s.monotonic)), per_seed };
}

const jawSweep = (set) => sweep(set, 'jaw', 'jaw', mouthOpening);
// Closure against −EAR, so that a faithful eyelid gives r → +1.
const eyelidSweep = (set) => sweep(set, 'eyelids', 'eyelids', (l) => -eyeAspectRatio(l));

function rotationOf(m16) {
  return [[m16[0], m16[1], m16[2]], [m16[4], m16[5], m16[6]], [m16[8], m16[9], m16[10]]];
}

// Pose of one render from its detected inner landmarks (17–67) and the head's rest landmarks,
// against the true model→camera rotation (camera · head_to_world).
function estimatePose(render, landmarks) {
  const idx = [];
  for (let i = 17; i < 68; ++i) if (render.landmarks_rest[i]) idx.push(i);
  if (idx.length < 6) return null;
  const cam = render.camera;
  const K = { fx: cam.fx, fy: cam.fy, cx: cam.cx, cy: cam.cy };
  const est = solvePnp(idx.map((i) => render.landmarks_rest[i]), idx.map((i) => landmarks[i]), K);
  const truth = yawPitch(matMul(rotationOf(cam.world_to_camera), rotationOf(render.head_to_world)));
  const got = yawPitch(est.R);
  return { true_yaw: truth.yaw, true_pitch: truth.pitch, yaw: got.yaw, pitch: got.pitch, rms_px: est.rms };
}

function pose(set) {
  const rows = views(set).filter(face).map((r) => ({ view: r.view, core: isCoreView(r), ...estimatePose(r.render, face(r).landmarks) }))
    .filter((x) => Number.isFinite(x.yaw));
  const mae = (rs, k) => mean(rs.map((x) => Math.abs(x[k] - x[`true_${k}`])));
  const by_view = {};
  for (const v of [...new Set(rows.map((x) => x.view))]) {
    const rs = rows.filter((x) => x.view === v);
    by_view[v] = { n: rs.length, true_yaw: mean(rs.map((x) => x.true_yaw)), true_pitch: mean(rs.map((x) => x.true_pitch)),
                   mean_yaw: mean(rs.map((x) => x.yaw)), mean_pitch: mean(rs.map((x) => x.pitch)),
                   yaw_mae: mae(rs, 'yaw'), pitch_mae: mae(rs, 'pitch'), rms_px: mean(rs.map((x) => x.rms_px)) };
  }
  const core = rows.filter((x) => x.core), wide = rows.filter((x) => !x.core);
  return { core: { n: core.length, yaw_mae: mae(core, 'yaw'), pitch_mae: mae(core, 'pitch') },
           wide: { n: wide.length, yaw_mae: mae(wide, 'yaw'), pitch_mae: mae(wide, 'pitch') }, by_view };
}

// Detected landmarks against the head's embedding projected into frontal neutral renders.
const GROUPS = { jaw: [0, 16], brows: [17, 26], nose: [27, 35], eyes: [36, 47], outer_lips: [48, 59], inner_lips: [60, 67] };
function embeddingFit(set) {
  const rs = SEEDS.map((s) => neutral(set, s)).filter(face);
  const errs = Array.from({ length: 68 }, () => []);
  for (const r of rs) {
    const l = face(r).landmarks;
    r.render.landmarks_2d.forEach((p, i) => { if (p) errs[i].push(dist(p, l[i])); });
  }
  const group = (a, b) => mean(errs.slice(a, b + 1).flat());
  const out = { renders: rs.length, inner_px: group(17, 67), all_px: group(0, 67), per_point_px: errs.map(mean) };
  for (const [g, [a, b]] of Object.entries(GROUPS)) out[`${g}_px`] = group(a, b);
  return out;
}

module.exports = { SAME_PERSON, detection, diversity, consistency, expression, jawSweep, eyelidSweep, pose, embeddingFit,
                   estimatePose, rotationOf };
