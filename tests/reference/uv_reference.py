#!/usr/bin/python3
"""Independent references for tests/uv: UV rasterization and bilinear map sampling.

  uv_reference.py bindings MODEL.npz T OUT.npz
      Rasterizes the model's UV layout (vt, ft) at T×T by brute force in float64: texel (i, j) has
      its centre at uv = ((j + 0.5)/T, (i + 0.5)/T) (row i ↔ v); a texel is bound to the
      lowest-index triangle of nonzero UV area whose inclusive barycentrics (≥ −1e-9) contain the
      centre; weights are clamped to ≥ 0 and renormalized. Writes face [T*T] (−1 = unbound) and
      bary [T*T, 3].

  uv_reference.py sample MAP.npy UV.npy OUT.npy
      torch.nn.functional.grid_sample (bilinear, align_corners=False, zero padding) of a
      texel-major [R, R, C] map at uv points [N, 2] (u → x = 2u − 1 over columns, v → y = 2v − 1
      over rows). Writes [N, C].
"""

import sys

import numpy as np


def bindings(model_path, t, out_path):
    model = np.load(model_path)
    vt = model["vt"].astype(np.float64)
    ft = model["ft"].astype(np.int64)
    j, i = np.meshgrid(np.arange(t), np.arange(t))
    centres = np.stack([(j.ravel() + 0.5) / t, (i.ravel() + 0.5) / t], axis=1)
    face = np.full(t * t, -1, dtype=np.int64)
    bary = np.zeros((t * t, 3))
    for f in range(len(ft)):
        a, b, c = vt[ft[f, 0]], vt[ft[f, 1]], vt[ft[f, 2]]
        m = np.array([[b[0] - a[0], c[0] - a[0]], [b[1] - a[1], c[1] - a[1]]])
        det = np.linalg.det(m)
        if abs(det) * t * t <= 1e-20:
            continue
        free = face < 0
        rel = centres[free] - a
        w12 = np.linalg.solve(m, rel.T).T
        w = np.concatenate([1.0 - w12.sum(axis=1, keepdims=True), w12], axis=1)
        inside = (w >= -1e-9).all(axis=1)
        idx = np.nonzero(free)[0][inside]
        face[idx] = f
        wc = np.clip(w[inside], 0.0, None)
        bary[idx] = wc / wc.sum(axis=1, keepdims=True)
    np.savez(out_path, face=face, bary=bary)


def sample(map_path, uv_path, out_path):
    import torch
    import torch.nn.functional as F
    torch.set_num_threads(2)
    m = torch.from_numpy(np.load(map_path).astype(np.float64)).permute(2, 0, 1)[None]
    uv = torch.from_numpy(np.load(uv_path).astype(np.float64))
    grid = (uv * 2.0 - 1.0)[None, :, None, :]
    out = F.grid_sample(m, grid, mode="bilinear", padding_mode="zeros", align_corners=False)
    np.save(out_path, np.ascontiguousarray(out[0, :, :, 0].permute(1, 0).numpy()))


if __name__ == "__main__":
    if sys.argv[1] == "bindings":
        bindings(sys.argv[2], int(sys.argv[3]), sys.argv[4])
    else:
        sample(sys.argv[2], sys.argv[3], sys.argv[4])
