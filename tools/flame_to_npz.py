#!/usr/bin/python3
"""Convert a FLAME model pickle (FLAME 2020 generic_model.pkl, FLAME 2023, FLAME 2023 Open) into the
flat npz layout that core/head/head_model_npz.cc loads.

  flame_to_npz.py MODEL.pkl --uv head_template.obj [--masks FLAME_masks.pkl]
                  [--l-eyelid l_eyelid.npy --r-eyelid r_eyelid.npy]
                  [--landmarks flame_static_embedding.pkl | landmark_embedding.npy]
                  [--n-shape 300] [--n-expr 100] --out head.npz

FLAME pickles hold chumpy `Ch` arrays and a scipy.sparse J_regressor. Neither chumpy nor scipy is
needed here: the unpickler maps every `chumpy.*` class to a shim that keeps the pickled state and
every `scipy.sparse.*` matrix class to a shim that rebuilds a dense array from data/indices/indptr.

Output keys (np.savez, stored):
  v_template (V,3) float64   f (F,3) int64        shapedirs (V,3,n_shape+n_expr) float64
  posedirs (V,3,36) float64  J_regressor (5,V)    weights (V,5)        kintree_table (2,5) int64
  vt (T,2) float64           ft (F,3) int64       n_shape, n_expr (int64 scalars)
  optional: l_eyelid, r_eyelid (V,3) float64; mask_<region> (N,) int64 sorted unique indices;
            lmk_faces_idx (N,) int64 + lmk_bary_coords (N,3) float64, N = 51 (iBUG 17-67) or 68

FLAME data is licensed by MPI (FLAME 2023 Open: CC BY 4.0). The output is a derivative of the
input; do not redistribute it unless the input's licence allows that.

Exit status: 0 on success, 2 on invalid input (the message names the key and the expected shape).
"""

import argparse
import io
import os
import pickle
import re
import sys

import numpy as np

NUM_JOINTS = 5
NUM_POSE_FEATURES = 9 * (NUM_JOINTS - 1)
FLAME_SHAPE_SLOTS = 300  # FLAME's shapedirs: [:, :, 0:300] identity, [:, :, 300:] expression.
FLAME_PARENTS = (-1, 0, 1, 1, 1)


class ConversionError(Exception):
    """Invalid input; reported on stderr with exit status 2."""


# --------------------------------------------------------------------------------------------
# Unpickling without chumpy / scipy.


class _ChShim(object):
    """Stand-in for any chumpy class. Keeps the pickled state; `resolve()` turns it into ndarray."""

    def __new__(cls, *args, **kwargs):
        obj = object.__new__(cls)
        obj.__dict__["_shim_args"] = args
        obj.__dict__["_shim_state"] = None
        return obj

    def __init__(self, *args, **kwargs):  # REDUCE-style reconstruction calls cls(*args).
        pass

    def __setstate__(self, state):
        # chumpy pickles `__dict__` minus _parents/_cache; protocol 2 may also send (dict, slots).
        if isinstance(state, tuple) and len(state) == 2 and (state[0] is None or isinstance(state[0], dict)):
            merged = dict(state[0] or {})
            merged.update(state[1] or {})
            state = merged
        self.__dict__["_shim_state"] = state


def _make_ch_class(module, name):
    return type(name, (_ChShim,), {"_shim_module": module, "_shim_name": name})


