// The fixed evaluation set of ./gaia eval (docs/EVALUATION.md, "The evaluation set"): 20
// identity seeds outside the README pictures' 0–7, each rendered at 512² through the real
// pipeline with the default orbit camera:
//   neutral (frontal), 3 commanded expressions (frontal), 8 views of the neutral face (yaw
//   ±15°, ±30°, ±45° at pitch 0; pitch ±15° at yaw 0), a jaw sweep and an eyelid sweep.
// Views turn the camera around the head (the orbit's yaw/pitch), so the head's pose relative to
// the camera is the commanded rotation.
'use strict';

const SEEDS = Object.freeze(Array.from({ length: 20 }, (_, i) => 100 + i));
const STREAM_SEED = SEEDS[0];
const RESOLUTION = 512;
const DEG = Math.PI / 180;

// ψ components of the procedural head (docs/procedural-head.md): 0 mouth_open, 1 smile,
// 2 frown, 3 brow_raise, 4 brow_furrow. The values are those of `gaia-tool avatar-sheet`.
const EXPRESSIONS = Object.freeze([
  { name: 'neutral', params: {}, expect: ['neutral'] },
  { name: 'smile', params: { expr: [0, 1.1] }, expect: ['happy'] },
  { name: 'surprise', label: 'jaw open + brows raised', params: { expr: [0.6, 0, 0, 1.2], jaw_pose: [0.28, 0, 0] },
    expect: ['surprised'] },
  { name: 'frown', label: 'frown + brow furrow', params: { expr: [0, 0, 0.8, 0, 1.0] },
    expect: ['angry', 'sad', 'disgusted'] },
]);

const VIEWS = Object.freeze([
  { name: 'yaw-45', yaw: -45, pitch: 0 }, { name: 'yaw-30', yaw: -30, pitch: 0 },
  { name: 'yaw-15', yaw: -15, pitch: 0 }, { name: 'yaw+15', yaw: 15, pitch: 0 },
  { name: 'yaw+30', yaw: 30, pitch: 0 }, { name: 'yaw+45', yaw: 45, pitch: 0 },
  { name: 'pitch-15', yaw: 0, pitch: -15 }, { name: 'pitch+15', yaw: 0, pitch: 15 },
]);

// Sweeps from the neutral face (the first point is the neutral render itself).
const JAW_SWEEP = Object.freeze([0, 0.06, 0.12, 0.18, 0.24, 0.30]);        // jaw_pose x, rad
const EYELID_SWEEP = Object.freeze([0, 0.2, 0.4, 0.6, 0.8, 1.0]);         // both eyelids' closure

// One render: {name, seed, params, yaw, pitch} (radians) for gaia-tool render-set, plus what the
// metrics need: kind, nets ('all' or 'landmarks'), and the commanded values.
function evaluationSet() {
  const set = [];
  const add = (r) => set.push({ nets: 'all', yaw_deg: 0, pitch_deg: 0, ...r });
  for (const seed of SEEDS) {
    for (const e of EXPRESSIONS) add({ name: `s${seed}_${e.name}`, seed, kind: 'expression', expression: e.name, params: e.params });
    for (const v of VIEWS) {
      add({ name: `s${seed}_${v.name}`, seed, kind: 'view', view: v.name, params: {}, yaw_deg: v.yaw, pitch_deg: v.pitch });
    }
    JAW_SWEEP.forEach((jaw, k) => {
      if (k > 0) add({ name: `s${seed}_jaw${k}`, seed, kind: 'jaw', jaw, params: { jaw_pose: [jaw, 0, 0] }, nets: 'landmarks' });
    });
    EYELID_SWEEP.forEach((lid, k) => {
      if (k > 0) add({ name: `s${seed}_eyelids${k}`, seed, kind: 'eyelids', eyelids: lid, params: { eyelids: [lid, lid] }, nets: 'landmarks' });
    });
  }
  return set;
}

// The render list gaia-tool reads (render_set.h).
function renderList(set) {
  return set.map((r) => ({ name: r.name, seed: r.seed, params: r.params, yaw: r.yaw_deg * DEG, pitch: r.pitch_deg * DEG }));
}

module.exports = { SEEDS, STREAM_SEED, RESOLUTION, EXPRESSIONS, VIEWS, JAW_SWEEP, EYELID_SWEEP, evaluationSet, renderList };
