#!/usr/bin/python3
"""Independent float64 NumPy implementation of FLAME linear blend skinning (smplx formulation).

Written from the math in shared/reference/flame-and-uv-gaussians.md §4.2, used to produce golden
outputs for core/head/lbs.cc:

  v_shaped = T + Σ_l c_l · shapedirs[:, :, l]           c = [β (n_shape) | ψ (n_expr)], zero-padded
  J        = J_regressor · v_shaped                      (5, 3)
  R_j      = Rodrigues(θ_j): angle = ‖θ_j + 1e-8‖ (1e-8 added to every component), axis = θ_j / angle,
             K = skew(axis), R = I + sin(angle)·K + (1 − cos(angle))·K²
  feat     = (R_j − I) for j = 1..4, each row-major → 36 values
  v_posed  = v_shaped + Σ_p feat_p · posedirs[:, :, p]
  G_0      = [R_0 | J_0],  G_j = G_parent(j) · [R_j | J_j − J_parent(j)]
  A_j      = G_j · [I | −J_j]
  T_v      = Σ_j W_vj · A_j,   v = T_v · [v_posed; 1]
  v       += l_eyelid · e_0 + r_eyelid · e_1;  v += translation

Full pose = [rotation, neck_pose, jaw_pose, eyes_pose[0:3], eyes_pose[3:6]].

Model arrays are taken as stored (float32 in the synthetic golden model) and promoted to float64;
parameters likewise. No torch, no smplx.
"""

import numpy as np

NUM_JOINTS = 5


def _f64(a):
    return np.asarray(a).astype(np.float64)


def rodrigues(theta):
    """(3,) axis-angle → (3,3), smplx's batch_rodrigues for one vector."""
    theta = _f64(theta).reshape(3)
    angle = np.sqrt(np.sum((theta + 1e-8) ** 2))
    axis = theta / angle
    x, y, z = axis
    k = np.array([[0.0, -z, y],
                  [z, 0.0, -x],
                  [-y, x, 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def parents_from_model(model):
    if "kintree_table" in model:
        parents = np.asarray(model["kintree_table"]).astype(np.int64)[0].copy()
        parents[0] = -1
        return parents
    return np.array([-1, 0, 1, 1, 1], dtype=np.int64)


def _padded(values, n, name):
    values = _f64(values if values is not None else np.zeros(0)).reshape(-1)
    if values.shape[0] > n:
        raise ValueError("%s: %d values, the model has %d" % (name, values.shape[0], n))
    out = np.zeros(n)
    out[:values.shape[0]] = values
    return out


def flame_lbs(model, params):
    """model: dict with v_template (V,3), shapedirs (V,3,n_shape+n_expr), posedirs (V,3,36),
    J_regressor (5,V), weights (V,5), kintree_table (2,5), n_shape, n_expr, optional
    l_eyelid/r_eyelid (V,3). params: dict with shape, expr, eyelids(2), rotation(3), neck_pose(3),
    jaw_pose(3), eyes_pose(6), translation(3); missing entries are zero.

    Returns dict(vertices (V,3), v_posed (V,3), v_shaped (V,3), joints (5,3), A (5,4,4)), float64.
    """
    v_template = _f64(model["v_template"])
    shapedirs = _f64(model["shapedirs"])
    posedirs = _f64(model["posedirs"])
    j_regressor = _f64(model["J_regressor"])
    weights = _f64(model["weights"])
    n_shape = int(model["n_shape"])
    n_expr = int(model["n_expr"])
    nv = v_template.shape[0]
    assert shapedirs.shape == (nv, 3, n_shape + n_expr), shapedirs.shape
    assert posedirs.shape == (nv, 3, 9 * (NUM_JOINTS - 1)), posedirs.shape
    parents = parents_from_model(model)

    def get(name, n):
        v = params.get(name)
        return _padded(v, n, name) if v is not None else np.zeros(n)

    coeffs = np.concatenate([get("shape", n_shape), get("expr", n_expr)])
    eyelids = get("eyelids", 2)
    pose = np.concatenate([get("rotation", 3), get("neck_pose", 3), get("jaw_pose", 3),
                           get("eyes_pose", 6)]).reshape(NUM_JOINTS, 3)
    translation = get("translation", 3)

    # Shape and expression blendshapes.
    v_shaped = v_template + np.tensordot(shapedirs, coeffs, axes=([2], [0]))
    joints = j_regressor @ v_shaped  # (5, 3)

    rots = np.stack([rodrigues(pose[j]) for j in range(NUM_JOINTS)])
    pose_feat = (rots[1:] - np.eye(3)[None]).reshape(-1)  # (36,), row-major per joint
    v_posed = v_shaped + np.tensordot(posedirs, pose_feat, axes=([2], [0]))

    # Kinematic chain.
    world = np.zeros((NUM_JOINTS, 4, 4))
    for j in range(NUM_JOINTS):
        local = np.eye(4)
        local[:3, :3] = rots[j]
        p = parents[j]
        local[:3, 3] = joints[j] if p < 0 else joints[j] - joints[p]
        world[j] = local if p < 0 else world[p] @ local
    a = np.zeros_like(world)
    for j in range(NUM_JOINTS):
        unbind = np.eye(4)
        unbind[:3, 3] = -joints[j]
        a[j] = world[j] @ unbind

    t_v = np.tensordot(weights, a, axes=([1], [0]))  # (V, 4, 4)
    v_h = np.concatenate([v_posed, np.ones((nv, 1))], axis=1)
    vertices = np.einsum("vij,vj->vi", t_v, v_h)[:, :3]

    if "l_eyelid" in model and "r_eyelid" in model:
        vertices = vertices + _f64(model["l_eyelid"]) * eyelids[0] + _f64(model["r_eyelid"]) * eyelids[1]
    vertices = vertices + translation[None, :]

    return {"vertices": vertices, "v_posed": v_posed, "v_shaped": v_shaped, "joints": joints, "A": a}


def _self_check():
    """Sanity properties of the reference itself (run: flame_lbs_reference.py)."""
    r = rodrigues(np.array([0.0, 0.0, np.pi / 2]))
    assert np.allclose(r @ np.array([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-7), r
    assert np.allclose(rodrigues(np.zeros(3)), np.eye(3))
    rng = np.random.default_rng(0)
    for _ in range(20):
        th = rng.uniform(-np.pi, np.pi, 3)
        r = rodrigues(th)
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-6)
        assert abs(np.linalg.det(r) - 1) < 1e-6
    # Tiny LBS: zero pose gives v = v_shaped, A = I with zero translation in the top-right.
    nv = 7
    model = {
        "v_template": rng.normal(size=(nv, 3)), "shapedirs": rng.normal(size=(nv, 3, 4)) * 1e-2,
        "posedirs": rng.normal(size=(nv, 3, 36)) * 1e-3, "J_regressor": np.full((5, nv), 1.0 / nv),
        "weights": np.eye(5)[rng.integers(0, 5, nv)], "kintree_table": np.array([[-1, 0, 1, 1, 1], range(5)]),
        "n_shape": 2, "n_expr": 2,
    }
    out = flame_lbs(model, {"shape": [1.0, -1.0], "expr": [0.5]})
    assert np.allclose(out["vertices"], out["v_shaped"], atol=1e-12)
    assert np.allclose(out["A"], np.eye(4)[None], atol=1e-12)
    print("flame_lbs_reference: self-check OK")


if __name__ == "__main__":
    _self_check()