class _SparseShim(object):
    """Stand-in for scipy.sparse csc/csr/coo matrices (and *_array). Rebuilt as a dense array."""

    _shim_format = None

    def __new__(cls, *args, **kwargs):
        obj = object.__new__(cls)
        obj.__dict__["_shim_state"] = None
        return obj

    def __init__(self, *args, **kwargs):
        pass

    def __setstate__(self, state):
        if isinstance(state, tuple) and len(state) == 2 and (state[0] is None or isinstance(state[0], dict)):
            merged = dict(state[0] or {})
            merged.update(state[1] or {})
            state = merged
        self.__dict__["_shim_state"] = state

    def to_dense(self, what):
        st = self.__dict__.get("_shim_state")
        if not isinstance(st, dict):
            raise ConversionError("%s: scipy.sparse object without a state dict" % what)
        shape = st.get("_shape", st.get("shape"))
        if shape is None:
            raise ConversionError("%s: scipy.sparse state has no shape (keys %s)" % (what, sorted(st)))
        shape = tuple(int(s) for s in shape)
        fmt = st.get("format", self._shim_format)
        if isinstance(fmt, bytes):
            fmt = fmt.decode("latin1")
        data = np.asarray(st.get("data"))
        out = np.zeros(shape, dtype=np.float64 if data.dtype.kind != "c" else data.dtype)
        if fmt in ("csc", "csr"):
            indices = np.asarray(st["indices"], dtype=np.int64)
            indptr = np.asarray(st["indptr"], dtype=np.int64)
            major = shape[1] if fmt == "csc" else shape[0]
            if indptr.shape != (major + 1,) or indices.shape != data.shape:
                raise ConversionError("%s: inconsistent %s arrays (indptr %s, indices %s, data %s, shape %s)"
                                      % (what, fmt, indptr.shape, indices.shape, data.shape, shape))
            majors = np.repeat(np.arange(major), np.diff(indptr))
            if fmt == "csc":
                np.add.at(out, (indices, majors), data)
            else:
                np.add.at(out, (majors, indices), data)
        elif fmt == "coo":
            row = np.asarray(st.get("row", st.get("coords", [None, None])[0]), dtype=np.int64)
            col = np.asarray(st.get("col", st.get("coords", [None, None])[1]), dtype=np.int64)
            np.add.at(out, (row, col), data)
        else:
            raise ConversionError("%s: unsupported scipy.sparse format %r" % (what, fmt))
        return out


def _make_sparse_class(name):
    fmt = name.split("_")[0] if name.split("_")[0] in ("csc", "csr", "coo") else None
    return type(name, (_SparseShim,), {"_shim_format": fmt})


class _FlameUnpickler(pickle.Unpickler):
    def __init__(self, f):
        super().__init__(f, encoding="latin1")
        self._classes = {}

    def find_class(self, module, name):
        key = (module, name)
        if module == "chumpy" or module.startswith("chumpy."):
            if key not in self._classes:
                self._classes[key] = _make_ch_class(module, name)
            return self._classes[key]
        if module == "scipy.sparse" or module.startswith("scipy.sparse."):
            if key not in self._classes:
                self._classes[key] = _make_sparse_class(name)
            return self._classes[key]
        return super().find_class(module, name)


def load_pickle(path, data=None):
    """Unpickles `path` (or `data`, the pickle's bytes, read from `path`)."""
    if data is None:
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError as e:
            raise ConversionError("%s: cannot read (%s)" % (path, e))
    try:
        return _FlameUnpickler(io.BytesIO(data)).load()
    except ConversionError:
        raise
    except Exception as e:  # noqa: BLE001 - any unpickling failure is an input error
        raise ConversionError("%s: cannot unpickle (%s: %s)" % (path, type(e).__name__, e))


_CH_BINARY = {"add": np.add, "subtract": np.subtract, "multiply": np.multiply,
              "divide": np.divide, "power": np.power}


def to_array(obj, what, depth=0):
    """ndarray from a numpy array, a chumpy shim, a sparse shim or a nested list."""
    if depth > 32:
        raise ConversionError("%s: chumpy expression nested too deeply" % what)
    if isinstance(obj, np.ndarray):
        return obj
    if isinstance(obj, _SparseShim):
        return obj.to_dense(what)
    if isinstance(obj, _ChShim):
        st = obj.__dict__.get("_shim_state")
        cls = type(obj)
        label = "%s.%s" % (cls._shim_module, cls._shim_name)
        if isinstance(st, dict):
            if "x" in st:
                return np.asarray(to_array(st["x"], what, depth + 1))
            if cls._shim_name in _CH_BINARY and "a" in st and "b" in st:
                return _CH_BINARY[cls._shim_name](to_array(st["a"], what, depth + 1),
                                                   to_array(st["b"], what, depth + 1))
            raise ConversionError("%s: chumpy object %s holds no array (state keys: %s); "
                                  "only plain Ch arrays (state key 'x') are supported"
                                  % (what, label, sorted(str(k) for k in st)))
        args = obj.__dict__.get("_shim_args") or ()
        if len(args) == 1 and isinstance(args[0], np.ndarray):
            return args[0]
        raise ConversionError("%s: chumpy object %s holds no array (state %r)" % (what, label, type(st).__name__))
    if isinstance(obj, (list, tuple, int, float)):
        return np.asarray(obj)
    raise ConversionError("%s: unsupported type %s" % (what, type(obj).__name__))


