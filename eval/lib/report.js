// The report of ./gaia eval: report.json (every figure) and report.md, which is the whole of
// docs/EVALUATION.md — the definitions, the targets of issue 16 beside the measured values, the
// tables and the picture — so that the committed copy is exactly what the command writes.
// New target rows (e.g. issue 17's photo metrics) go into TARGETS with the section that measures
// them; `baseline` (an earlier report.json) adds a "before" column.
'use strict';
const { SEEDS, STREAM_SEED, RESOLUTION, EXPRESSIONS, VIEWS, JAW_SWEEP, EYELID_SWEEP } = require('./eval_set');
const { DETECTOR, EXPRESSIONS: CLASSES } = require('./face_judge');

const pct = (x) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)} %` : '—');
const num = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : '—');
const deg = (x) => (Number.isFinite(x) ? `${x.toFixed(1)}°` : '—');
const get = (obj, path) => path.split('.').reduce((o, k) => (o == null ? undefined : o[k]), obj);

// Issue 16's targets ([identity]): metric, where the value lives in report.json, its format, the
// target and the test it must pass.
const TARGETS = [
  { metric: 'detected, |yaw| ≤ 30°, pitch ±15°', path: 'detection.core_rate', fmt: pct, target: '≥ 99 %', met: (v) => v >= 0.99 },
  { metric: 'detected, yaw ±45°', path: 'detection.wide_rate', fmt: pct, target: '≥ 90 %', met: (v) => v >= 0.90 },
  { metric: 'identity diversity: distinct-seed pairs > 0.6', path: 'diversity.different_fraction', fmt: pct, target: '≥ 90 %', met: (v) => v >= 0.90 },
  { metric: 'identity consistency: expressions and ±30° views < 0.6', path: 'consistency.core.same_fraction', fmt: pct, target: '≥ 95 %', met: (v) => v >= 0.95 },
  { metric: 'smile → happy', path: 'expression.smile.accuracy', fmt: pct, target: '≥ 90 %', met: (v) => v >= 0.90 },
  { metric: 'jaw open + brows raised → surprised', path: 'expression.surprise.accuracy', fmt: pct, target: '≥ 90 %', met: (v) => v >= 0.90 },
  { metric: 'frown + brow furrow → angry/sad/disgusted', path: 'expression.frown.accuracy', fmt: pct, target: '≥ 85 %', met: (v) => v >= 0.85 },
  { metric: 'neutral → neutral', path: 'expression.neutral.accuracy', fmt: pct, target: '≥ 80 %', met: (v) => v >= 0.80 },
  { metric: 'jaw faithfulness (Pearson r, jaw sweep)', path: 'jaw.mean_r', fmt: num, target: '≥ 0.95', met: (v) => v >= 0.95 },
  { metric: 'eyelid faithfulness (Pearson r, eyelid sweep)', path: 'eyelids.mean_r', fmt: num, target: '≥ 0.95', met: (v) => v >= 0.95 },
  { metric: 'pose from landmarks, |yaw| ≤ 30°: yaw MAE', path: 'pose.core.yaw_mae', fmt: deg, target: '≤ 5°', met: (v) => v <= 5 },
];

function targetRows(report) {
  return TARGETS.map((t) => {
    const v = get(report, t.path);
    return { metric: t.metric, measured: v, target: t.target, met: Number.isFinite(v) ? t.met(v) : false };
  });
}

// A markdown table; a "|" inside a cell is escaped.
function table(header, rows) {
  const line = (cells) => `| ${cells.map((c) => String(c).replace(/\|/g, '\\|')).join(' | ')} |`;
  return [line(header), `| ${header.map(() => '---').join(' | ')} |`, ...rows.map(line)].join('\n');
}

function targetsSection(report, baseline) {
  const header = ['metric', ...(baseline ? ['before'] : []), 'measured', 'target (issue 16)', 'met'];
  const rows = TARGETS.map((t) => {
    const v = get(report, t.path);
    const before = baseline ? [t.fmt(get(baseline, t.path))] : [];
    return [t.metric, ...before, t.fmt(v), t.target, Number.isFinite(v) && t.met(v) ? 'yes' : 'no'];
  });
  rows.push(['identity creation at T = 256', ...(baseline ? ['—'] : []), 'not measured here (benchmark: docs/PERFORMANCE.md)', '≤ 50 ms, bit-identical', '—']);
  return table(header, rows);
}

function judgeCheckSection(c) {
  const photo = (p) => (p.detected ? `detected, score ${num(p.score, 3)}; ${p.in_box}/68 points in the box, all 68 in the box grown 10 %: ${p.all_in_grown_box ? 'yes' : 'no'}` : 'not detected');
  return table(['check', 'result'], [
    ['astronaut.png', photo(c.astronaut)], ['camera.png', photo(c.camera)],
    ['descriptor distance astronaut ↔ camera (two people: > 0.6)', num(c.photos_distance, 3)],
    ['uniform grey 512²: no face', c.blank_has_face ? 'FACE FOUND' : 'no face'],
    ['seeded RGB noise 512²: no face', c.noise_has_face ? 'FACE FOUND' : 'no face'],
    ['the same image twice: identical output', c.deterministic ? 'yes' : 'NO'],
    ['all checks', c.pass ? 'pass' : 'FAIL'],
  ]);
}

function detectionSection(d) {
  const rows = Object.entries(d.by_view).map(([v, x]) => [v, `${x.yaw}°`, `${x.pitch}°`, `${x.detected}/${x.total}`, pct(x.rate), num(x.mean_score, 3)]);
  return table(['view', 'yaw', 'pitch', 'detected', 'rate', 'mean score'], rows);
}

function consistencySection(c) {
  const rows = Object.entries(c.by_what).map(([w, x]) => [w, pct(x.same_fraction), num(x.mean_distance, 3), `${x.undetected}`]);
  return table(['against the neutral frontal render', '< 0.6', 'mean distance', 'no face'], rows);
}

function expressionSection(e) {
  const cols = [...CLASSES, 'no face'];
  const rows = Object.values(e).map((x) => [`${x.label} (→ ${x.expect.join('/')})`, ...cols.map((c) => `${x.counts[c]}`), pct(x.accuracy), num(x.mean_expect_probability, 3)]);
  return table(['commanded', ...cols, 'top-1 hit', 'mean p(expected)'], rows);
}

function sweepSection(s, unit) {
  const rows = s.per_seed.map((p) => [`${p.seed}`, p.measured.map((y) => (y === null ? '—' : num(y, 3))).join(' '), num(p.r, 3), pct(p.monotonic)]);
  return `${table(['seed', `measured at ${unit}`, 'r', 'increasing steps'], rows)}\n\nMean r ${num(s.mean_r, 3)} (min ${num(s.min_r, 3)}) over ${s.complete}/${s.seeds} complete sweeps; monotonic sweeps ${pct(s.monotonic_seeds)}.`;
}

function poseSection(p) {
  const rows = Object.entries(p.by_view).map(([v, x]) => [v, `${x.n}`, deg(x.true_yaw), deg(x.mean_yaw), deg(x.yaw_mae), deg(x.true_pitch), deg(x.mean_pitch), deg(x.pitch_mae), num(x.rms_px, 1)]);
  return table(['view', 'n', 'true yaw', 'mean estimate', 'yaw MAE', 'true pitch', 'mean estimate', 'pitch MAE', 'reprojection RMS px'], rows);
}

function embeddingSection(f) {
  return table(['points', 'mean distance (px at 512²)'], [
    ['inner 17–67 (used by PnP)', num(f.inner_px, 1)], ['jaw line 0–16 (silhouette)', num(f.jaw_px, 1)],
    ['brows 17–26', num(f.brows_px, 1)], ['nose 27–35', num(f.nose_px, 1)], ['eyes 36–47', num(f.eyes_px, 1)],
    ['outer lips 48–59', num(f.outer_lips_px, 1)], ['inner lips 60–67', num(f.inner_lips_px, 1)],
  ]);
}

function streamSection(s) {
  const phases = Object.entries(s.phases).map(([p, x]) => [p, `${x.frames}`, Object.entries(x.counts).filter(([, n]) => n > 0).map(([k, n]) => `${k} ${n}`).join(', ')]);
  const timeline = s.timeline.filter((_, t) => t % 10 === 0).map((r) => [num(r.t, 1), r.phase, num(r.jaw, 3), r.detected ? num(r.mouth, 3) : '—', num(r.eyelids, 2),
    r.detected ? num(r.ear, 3) : '—', r.detected ? `${r.top} ${num(r.top_p, 2)}` : 'no face', r.detected ? num(r.distance, 3) : '—', deg(r.true_yaw), r.detected ? deg(r.yaw) : '—']);
  return [
    table(['measure', 'value'], [
      ['frames received / judged with a face', `${s.received}/${s.frames} / ${s.detected}`],
      ['identity: frames < 0.6 from the seed\'s neutral render', pct(s.identity.same_fraction)],
      ['identity: mean / max distance', `${num(s.identity.mean_distance, 3)} / ${num(s.identity.max_distance, 3)}`],
      ['jaw: Pearson r (jaw_pose x vs mouth opening)', num(s.jaw_r, 3)],
      ['eyelids: Pearson r (closure vs −EAR)', num(s.eyelid_r, 3)],
      ['head yaw from landmarks: MAE', deg(s.yaw_mae)],
    ]),
    '',
    table(['phase', 'frames', 'top-1 expression'], phases),
    '',
    'Every 10th frame (0.4 s):',
    '',
    table(['t (s)', 'phase', 'jaw', 'mouth opening', 'eyelids', 'EAR', 'top expression', 'distance', 'true yaw', 'estimated yaw'], timeline),
  ].join('\n');
}

function markdown(report, { picture, baseline }) {
  const c = report.config;
  const expr = EXPRESSIONS.map((e) => `${e.label || e.name} \`${JSON.stringify(e.params)}\``).join('; ');
  return `# Evaluation: the avatars judged by trained face models

\`./gaia eval\` builds, renders a fixed evaluation set through the real pipeline, streams the demo
track through gaia-server, runs face-api's trained nets on every image and writes
\`out/eval/report.json\` and \`out/eval/report.md\`. This file is that report (\`./gaia eval --docs\`
writes it here, with the picture and \`docs/EVALUATION.json\`).

Measured on: head model \`${c.head_model}\`, generator \`${c.generator}\`${c.weights ? ` (weights \`${c.weights}\`)` : ''}, commit \`${c.commit}\`,
${c.machine}; render ${num(report.timing.render_s, 0)} s, stream ${num(report.timing.stream_s, 0)} s, judge ${num(report.timing.judge_s, 0)} s (${c.jobs} processes), total ${num(report.timing.total_s, 0)} s wall, ${num(report.timing.cpu_s, 0)} s CPU.
${baseline ? `"before": \`${baseline.config.commit}\` (${baseline.config.head_model}, ${baseline.config.generator}).\n` : ''}
![landmarks](${picture})

