#!/usr/bin/python3
"""Writes a synthetic FLAME-format model and golden LBS outputs for tests/head/lbs_golden_test.cc.

  make_lbs_golden.py --out DIR  →  DIR/synthetic_flame.npz, DIR/lbs_golden.npz

The model has FLAME's exact shapes (5023 vertices, 9976 faces, 300 identity + 100 expression
components, 36 pose correctives, 5 joints, 5118 uv coordinates) but entirely synthetic content:
no FLAME data is read or embedded. Floats are stored as float32 so the C++ float path sees exactly
the values the float64 reference (flame_lbs_reference.py) uses; parameters are float32 as well.

Content: a head-like deformed ellipsoid (~0.1 units), two eyeball spheres at FLAME's eyeball index
ranges, smooth random blendshapes (1e-3..1e-2 per unit coefficient), posedirs ~1e-3, LBS weights on
1–3 joints per vertex, a nonnegative joint regressor over vertex rings/eyeballs (joints inside the
head), eyelid blendshapes and a few masks. Parameter sets cover zero, near-zero (~1e-9) and large
(±π per component) rotations, truncated expression vectors, eyelids in [0, 1], translations, and
runs of consecutive sets with the same β (plus β switching back and forth) to exercise
LbsEngine's identity cache.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flame_lbs_reference import flame_lbs  # noqa: E402

NV, NF, NT = 5023, 9976, 5118
N_SHAPE, N_EXPR = 300, 100
EYE_L = (3931, 4477)  # FLAME's left eyeball vertex range [begin, end)
EYE_R = (4477, 5023)
NUM_SETS = 72
SEED = 20240611


def fibonacci_sphere(n):
    i = np.arange(n) + 0.5
    y = 1.0 - 2.0 * i / n
    r = np.sqrt(1.0 - y * y)
    phi = i * np.pi * (3.0 - np.sqrt(5.0))
    return np.stack([r * np.cos(phi), y, r * np.sin(phi)], axis=1)


def spiral_faces(begin, count, n_faces, rng):
    """Triangles between spatial neighbours on a Fibonacci spiral (index i, i+1, i+k)."""
    faces = []
    steps = (8, 13, 21, 34)
    i = 0
    while len(faces) < n_faces:
        a = i % (count - 40)
        k = steps[(i // (count - 40)) % len(steps)]
        faces.append((begin + a, begin + a + 1, begin + a + k))
        i += 1
    faces = np.asarray(faces, dtype=np.int64)
    flip = rng.random(len(faces)) < 0.5
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return faces


def smooth_field(points, n_components, scales, rng, n_features=24):
    """(V, 3, L) smooth random vector fields: random sinusoids of position, RMS ≈ scales[l]."""
    freq = rng.normal(size=(n_features, 3))
    freq *= (rng.uniform(8.0, 40.0, n_features) / np.linalg.norm(freq, axis=1))[:, None]
    phase = rng.uniform(0, 2 * np.pi, n_features)
    phi = np.sin(points @ freq.T + phase)  # (V, M)
    coef = rng.normal(size=(n_features, 3 * n_components))
    field = (phi @ coef).reshape(len(points), 3, n_components)
    rms = np.sqrt(np.mean(field ** 2, axis=(0, 1)))
    return field * (np.asarray(scales) / rms)[None, None, :]


def make_model(rng):
    n_head = EYE_L[0]
    head = fibonacci_sphere(n_head) * np.array([0.08, 0.11, 0.095])
    # Deform: a nose bump, a flatter back, a chin.
    x, y, z = head.T
    head[:, 2] += 0.02 * np.exp(-((x / 0.015) ** 2 + ((y - 0.0) / 0.025) ** 2)) * (z > 0)
    head[:, 2] *= np.where(z < 0, 0.9, 1.0)
    head[:, 1] -= 0.01 * np.exp(-((x / 0.03) ** 2)) * (y < -0.06) * (z > 0)
    head += rng.normal(scale=2e-4, size=head.shape)
    eye_c = {"l": np.array([0.032, 0.028, 0.070]), "r": np.array([-0.032, 0.028, 0.070])}
    n_eye = EYE_L[1] - EYE_L[0]
    eye_l = eye_c["l"] + 0.0125 * fibonacci_sphere(n_eye)
    eye_r = eye_c["r"] + 0.0125 * fibonacci_sphere(n_eye)
    v_template = np.concatenate([head, eye_l, eye_r])
    assert v_template.shape == (NV, 3)

    faces = np.concatenate([
        spiral_faces(0, n_head, NF - 2 * 500, rng),
        spiral_faces(EYE_L[0], n_eye, 500, rng),
        spiral_faces(EYE_R[0], n_eye, 500, rng),
    ])
    assert faces.shape == (NF, 3) and faces.min() >= 0 and faces.max() < NV
    assert np.all((faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2]))

    # UVs: one vt per vertex plus seam duplicates (FLAME has 5118 vt for 5023 v).
    vt = np.concatenate([rng.uniform(0.02, 0.98, size=(NV, 2)), rng.uniform(0.02, 0.98, size=(NT - NV, 2))])
    ft = faces.copy()
    seam = rng.choice(NF, size=NT - NV, replace=False)
    ft[seam, rng.integers(0, 3, size=NT - NV)] = np.arange(NV, NT)

    # Per-component RMS, PCA-like decay; peaks are ~3x larger (≈1e-2 for the first components).
    shape_scales = np.concatenate([np.geomspace(3e-3, 3e-5, N_SHAPE), np.geomspace(2.5e-3, 3e-5, N_EXPR)])
    shapedirs = smooth_field(v_template, N_SHAPE + N_EXPR, shape_scales, rng)
    posedirs = smooth_field(v_template, 36, np.full(36, 1e-3), rng)

    # Rest joints: root at the neck base, neck above it, jaw higher, eyes at the eyeball centres.
    jreg = np.zeros((5, NV))
    y = v_template[:n_head, 1]
    for j, (lo, hi) in enumerate([(-0.105, -0.095), (-0.075, -0.065), (-0.025, -0.015)]):
        band = np.nonzero((y > lo) & (y < hi))[0]
        pick = rng.choice(band, size=min(60, len(band)), replace=False)
        jreg[j, pick] = rng.uniform(0.5, 1.5, size=len(pick))
    for j, (b, e) in ((3, EYE_L), (4, EYE_R)):
        pick = rng.choice(np.arange(b, e), size=80, replace=False)
        jreg[j, pick] = rng.uniform(0.5, 1.5, size=80)
    jreg /= jreg.sum(axis=1, keepdims=True)

    # Weights: 1–3 of root/neck/jaw for head vertices by proximity; eyeballs rigid to their eye.
    centres = np.array([[0.0, -0.10, 0.0], [0.0, -0.07, 0.0], [0.0, -0.03, 0.05]])
    d2 = ((v_template[:n_head, None, :] - centres[None]) ** 2).sum(-1)
    score = np.exp(-d2 / 0.04 ** 2) + 1e-6
    weights = np.zeros((NV, 5))
    order = np.argsort(-score, axis=1)
    k = rng.choice([1, 2, 3], size=n_head, p=[0.5, 0.3, 0.2])
    for v in range(n_head):
        sel = order[v, :k[v]]
        weights[v, sel] = score[v, sel] * rng.uniform(0.5, 1.5, size=k[v])
    # A few face vertices near the eyes follow the eyes a little (FLAME's eyelid region does not,
    # but it exercises 4-joint rows).
    near_l = np.nonzero(np.linalg.norm(v_template[:n_head] - eye_c["l"], axis=1) < 0.02)[0][:10]
    near_r = np.nonzero(np.linalg.norm(v_template[:n_head] - eye_c["r"], axis=1) < 0.02)[0][:10]
    weights[near_l, 3] += 0.1 * weights[near_l].sum(axis=1)
    weights[near_r, 4] += 0.1 * weights[near_r].sum(axis=1)
    weights[n_head:] = 0.0
    weights[EYE_L[0]:EYE_L[1], 3] = 1.0
    weights[EYE_R[0]:EYE_R[1], 4] = 1.0
    weights /= weights.sum(axis=1, keepdims=True)

    # Eyelids: downward sweep over the face vertices in front of each eye.
    def eyelid(c):
        d = np.linalg.norm(v_template - c, axis=1)
        fall = np.clip(1.0 - d / 0.025, 0.0, None)
        fall[n_head:] = 0.0
        return fall[:, None] * np.array([0.0, -0.006, 0.0015])

    model = {
        "v_template": v_template.astype(np.float32),
        "f": faces.astype(np.int64),
        "shapedirs": shapedirs.astype(np.float32),
        "posedirs": posedirs.astype(np.float32),
        "J_regressor": jreg.astype(np.float32),
        "weights": weights.astype(np.float32),
        "kintree_table": np.array([[-1, 0, 1, 1, 1], [0, 1, 2, 3, 4]], dtype=np.int64),
        "vt": vt.astype(np.float32),
        "ft": ft.astype(np.int64),
        "l_eyelid": eyelid(eye_c["l"]).astype(np.float32),
        "r_eyelid": eyelid(eye_c["r"]).astype(np.float32),
        "mask_left_eyeball": np.arange(*EYE_L, dtype=np.int64),
        "mask_right_eyeball": np.arange(*EYE_R, dtype=np.int64),
        "mask_face": np.nonzero(v_template[:n_head, 2] > 0.03)[0].astype(np.int64),
        "mask_neck": np.nonzero(v_template[:n_head, 1] < -0.07)[0].astype(np.int64),
        "n_shape": np.int64(N_SHAPE),
        "n_expr": np.int64(N_EXPR),
    }
    # Float32 weights must still sum to 1 within the loader's tolerance.
    assert np.max(np.abs(model["weights"].astype(np.float64).sum(axis=1) - 1.0)) < 1e-5
    return model


def make_params(rng):
    """NUM_SETS parameter sets (float32), with the special cases first."""
    sets = []
    beta_pool = [rng.normal(scale=1.0, size=N_SHAPE) for _ in range(6)]

    def pose_vec(kind):
        if kind == "zero":
            return np.zeros(3)
        if kind == "tiny":
            v = rng.choice([-1.0, 1.0], size=3) * rng.uniform(0.1, 3.0, size=3) * 1e-9
            v[rng.random(3) < 0.3] = 0.0
            return v
        if kind == "large":
            return rng.uniform(-np.pi, np.pi, size=3)
        return rng.uniform(-0.5, 0.5, size=3)

    def new_set(beta, kinds, expr_len, eyelids=None, translation=None):
        expr = np.zeros(N_EXPR)
        expr[:expr_len] = rng.normal(scale=1.0, size=expr_len)
        return {
            "shape": beta,
            "expr": expr,
            "expr_len": expr_len,
            "eyelids": rng.uniform(0, 1, size=2) if eyelids is None else np.asarray(eyelids, float),
            "rotation": pose_vec(kinds[0]),
            "neck_pose": pose_vec(kinds[1]),
            "jaw_pose": pose_vec(kinds[2]),
            "eyes_pose": np.concatenate([pose_vec(kinds[3]), pose_vec(kinds[4])]),
            "translation": rng.uniform(-0.3, 0.3, size=3) if translation is None else np.asarray(translation, float),
        }

    zero5 = ["zero"] * 5
    # 0: everything zero. 1: shape only. 2: shape + full expression. 3: shape + truncated expr.
    sets.append(new_set(np.zeros(N_SHAPE), zero5, 0, [0, 0], [0, 0, 0]))
    sets.append(new_set(beta_pool[0], zero5, 0, [0, 0], [0, 0, 0]))
    sets.append(new_set(beta_pool[0], zero5, 100, [0, 0], [0, 0, 0]))
    sets.append(new_set(beta_pool[0], zero5, 50, [1, 1], [0, 0, 0]))
    # Near-zero rotations on every joint, then mixed zero / near-zero / large.
    sets.append(new_set(beta_pool[1], ["tiny"] * 5, 100))
    sets.append(new_set(beta_pool[1], ["tiny", "zero", "tiny", "zero", "tiny"], 50))
    sets.append(new_set(beta_pool[1], ["large", "tiny", "zero", "large", "tiny"], 100))
    sets.append(new_set(beta_pool[1], ["large"] * 5, 100, [1, 0]))
    # Exact π about one axis and a single-joint rotation each (one case per joint).
    s = new_set(beta_pool[2], zero5, 100)
    s["rotation"] = np.array([np.pi, 0.0, 0.0])
    sets.append(s)
    for j, key in enumerate(["rotation", "neck_pose", "jaw_pose", "eyes_pose", "eyes_pose"]):
        s = new_set(beta_pool[2], zero5, 100, translation=[0, 0, 0])
        v = rng.uniform(-np.pi, np.pi, size=3)
        if key == "eyes_pose":
            s[key][3 * (j - 3):3 * (j - 3) + 3] = v
        else:
            s[key] = v
        sets.append(s)
    # β switching back and forth, to catch a stale identity cache.
    for b in (3, 4, 3, 3, 4, 0):
        sets.append(new_set(beta_pool[b], ["moderate"] * 5, 100))
    # Random sets: runs of equal β, occasional new β; per joint zero / tiny / moderate / large.
    beta = beta_pool[5]
    while len(sets) < NUM_SETS:
        if rng.random() < 0.35:
            beta = rng.normal(scale=1.0, size=N_SHAPE)
        kinds = list(rng.choice(["zero", "tiny", "moderate", "large"], size=5, p=[0.15, 0.1, 0.45, 0.3]))
        expr_len = int(rng.choice([100, 100, 100, 50, 20, 0]))
        sets.append(new_set(beta, kinds, expr_len))

    keys = ["shape", "expr", "eyelids", "rotation", "neck_pose", "jaw_pose", "eyes_pose", "translation"]
    stacked = {k: np.stack([np.asarray(s[k], dtype=np.float64) for s in sets]).astype(np.float32) for k in keys}
    stacked["expr_len"] = np.array([s["expr_len"] for s in sets], dtype=np.int64)
    return stacked


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--seed", type=int, default=SEED)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    rng = np.random.default_rng(args.seed)
    model = make_model(rng)
    params = make_params(rng)
    n = params["shape"].shape[0]

    # The reference sees exactly what the C++ loader reads: float32 arrays promoted to float64.
    outs = {k: [] for k in ("vertices", "v_posed", "v_shaped", "joints", "A")}
    for i in range(n):
        p = {k: params[k][i] for k in ("shape", "eyelids", "rotation", "neck_pose", "jaw_pose",
                                       "eyes_pose", "translation")}
        p["expr"] = params["expr"][i][:params["expr_len"][i]]
        r = flame_lbs(model, p)
        for k in outs:
            outs[k].append(r[k])
    golden = dict(params)
    golden.update({k: np.stack(v).astype(np.float64) for k, v in outs.items()})

    same_beta = int(np.sum(np.all(params["shape"][1:] == params["shape"][:-1], axis=1)))
    # Atomic writes: ctest may run several golden tests (each regenerating) at the same time.
    for name, arrays in (("synthetic_flame.npz", model), ("lbs_golden.npz", golden)):
        final = os.path.join(args.out, name)
        tmp = "%s.%d.tmp.npz" % (final, os.getpid())
        np.savez(tmp, **arrays)
        os.replace(tmp, final)
    print("make_lbs_golden: %d parameter sets (%d consecutive pairs share beta), max |v| %.3f -> %s"
          % (n, same_beta, np.abs(golden["vertices"]).max(), args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