# --------------------------------------------------------------------------------------------
# Validation helpers.


def _shape_str(shape):
    return "(" + ", ".join(str(s) for s in shape) + ")"


def expect_shape(arr, key, expected, what=None):
    """expected: tuple with ints or None (any extent)."""
    ok = arr.ndim == len(expected) and all(e is None or e == s for e, s in zip(expected, arr.shape))
    if not ok:
        exp = _shape_str("*" if e is None else e for e in expected)
        raise ConversionError("%s: shape %s, expected %s%s" % (key, _shape_str(arr.shape), exp,
                                                              (" " + what) if what else ""))
    return arr


def expect_finite(arr, key):
    if arr.dtype.kind not in "fiu":
        raise ConversionError("%s: dtype %s is not numeric" % (key, arr.dtype))
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
        raise ConversionError("%s: contains non-finite values" % key)
    return arr


def as_float(arr, key):
    expect_finite(arr, key)
    return np.ascontiguousarray(arr, dtype=np.float64)


def as_index(arr, key, upper, upper_name):
    if arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr)) or not np.all(arr == np.round(arr)):
            raise ConversionError("%s: indices are not integers" % key)
    elif arr.dtype.kind not in "iu":
        raise ConversionError("%s: dtype %s is not an integer type" % (key, arr.dtype))
    out = np.ascontiguousarray(arr, dtype=np.int64)
    if out.size and (out.min() < 0 or out.max() >= upper):
        raise ConversionError("%s: indices must lie in [0, %d) (%s); found [%d, %d]"
                              % (key, upper, upper_name, out.min(), out.max()))
    return out


# --------------------------------------------------------------------------------------------
# Inputs.


def convert_model(model, n_shape, n_expr):
    if not isinstance(model, dict):
        raise ConversionError("model: the pickle holds a %s, expected a dict of FLAME arrays"
                              % type(model).__name__)
    model = {(k.decode("latin1") if isinstance(k, bytes) else k): v for k, v in model.items()}
    for key in ("v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table"):
        if key not in model:
            raise ConversionError("%s: missing from the model pickle (keys present: %s)"
                                  % (key, ", ".join(sorted(str(k) for k in model))))

    out = {}
    v_template = as_float(expect_shape(to_array(model["v_template"], "v_template"), "v_template", (None, 3)),
                          "v_template")
    nv = v_template.shape[0]
    if nv == 0:
        raise ConversionError("v_template: no vertices")
    out["v_template"] = v_template

    f = expect_shape(to_array(model["f"], "f"), "f", (None, 3))
    out["f"] = as_index(f, "f", nv, "V = %d vertices" % nv)

    shapedirs = to_array(model["shapedirs"], "shapedirs")
    need = FLAME_SHAPE_SLOTS + n_expr if n_expr > 0 else n_shape
    if shapedirs.ndim != 3 or shapedirs.shape[:2] != (nv, 3) or shapedirs.shape[2] < need:
        raise ConversionError("shapedirs: shape %s, expected (%d, 3, 400) [FLAME: 300 identity + 100 "
                              "expression components; at least (%d, 3, %d) for --n-shape %d --n-expr %d]"
                              % (_shape_str(shapedirs.shape), nv, nv, need, n_shape, n_expr))
    shapedirs = as_float(shapedirs, "shapedirs")
    out["shapedirs"] = np.ascontiguousarray(np.concatenate(
        [shapedirs[:, :, :n_shape], shapedirs[:, :, FLAME_SHAPE_SLOTS:FLAME_SHAPE_SLOTS + n_expr]], axis=2))

    posedirs = to_array(model["posedirs"], "posedirs")
    out["posedirs"] = as_float(expect_shape(posedirs, "posedirs", (nv, 3, NUM_POSE_FEATURES)), "posedirs")

    jreg = to_array(model["J_regressor"], "J_regressor")
    out["J_regressor"] = as_float(expect_shape(jreg, "J_regressor", (NUM_JOINTS, nv)), "J_regressor")

    weights = to_array(model["weights"], "weights")
    weights = as_float(expect_shape(weights, "weights", (nv, NUM_JOINTS)), "weights")
    if np.any(weights < -1e-6) or np.max(np.abs(weights.sum(axis=1) - 1.0)) > 1e-3:
        raise ConversionError("weights: rows must be nonnegative and sum to 1 (max |sum-1| = %.3g)"
                              % np.max(np.abs(weights.sum(axis=1) - 1.0)))
    out["weights"] = weights

    kt = expect_shape(to_array(model["kintree_table"], "kintree_table"), "kintree_table", (2, NUM_JOINTS))
    if kt.dtype.kind not in "iu" and not (kt.dtype.kind == "f" and np.all(kt == np.round(kt))):
        raise ConversionError("kintree_table: dtype %s is not an integer type" % kt.dtype)
    kt = kt.astype(np.uint64) if kt.dtype.kind == "u" else kt.astype(np.int64)
    # The root's parent is stored as 2^32-1 (uint32 -1); anything not a valid joint id means "none".
    parents = np.array([int(p) if 0 <= int(p) < NUM_JOINTS else -1 for p in kt[0]], dtype=np.int64)
    ids = np.array([int(i) for i in kt[1]], dtype=np.int64)
    if not np.array_equal(ids, np.arange(NUM_JOINTS)) or tuple(parents) != FLAME_PARENTS:
        raise ConversionError("kintree_table: parents %s / ids %s, expected FLAME's parents %s and ids %s"
                              % (parents.tolist(), ids.tolist(), list(FLAME_PARENTS), list(range(NUM_JOINTS))))
    out["kintree_table"] = np.stack([parents, ids]).astype(np.int64)
    out["n_shape"] = np.int64(n_shape)
    out["n_expr"] = np.int64(n_expr)
    return out