*Renders of the evaluation set (seeds ${report.picture_seeds.join(', ')}) with the detector's box (green), the 68
detected landmarks (red, contours yellow) and the expression net's top class.*

## Targets

${targetsSection(report, baseline)}

Targets are issue 16's; they are reported, not asserted by any test. Issue 17's photo metrics
will add rows here.

## How it is measured

**The judge** (\`eval/judge.js\`, \`eval/lib/face_judge.js\`): \`@vladmandic/face-api\` 1.7.15 (MIT) on
\`@tensorflow/tfjs\` 4.22.0 with the wasm backend (single-threaded, SIMD), pinned by
\`eval/package-lock.json\`; the weights are the package's own \`model/\` files. One process loads the
four nets once — SSD MobileNet v1 (detector), the 68-point landmark net, the 128-d recognition net
(dlib-style ResNet) and the 7-class expression net — and analyses a list of images; \`./gaia eval\`
runs ${c.jobs} such processes side by side. Detector options: \`minConfidence\` ${DETECTOR.minConfidence},
\`maxResults\` ${DETECTOR.maxResults} (non-maximum suppression at IoU 0.5, face-api's default; the net sees the image
resized to 512²). Of the faces found, the one with the largest box is judged. "No face" means no
detection scored ≥ ${DETECTOR.minConfidence}. The judge is deterministic: the same image gives identical output in
one process or two (checked below and by the \`eval\` ctest), and two runs of \`./gaia eval\` give
the same figures.

**The evaluation set** (\`eval/lib/eval_set.js\`): ${SEEDS.length} identity seeds ${SEEDS[0]}–${SEEDS[SEEDS.length - 1]} (the README pictures use 0–7),
no explicit β (the procedural generator takes β from the spec only, so these identities share the
head's mean mesh and differ in what the generator paints and places on it). Each is rendered by \`gaia-tool render-set\` at ${RESOLUTION}² with the default orbit camera
(the one gaia-server uses), white background: the neutral face frontal; the commanded expressions
frontal — ${expr} (ψ components of docs/procedural-head.md; the values of
\`gaia-tool avatar-sheet\`); the neutral face from ${VIEWS.map((v) => v.name).join(', ')} (the camera orbits the
head: yaw about the vertical, pitch > 0 from above); a jaw sweep \`jaw_pose\` x = ${JAW_SWEEP.join(', ')} rad and
an eyelid sweep (both lids) ${EYELID_SWEEP.join(', ')}, each starting at the neutral render. ${report.renders} renders;
the sweeps run the detector and landmark nets only.

Let d(a, b) be the Euclidean distance of two 128-d descriptors; < 0.6 is the dlib/face-api
same-person threshold (two photos of one person are typically 0.3–0.5 apart, of different people
0.7–1.0).

1. **Detection** — per view (frontal, yaw ±15°/±30°/±45°, pitch ±15°), the fraction of the ${SEEDS.length}
   neutral renders with a face. "|yaw| ≤ 30°, pitch ±15°" pools frontal, ±15°, ±30° and the two
   pitch views; "±45°" the two 45° views. *Paper:* none directly; it is the precondition of every
   other measure (a face the detector misses has no landmarks, descriptor or expression).
2. **Identity diversity** — over all pairs of distinct seeds (neutral, frontal), the fraction with
   d > 0.6 and the mean d. *Paper:* GAIA's generator produces distinct identities (FID measures
   the population's realism); this measures only distinctness, by a recognizer trained on photos.
3. **Identity consistency** — per seed, d between its neutral frontal render and each of its
   other renders: the three expressions (frontal) and the eight views. "Expressions and ±30°
   views" pools the expressions with the frontal-to-30° and pitch views; the fraction with
   d < 0.6 (a render without a face counts as a miss) and the mean d. *Paper:* ID, the ArcFace
   similarity of an identity under two random poses and expressions. *Weak:* a 128-d dlib-style
   descriptor, not ArcFace; threshold fractions, not a mean similarity.
4. **Expression** (AED analog) — the expression net's top-1 class on each commanded expression
   (frontal) as a confusion matrix; a hit is neutral → neutral, smile → happy, jaw open + brows
   raised → surprised, frown + brow furrow → angry, sad or disgusted. *Paper:* AED-exp, the
   distance between the commanded FLAME ψ and SMIRK's estimate from the image. *Weak:* seven
   categories instead of a regression of ψ, and the net was trained on photographs (FER-style), not
   renders: it reads faces a person would read the same way differently, and "surprised" and
   "fearful" are often confused.
5. **Jaw and eyelids** (AED-jaw, AED-eye analogs) — from the detected landmarks: mouth opening =
   mean inner-lip gap (|61–67|, |62–66|, |63–65|) over the upper face height (eye-corner centre
   of 36/39/42/45 to the nose base 33; the jaw does not move these points); EAR =
   (|p2 − p6| + |p3 − p5|) / (2|p1 − p4|) per eye (Soukupová & Čech 2016), mean of both. Per seed,
   Pearson r between the commanded jaw_pose x and the mouth opening, and between the commanded
   eyelid closure and −EAR (so a faithful lid gives +1), over the sweep; the table gives the mean
   over seeds and the fraction of sweeps whose every step increases. *Paper:* AED-jaw/AED-eye, the
   distance of SMIRK's jaw and eyelid estimates to the commanded ones. *Weak:* a correlation
   (faithful direction and linearity) rather than an absolute error; landmarks only.
6. **Pose** (APD analog) — yaw and pitch from the 51 inner landmarks (17–67) by perspective-n-point
   against the head model's own 3D landmark points (\`HeadModel::landmarks\`, on the identity's rest
   shape; \`eval/lib/pnp.js\`: Levenberg–Marquardt on the reprojection error with the render's known
   intrinsics, from three starts), against the true rotation of the head in the camera (camera ·
   head transform, both from renders.json); yaw = atan2(f_x, −f_z), pitch = atan2(−f_y, √(f_x² + f_z²))
   of the head's forward axis f in camera axes (> 0: turned toward the image's right, facing up;
   the view yaw−30 puts the camera on the subject's right, so the head's true yaw is +30°). Mean absolute error in degrees over the views with
   |yaw| ≤ 30° (and pitch ±15°) and over ±45°. The jaw line 0–16 is left out: it is a silhouette
   that slides over the face as it turns. *Paper:* APD, the distance of SMIRK's pose estimate to the
   commanded pose. *Weak:* 68 sparse points, and the 3D points are the model's own (a wrong
   embedding shows up as pose error; the embedding check below measures that).
7. **Over a stream** — gaia-server on 127.0.0.1 (port 0), \`gaia-client make-demo-track\` (6 s at 25 fps:
   talking, blinks, a smile and a brow-raise phase, wandering gaze, a head turn within ±0.4 rad),
   \`gaia-client replay … --seed ${STREAM_SEED} --resolution ${RESOLUTION} --policy lossless --out DIR\` (JPEG frames, quality 90),
   then per frame: d to the seed's neutral frontal render (3.), the top expression (4.), the mouth
   opening and EAR against the track's jaw_pose x and eyelids (5., Pearson r over the frames) and
   the yaw from landmarks against the track's root · neck rotation (6.). *Weak:* one identity, one
   track; JPEG artefacts are part of what is measured.
8. **The judge itself** — the two skimage portraits (astronaut.png, public domain; camera.png)
   detected, their 68 landmarks inside the detector's box grown by 10 % of its size per side
   (face-api's boxes are tight: jaw and brow points overhang them by a few pixels), the two people
   > 0.6 apart; a uniform grey and a seeded noise image (512²) have no face; the astronaut judged
   twice gives identical results.

**The embedding check**: on the frontal neutral renders, the mean pixel distance between the
detected landmarks and the head's own landmark points projected by the render's camera
(renders.json \`landmarks_2d\`). It tells whether the embedding (docs/procedural-head.md,
"Landmarks") is where the landmark net sees the features; a large inner-point distance makes the
pose figures untrustworthy.

## 8. The judge on real photos

${judgeCheckSection(report.judge_check)}

## 1. Detection

${detectionSection(report.detection)}

## 2. Identity diversity

${table(['seeds detected', 'pairs', 'pairs > 0.6', 'mean d', 'min d', 'max d'], [[`${report.diversity.detected}/${report.diversity.seeds}`, `${report.diversity.pairs}`, pct(report.diversity.different_fraction), num(report.diversity.mean_distance, 3), num(report.diversity.min_distance, 3), num(report.diversity.max_distance, 3)]])}

## 3. Identity consistency

${consistencySection(report.consistency)}

Expressions and ±30° views: ${pct(report.consistency.core.same_fraction)} < 0.6 (mean d ${num(report.consistency.core.mean_distance, 3)}, ${report.consistency.core.comparisons} comparisons); ±45°: ${pct(report.consistency.wide.same_fraction)} (mean d ${num(report.consistency.wide.mean_distance, 3)}).

## 4. Expression

${expressionSection(report.expression)}

## 5. Jaw and eyelids

Jaw sweep (mouth opening):

${sweepSection(report.jaw, `jaw ${JAW_SWEEP.join(', ')}`)}

Eyelid sweep (−EAR):

${sweepSection(report.eyelids, `closure ${EYELID_SWEEP.join(', ')}`)}

## 6. Pose from landmarks

${poseSection(report.pose)}

|yaw| ≤ 30°: yaw MAE ${deg(report.pose.core.yaw_mae)}, pitch MAE ${deg(report.pose.core.pitch_mae)} (${report.pose.core.n} renders); ±45°: yaw MAE ${deg(report.pose.wide.yaw_mae)}, pitch MAE ${deg(report.pose.wide.pitch_mae)} (${report.pose.wide.n}).

Embedding check (frontal neutral renders, ${report.embedding_fit.renders} detected):

${embeddingSection(report.embedding_fit)}

## 7. Over a stream

${streamSection(report.stream)}
`;
}

module.exports = { TARGETS, targetRows, markdown };
