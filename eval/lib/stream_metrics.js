// Item 7 of docs/EVALUATION.md: the measures of items 3–6 on the JPEG frames gaia-server streamed
// to `gaia-client replay` of the demo track, frame by frame against the track's commands.
'use strict';
const { descriptorDistance, topExpression, EXPRESSIONS: CLASSES } = require('./face_judge');
const { mouthOpening, eyeAspectRatio, mean, pearson } = require('./face_measures');
const { solvePnp, yawPitch, matMul, expSo3 } = require('./pnp');
const { row } = require('./npz');
const { rotationOf } = require('./metrics');

const SAME_PERSON = 0.6;

// The commanded frame t of the track: jaw opening, eyelid closure, ψ1 smile, ψ3 brow raise and
// the head's rotation (root then neck).
function commanded(track, t) {
  const expr = row(track.expr, t, 100);
  const lids = row(track.eyelids, t, 2);
  return { jaw: row(track.jaw_pose, t, 3)[0], eyelids: (lids[0] + lids[1]) / 2, smile: expr[1] || 0, brow_raise: expr[3] || 0,
           head: matMul(expSo3(row(track.rotation, t, 3)), expSo3(row(track.neck_pose, t, 3))) };
}

function phaseOf(c) {
  if (c.brow_raise >= 0.5) return 'brow raise';
  if (c.smile >= 0.5) return 'smile';
  return 'talking / rest';
}

// frames[t]: the judge's result of frame t (null when the frame is missing); reference: the
// record and judge result of the seed's neutral frontal render (same camera and resolution).
function streamMetrics(track, frames, reference, fps) {
  const ref = reference.judge.face;
  const cam = reference.render.camera;
  const K = { fx: cam.fx, fy: cam.fy, cx: cam.cx, cy: cam.cy };
  const inner = [];
  for (let i = 17; i < 68; ++i) if (reference.render.landmarks_rest[i]) inner.push(i);
  const rows = frames.map((fr, t) => {
    const c = commanded(track, t);
    const f = fr && fr.face;
    const out = { t: t / fps, phase: phaseOf(c), jaw: c.jaw, eyelids: c.eyelids, smile: c.smile, brow_raise: c.brow_raise,
                  true_yaw: yawPitch(matMul(rotationOf(cam.world_to_camera), c.head)).yaw, detected: !!f };
    if (!f) return out;
    const est = inner.length >= 6 ? solvePnp(inner.map((i) => reference.render.landmarks_rest[i]), inner.map((i) => f.landmarks[i]), K) : null;
    return { ...out, distance: ref ? descriptorDistance(ref.descriptor, f.descriptor) : null, top: topExpression(f.expressions),
             top_p: Math.max(...CLASSES.map((k) => f.expressions[k])), mouth: mouthOpening(f.landmarks), ear: eyeAspectRatio(f.landmarks),
             yaw: est ? yawPitch(est.R).yaw : null };
  });
  const seen = rows.filter((r) => r.detected);
  const phases = {};
  for (const p of [...new Set(rows.map((r) => r.phase))]) {
    const rs = rows.filter((r) => r.phase === p);
    const counts = Object.fromEntries([...CLASSES, 'no face'].map((k) => [k, 0]));
    for (const r of rs) counts[r.detected ? r.top : 'no face'] += 1;
    phases[p] = { frames: rs.length, counts };
  }
  return {
    frames: rows.length, received: frames.filter(Boolean).length, detected: seen.length,
    identity: { same_fraction: seen.length ? seen.filter((r) => r.distance < SAME_PERSON).length / rows.length : NaN,
                mean_distance: mean(seen.map((r) => r.distance)), max_distance: Math.max(...seen.map((r) => r.distance)) },
    jaw_r: pearson(seen.map((r) => r.jaw), seen.map((r) => r.mouth)),
    eyelid_r: pearson(seen.map((r) => r.eyelids), seen.map((r) => -r.ear)),
    yaw_mae: mean(seen.filter((r) => r.yaw !== null).map((r) => Math.abs(r.yaw - r.true_yaw))),
    phases, timeline: rows,
  };
}

module.exports = { streamMetrics };