def read_obj_uv(path, faces):
    """vt and ft from an OBJ whose faces are `f v/vt ...` in the same order as FLAME's `f`."""
    vt, ft, fv = [], [], []
    nverts = 0
    try:
        fh = open(path, "r", encoding="utf-8", errors="replace")
    except OSError as e:
        raise ConversionError("vt/ft (--uv %s): cannot read (%s)" % (path, e))
    with fh:
        for lineno, line in enumerate(fh, 1):
            parts = line.split()
            if not parts:
                continue
            tag = parts[0]
            if tag == "v":
                nverts += 1
            elif tag == "vt":
                if len(parts) < 3:
                    raise ConversionError("%s:%d: vt line needs u and v" % (path, lineno))
                vt.append((float(parts[1]), float(parts[2])))
            elif tag == "f":
                corners = parts[1:]
                if len(corners) != 3:
                    raise ConversionError("%s:%d: face with %d corners; FLAME faces are triangles"
                                          % (path, lineno, len(corners)))
                vi, ti = [], []
                for c in corners:
                    fields = c.split("/")
                    if len(fields) < 2 or fields[1] == "":
                        raise ConversionError("%s:%d: face corner %r has no vt index (need v/vt)"
                                              % (path, lineno, c))
                    a, b = int(fields[0]), int(fields[1])
                    # OBJ indices are 1-based; negative ones count back from the current end.
                    vi.append(a - 1 if a > 0 else nverts + a)
                    ti.append(b - 1 if b > 0 else len(vt) + b)
                fv.append(vi)
                ft.append(ti)
    vt = np.asarray(vt, dtype=np.float64).reshape(-1, 2)
    ft = np.asarray(ft, dtype=np.int64).reshape(-1, 3)
    fv = np.asarray(fv, dtype=np.int64).reshape(-1, 3)
    if vt.shape[0] == 0:
        raise ConversionError("vt: %s has no vt lines" % path)
    if ft.shape[0] != faces.shape[0]:
        raise ConversionError("ft: %s has %d faces, expected (%d, 3) to match the model's f"
                              % (path, ft.shape[0], faces.shape[0]))
    if not np.array_equal(fv, faces):
        bad = int(np.nonzero(np.any(fv != faces, axis=1))[0][0])
        raise ConversionError("f: face %d of %s is %s but the model's f[%d] is %s; the OBJ must list "
                              "FLAME's faces in FLAME's order" % (bad, path, fv[bad].tolist(), bad,
                                                                 faces[bad].tolist()))
    return vt, ft


