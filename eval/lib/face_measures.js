// Measures of a face read from its 68 landmarks (iBUG order; lib/face_judge.js), and the
// statistics the report applies to them.
//
//   mouthOpening(lmk)   inner-lip opening over the upper face height (docs/EVALUATION.md, 5.)
//   eyeAspectRatio(lmk) Soukupová & Čech's EAR, mean of both eyes
'use strict';

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);
const mid = (...ps) => [ps.reduce((s, p) => s + p[0], 0) / ps.length, ps.reduce((s, p) => s + p[1], 0) / ps.length];

// Upper face height: eye-corner centre (36, 39, 42, 45) to the nose base (33). The jaw, the lips
// and the brows do not move these points, so the ratio below is the mouth's own opening.
function upperFaceHeight(l) {
  return dist(mid(l[36], l[39], l[42], l[45]), l[33]);
}

// Mean gap between the inner lips (61–67, 62–66, 63–65) over the upper face height.
function mouthOpening(l) {
  const gap = (dist(l[61], l[67]) + dist(l[62], l[66]) + dist(l[63], l[65])) / 3;
  return gap / upperFaceHeight(l);
}

// EAR = (|p2 − p6| + |p3 − p5|) / (2 |p1 − p4|) per eye (36–41, 42–47), averaged.
function eyeAspectRatio(l) {
  const ear = (o) => (dist(l[o + 1], l[o + 5]) + dist(l[o + 2], l[o + 4])) / (2 * dist(l[o], l[o + 3]));
  return (ear(36) + ear(42)) / 2;
}

function mean(xs) {
  return xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN;
}

function pearson(xs, ys) {
  if (xs.length < 2) return NaN;
  const mx = mean(xs), my = mean(ys);
  let sxy = 0, sxx = 0, syy = 0;
  for (let i = 0; i < xs.length; ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) ** 2;
    syy += (ys[i] - my) ** 2;
  }
  return sxx > 0 && syy > 0 ? sxy / Math.sqrt(sxx * syy) : NaN;
}

// Fraction of consecutive steps (ys ordered by increasing command) that strictly increase.
function stepMonotonicity(ys) {
  if (ys.length < 2) return NaN;
  let up = 0;
  for (let i = 1; i < ys.length; ++i) up += ys[i] > ys[i - 1] ? 1 : 0;
  return up / (ys.length - 1);
}

module.exports = { upperFaceHeight, mouthOpening, eyeAspectRatio, mean, pearson, stepMonotonicity, dist };
