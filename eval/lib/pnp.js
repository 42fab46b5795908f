// Head pose from 2D landmarks and the head model's own 3D landmark points (perspective-n-point
// with known intrinsics): Levenberg–Marquardt on the reprojection error over R ∈ SO(3) (updated
// as R·exp([δω]×)) and t, from three starts (model yaw −40°, 0, +40°), keeping the best.
//
//   const pose = solvePnp(points3d, points2d, {fx, fy, cx, cy});   // {R, t, rms}
//   const {yaw, pitch} = yawPitch(pose.R);                           // degrees
'use strict';

function matMul(A, B) {
  const C = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  for (let i = 0; i < 3; ++i) for (let j = 0; j < 3; ++j) for (let k = 0; k < 3; ++k) C[i][j] += A[i][k] * B[k][j];
  return C;
}

function apply(R, t, X) {
  return [0, 1, 2].map((i) => R[i][0] * X[0] + R[i][1] * X[1] + R[i][2] * X[2] + (t ? t[i] : 0));
}

// exp([w]×) (Rodrigues).
function expSo3(w) {
  const th = Math.hypot(w[0], w[1], w[2]);
  const K = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]];
  const a = th < 1e-12 ? 1 : Math.sin(th) / th;
  const b = th < 1e-12 ? 0.5 : (1 - Math.cos(th)) / (th * th);
  const K2 = matMul(K, K);
  return [0, 1, 2].map((i) => [0, 1, 2].map((j) => (i === j ? 1 : 0) + a * K[i][j] + b * K2[i][j]));
}

function residuals(R, t, X, u, K) {
  const r = [];
  for (let i = 0; i < X.length; ++i) {
    const p = apply(R, t, X[i]);
    r.push(K.fx * p[0] / p[2] + K.cx - u[i][0], K.fy * p[1] / p[2] + K.cy - u[i][1]);
  }
  return r;
}

const sumSq = (r) => r.reduce((s, x) => s + x * x, 0);

// Solves the n×n system A x = b (Gaussian elimination with partial pivoting).
function solve(A, b) {
  const n = b.length;
  const M = A.map((row, i) => [...row, b[i]]);
  for (let c = 0; c < n; ++c) {
    let p = c;
    for (let r = c + 1; r < n; ++r) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    [M[c], M[p]] = [M[p], M[c]];
    for (let r = c + 1; r < n; ++r) {
      const f = M[r][c] / M[c][c];
      for (let k = c; k <= n; ++k) M[r][k] -= f * M[c][k];
    }
  }
  const x = new Array(n).fill(0);
  for (let r = n - 1; r >= 0; --r) {
    let s = M[r][n];
    for (let k = r + 1; k < n; ++k) s -= M[r][k] * x[k];
    x[r] = s / M[r][r];
  }
  return x;
}

function step(R, t, d) {
  return { R: matMul(R, expSo3(d.slice(0, 3))), t: [t[0] + d[3], t[1] + d[4], t[2] + d[5]] };
}

function levenbergMarquardt(R, t, X, u, K) {
  let cost = sumSq(residuals(R, t, X, u, K));
  let lambda = 1e-3;
  for (let iter = 0; iter < 100; ++iter) {
    const r0 = residuals(R, t, X, u, K);
    const J = [];  // central differences, 6 columns
    for (let k = 0; k < 6; ++k) {
      const h = k < 3 ? 1e-6 : 1e-6 * Math.max(1, Math.abs(t[2]));
      const d = [0, 0, 0, 0, 0, 0];
      d[k] = h;
      const a = step(R, t, d), dm = d.map((x) => -x), b = step(R, t, dm);
      const ra = residuals(a.R, a.t, X, u, K), rb = residuals(b.R, b.t, X, u, K);
      J.push(ra.map((x, i) => (x - rb[i]) / (2 * h)));
    }
    const JtJ = [0, 1, 2, 3, 4, 5].map((i) => [0, 1, 2, 3, 4, 5].map((j) => J[i].reduce((s, x, n) => s + x * J[j][n], 0)));
    const Jtr = J.map((col) => col.reduce((s, x, n) => s + x * r0[n], 0));
    let improved = false;
    for (let tries = 0; tries < 10 && !improved; ++tries) {
      const A = JtJ.map((row, i) => row.map((x, j) => x + (i === j ? lambda * (JtJ[i][i] + 1e-12) : 0)));
      const d = solve(A, Jtr.map((x) => -x));
      const next = step(R, t, d);
      const c = sumSq(residuals(next.R, next.t, X, u, K));
      if (Number.isFinite(c) && c < cost) {
        const gain = cost - c;
        ({ R, t } = next);
        cost = c;
        lambda = Math.max(lambda / 3, 1e-9);
        improved = true;
        if (gain < 1e-12 * Math.max(1, cost)) return { R, t, cost };
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  return { R, t, cost };
}

// A start facing the camera (model +z toward it, +y up), turned by `yaw` about the model's y,
// at the depth whose scale matches the image spread of the points.
function initialPose(X, u, K, yaw) {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const R = matMul([[1, 0, 0], [0, -1, 0], [0, 0, -1]], [[c, 0, s], [0, 1, 0], [-s, 0, c]]);
  const P = X.map((x) => apply(R, null, x));
  const mean = (a, k) => a.reduce((acc, p) => acc + p[k], 0) / a.length;
  const spread3 = Math.sqrt(P.reduce((acc, p) => acc + (p[0] - mean(P, 0)) ** 2 + (p[1] - mean(P, 1)) ** 2, 0));
  const spread2 = Math.sqrt(u.reduce((acc, p) => acc + (p[0] - mean(u, 0)) ** 2 + (p[1] - mean(u, 1)) ** 2, 0));
  const depth = K.fx * spread3 / spread2;
  const t = [(mean(u, 0) - K.cx) * depth / K.fx - mean(P, 0), (mean(u, 1) - K.cy) * depth / K.fy - mean(P, 1),
             depth - mean(P, 2)];
  return { R, t };
}

function solvePnp(X, u, K) {
  let best = null;
  for (const yaw of [-0.7, 0, 0.7]) {
    const start = initialPose(X, u, K, yaw);
    const fit = levenbergMarquardt(start.R, start.t, X, u, K);
    if (!best || fit.cost < best.cost) best = fit;
  }
  return { R: best.R, t: best.t, rms: Math.sqrt(best.cost / X.length) };
}

// Yaw and pitch (degrees) of a model→camera rotation: the model's forward axis f = R·(0, 0, 1)
// in OpenCV camera axes; yaw = atan2(f_x, −f_z) (0 facing the camera, > 0 turned toward the
// image's right), pitch = atan2(−f_y, √(f_x² + f_z²)) (> 0 facing up).
function yawPitch(R) {
  const f = [R[0][2], R[1][2], R[2][2]];
  const deg = 180 / Math.PI;
  return { yaw: Math.atan2(f[0], -f[2]) * deg, pitch: Math.atan2(-f[1], Math.hypot(f[0], f[2])) * deg };
}

module.exports = { solvePnp, yawPitch, matMul, expSo3, apply };