def read_npz_uv(path, faces):
    try:
        with np.load(path, allow_pickle=False) as z:
            for key in ("vt", "ft"):
                if key not in z.files:
                    raise ConversionError("%s: missing from %s (keys present: %s)" % (key, path, ", ".join(z.files)))
            vt, ft = z["vt"], z["ft"]
    except ConversionError:
        raise
    except Exception as e:  # noqa: BLE001
        raise ConversionError("%s: cannot read npz (%s)" % (path, e))
    vt = expect_shape(np.asarray(vt), "vt", (None, 2))
    if vt.shape[0] == 0:
        raise ConversionError("vt: %s has no uv coordinates" % path)
    ft = expect_shape(np.asarray(ft), "ft", (faces.shape[0], 3), "to match the model's f")
    return vt, ft


def read_uv(path, faces):
    if path.lower().endswith(".npz"):
        vt, ft = read_npz_uv(path, faces)
    else:
        vt, ft = read_obj_uv(path, faces)
    vt = as_float(vt, "vt")
    ft = as_index(ft, "ft", vt.shape[0], "T = %d uv coordinates" % vt.shape[0])
    return vt, ft


def read_eyelid(path, key, nv):
    try:
        arr = np.load(path, allow_pickle=False)
    except Exception as e:  # noqa: BLE001
        raise ConversionError("%s: cannot read %s (%s)" % (key, path, e))
    return as_float(expect_shape(np.asarray(arr), key, (nv, 3)), key)


def read_masks(path, nv):
    masks = load_pickle(path)
    if not isinstance(masks, dict):
        raise ConversionError("masks: %s holds a %s, expected a dict region -> vertex indices"
                              % (path, type(masks).__name__))
    out = {}
    for region, idx in masks.items():
        if isinstance(region, bytes):
            region = region.decode("latin1")
        name = re.sub(r"[^A-Za-z0-9_]", "_", str(region))
        key = "mask_" + name
        if key in out:
            raise ConversionError("%s: two mask regions map to the same key" % key)
        arr = np.asarray(to_array(idx, key)).reshape(-1)
        if arr.dtype == np.bool_:
            if arr.shape[0] != nv:
                raise ConversionError("%s: boolean mask of length %d, expected (%d,)" % (key, arr.shape[0], nv))
            arr = np.nonzero(arr)[0]
        out[key] = np.unique(as_index(arr, key, nv, "V = %d vertices" % nv))
    return out


# Landmark embeddings: (faces key, barycentric key) pairs in the order they are preferred.
_LANDMARK_KEYS = (("full_lmk_faces_idx", "full_lmk_bary_coords"),      # DECA: all 68, static jaw line
                  ("static_lmk_faces_idx", "static_lmk_bary_coords"),  # DECA: points 17-67
                  ("lmk_face_idx", "lmk_b_coords"),                    # FLAME fitting: points 17-67
                  ("lmk_faces_idx", "lmk_bary_coords"))


def _landmark_dict(path):
    """The embedding's dict: a pickle, or DECA's .npy holding a pickled dict (unpickled with the
    same restricted unpickler, never numpy's allow_pickle)."""
    if not path.endswith(".npy"):
        return load_pickle(path)
    try:
        with open(path, "rb") as fh:
            version = np.lib.format.read_magic(fh)
            _, _, dtype = np.lib.format._read_array_header(fh, version)
            data = fh.read()
    except (OSError, ValueError) as e:
        raise ConversionError("landmarks: cannot read %s (%s)" % (path, e))
    if dtype != np.dtype(object):
        raise ConversionError("landmarks: %s holds a %s array, expected a pickled dict" % (path, dtype))
    obj = load_pickle(path, data)
    return obj.item() if isinstance(obj, np.ndarray) and obj.shape == () else obj


def read_landmarks(path, nf):
    d = _landmark_dict(path)
    if not isinstance(d, dict):
        raise ConversionError("landmarks: %s holds a %s, expected a dict" % (path, type(d).__name__))
    d = {(k.decode("latin1") if isinstance(k, bytes) else k): v for k, v in d.items()}
    for faces_key, bary_key in _LANDMARK_KEYS:
        if faces_key in d and bary_key in d:
            faces = np.asarray(to_array(d[faces_key], faces_key)).reshape(-1)
            bary = np.asarray(to_array(d[bary_key], bary_key))
            bary = bary.reshape(-1, 3) if bary.size == 3 * faces.size else bary
            if faces.shape[0] not in (51, 68):
                raise ConversionError("%s: %d landmarks, expected 51 (iBUG 17-67) or 68" % (faces_key, faces.shape[0]))
            expect_shape(bary, bary_key, (faces.shape[0], 3))
            return {"lmk_faces_idx": as_index(faces, faces_key, nf, "F = %d faces" % nf),
                    "lmk_bary_coords": as_float(bary, bary_key)}
    raise ConversionError("landmarks: %s has none of %s" % (path, ", ".join("%s + %s" % k for k in _LANDMARK_KEYS)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model", help="FLAME model pickle (generic_model.pkl, flame2023.pkl, flame2023_Open.pkl)")
    ap.add_argument("--uv", required=True, help="head_template.obj (v/vt faces in FLAME order) or FLAME_texture.npz")
    ap.add_argument("--masks", help="FLAME_masks.pkl: dict region -> vertex indices")
    ap.add_argument("--l-eyelid", help="left eyelid blendshape .npy (V,3)")
    ap.add_argument("--r-eyelid", help="right eyelid blendshape .npy (V,3)")
    ap.add_argument("--landmarks", help="landmark embedding: flame_static_embedding.pkl or DECA's landmark_embedding.npy")
    ap.add_argument("--n-shape", type=int, default=300, help="identity components to keep (<= 300)")
    ap.add_argument("--n-expr", type=int, default=100, help="expression components to keep (<= 100)")
    ap.add_argument("--out", required=True, help="output .npz")
    args = ap.parse_args(argv)

    try:
        if not 0 <= args.n_shape <= FLAME_SHAPE_SLOTS:
            raise ConversionError("n_shape: %d, expected 0..%d" % (args.n_shape, FLAME_SHAPE_SLOTS))
        if not 0 <= args.n_expr <= 100:
            raise ConversionError("n_expr: %d, expected 0..100" % args.n_expr)
        if (args.l_eyelid is None) != (args.r_eyelid is None):
            raise ConversionError("l_eyelid/r_eyelid: pass both --l-eyelid and --r-eyelid, or neither")

        out = convert_model(load_pickle(args.model), args.n_shape, args.n_expr)
        nv = out["v_template"].shape[0]
        out["vt"], out["ft"] = read_uv(args.uv, out["f"])
        if args.l_eyelid is not None:
            out["l_eyelid"] = read_eyelid(args.l_eyelid, "l_eyelid", nv)
            out["r_eyelid"] = read_eyelid(args.r_eyelid, "r_eyelid", nv)
        if args.masks is not None:
            out.update(read_masks(args.masks, nv))
        if args.landmarks is not None:
            out.update(read_landmarks(args.landmarks, out["f"].shape[0]))

        out_dir = os.path.dirname(os.path.abspath(args.out))
        os.makedirs(out_dir, exist_ok=True)
        tmp = args.out + ".tmp.npz"
        np.savez(tmp, **out)
        os.replace(tmp, args.out)
    except ConversionError as e:
        sys.stderr.write("flame_to_npz: error: %s\n" % e)
        return 2
    sys.stdout.write("flame_to_npz: wrote %s: V=%d F=%d T=%d n_shape=%d n_expr=%d eyelids=%s masks=%d landmarks=%d\n"
                     % (args.out, nv, out["f"].shape[0], out["vt"].shape[0], args.n_shape, args.n_expr,
                        "yes" if "l_eyelid" in out else "no", sum(k.startswith("mask_") for k in out),
                        out["lmk_faces_idx"].shape[0] if "lmk_faces_idx" in out else 0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
