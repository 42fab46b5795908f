#!/usr/bin/python3
"""Tests for tools/flame_to_npz.py on fake FLAME-format pickles (no FLAME data, no chumpy/scipy).

The fake pickle is structured like FLAME's generic_model.pkl: a dict whose `shapedirs` is a chumpy
`Ch` (stream: GLOBAL 'chumpy.ch Ch' + state dict with the array under 'x') and whose
`J_regressor` is a scipy.sparse csc_matrix (GLOBAL 'scipy.sparse.csc csc_matrix' or
'scipy.sparse._csc csc_matrix'; state data/indices/indptr/_shape). The stand-in classes live in
fake modules inserted into sys.modules only while pickling; the converter runs in a subprocess
that has neither those fakes nor (necessarily) the real packages.

Run: /usr/bin/python3 tests/reference/test_flame_to_npz.py
     /usr/bin/python3 tests/reference/test_flame_to_npz.py --write-sample DIR   (DIR/head.npz)
"""

import os
import pickle
import subprocess
import sys
import tempfile
import types
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "flame_to_npz.py")
PYTHON = sys.executable or "/usr/bin/python3"

NV, NF, NT = 20, 24, 23
N_SHAPE_SLOTS, N_EXPR_SLOTS = 300, 100


# ---- Stand-ins for chumpy.ch.Ch and scipy.sparse csc_matrix, under their real module paths. ----

class Ch(object):
    """Pickles like chumpy's Ch: object.__reduce_ex__ + __getstate__ returning a dict with 'x'."""

    def __init__(self, x):
        self.x = np.asarray(x, dtype=np.float64)
        # Extra entries a real Ch state carries.
        self._dirty_vars = set()
        self._itr = None
        self._depends_on_deps = {}
        self._make_dense = False
        self._make_sparse = False

    def __getstate__(self):
        return dict(self.__dict__)


class csc_matrix(object):  # noqa: N801 - scipy's name
    def __init__(self, dense):
        dense = np.asarray(dense, dtype=np.float64)
        data, indices, indptr = [], [], [0]
        for c in range(dense.shape[1]):
            rows = np.nonzero(dense[:, c])[0]
            data.extend(dense[rows, c])
            indices.extend(rows)
            indptr.append(len(data))
        self.data = np.asarray(data)
        self.indices = np.asarray(indices, dtype=np.int32)
        self.indptr = np.asarray(indptr, dtype=np.int32)
        self._shape = dense.shape
        self.maxprint = 50


def _install_fakes(sparse_module):
    """Registers Ch as chumpy.ch.Ch and csc_matrix as <sparse_module>.csc_matrix; returns undo."""
    saved = {}
    names = ["chumpy", "chumpy.ch", "scipy", "scipy.sparse", sparse_module]
    for name in names:
        saved[name] = sys.modules.get(name)
    mods = {name: types.ModuleType(name) for name in names}
    mods["chumpy.ch"].Ch = Ch
    mods[sparse_module].csc_matrix = csc_matrix
    sys.modules.update(mods)
    Ch.__module__ = "chumpy.ch"
    csc_matrix.__module__ = sparse_module

    def undo():
        for name, mod in saved.items():
            if mod is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = mod
    return undo


def fake_flame(rng):
    """Arrays with FLAME's ranks and a tiny V."""
    f = np.stack([np.arange(NF) % (NV - 2), np.arange(NF) % (NV - 2) + 1, np.arange(NF) % (NV - 2) + 2],
                 axis=1).astype(np.uint32)
    jreg = np.zeros((5, NV))
    for j in range(5):
        pick = rng.choice(NV, size=4, replace=False)
        jreg[j, pick] = rng.uniform(0.1, 1.0, size=4)
    jreg /= jreg.sum(axis=1, keepdims=True)
    w = rng.uniform(0.0, 1.0, size=(NV, 5)) * (rng.random((NV, 5)) < 0.5)
    w[:, 0] += 0.01
    w /= w.sum(axis=1, keepdims=True)
    return {
        "v_template": rng.normal(size=(NV, 3)) * 0.1,
        "f": f,
        "shapedirs": rng.normal(size=(NV, 3, N_SHAPE_SLOTS + N_EXPR_SLOTS)) * 1e-3,
        "posedirs": rng.normal(size=(NV, 3, 36)) * 1e-3,
        "J_regressor": jreg,
        "weights": w,
        "kintree_table": np.array([[4294967295, 0, 1, 1, 1], [0, 1, 2, 3, 4]], dtype=np.int64),
        "J": rng.normal(size=(5, 3)),
        "bs_style": "lbs",
        "bs_type": "lrotmin",
    }


def write_fake_pickle(path, arrays, sparse_module="scipy.sparse.csc", protocol=2, drop=None, override=None):
    undo = _install_fakes(sparse_module)
    try:
        d = dict(arrays)
        d["shapedirs"] = Ch(d["shapedirs"])
        d["J_regressor"] = csc_matrix(d["J_regressor"])
        if override:
            d.update(override)
        if drop:
            del d[drop]
        with open(path, "wb") as fh:
            pickle.dump(d, fh, protocol=protocol)
    finally:
        undo()
    with open(path, "rb") as fh:
        raw = fh.read()
    return raw


def write_obj(path, v, vt, f, ft):
    with open(path, "w") as fh:
        fh.write("# fake head template\n")
        for p in v:
            fh.write("v %.6f %.6f %.6f\n" % tuple(p))
        for t in vt:
            fh.write("vt %.9f %.9f\n" % tuple(t))
        for a, b in zip(f, ft):
            fh.write("f %d/%d %d/%d %d/%d\n" % (a[0] + 1, b[0] + 1, a[1] + 1, b[1] + 1, a[2] + 1, b[2] + 1))


class FlameToNpzTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="flame_to_npz_")
        self.dir = self.tmp.name
        self.rng = np.random.default_rng(7)
        self.arrays = fake_flame(self.rng)
        self.pkl = os.path.join(self.dir, "generic_model.pkl")
        self.raw = write_fake_pickle(self.pkl, self.arrays)
        # UVs: vt rounded to what the OBJ text holds.
        self.vt = np.round(self.rng.uniform(0, 1, size=(NT, 2)), 9)
        self.ft = (self.arrays["f"].astype(np.int64) + self.rng.integers(0, 3, size=(NF, 3))) % NT
        self.obj = os.path.join(self.dir, "head_template.obj")
        write_obj(self.obj, self.arrays["v_template"], self.vt, self.arrays["f"], self.ft)
        self.l_eyelid = self.rng.normal(size=(NV, 3)) * 1e-3
        self.r_eyelid = self.rng.normal(size=(NV, 3)) * 1e-3
        np.save(os.path.join(self.dir, "l_eyelid.npy"), self.l_eyelid)
        np.save(os.path.join(self.dir, "r_eyelid.npy"), self.r_eyelid)
        self.masks = {"face": np.array([5, 1, 3, 3]), "left_eyeball": np.arange(10, 14),
                      "right_eyeball": np.arange(14, 18), "lips": np.array([2, 7], dtype=np.int32)}
        with open(os.path.join(self.dir, "FLAME_masks.pkl"), "wb") as fh:
            pickle.dump(self.masks, fh, protocol=2)
        self.out = os.path.join(self.dir, "head.npz")

    def tearDown(self):
        self.tmp.cleanup()

    def run_tool(self, *args, pkl=None, uv=None):
        cmd = [PYTHON, TOOL, pkl or self.pkl, "--uv", uv or self.obj, "--out", self.out] + list(args)
        # A clean environment: no fake modules, and no PYTHONPATH that might provide them.
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONSTARTUP")}
        return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)

    def assert_fails(self, result, *needles):
        self.assertEqual(result.returncode, 2, "expected exit 2, got %d\nstdout:%s\nstderr:%s"
                         % (result.returncode, result.stdout, result.stderr))
        for n in needles:
            self.assertIn(n, result.stderr)
        self.assertFalse(os.path.exists(self.out), "no output on failure")

    # ---- The fake pickle really looks like FLAME's. ----

    def test_pickle_references_real_module_paths(self):
        self.assertIn(b"chumpy.ch", self.raw)
        self.assertIn(b"Ch", self.raw)
        self.assertIn(b"scipy.sparse.csc", self.raw)
        self.assertIn(b"csc_matrix", self.raw)
        # And it cannot be loaded without help (no chumpy / fakes here, unless chumpy is installed).
        try:
            import chumpy  # noqa: F401
        except Exception:  # noqa: BLE001
            with self.assertRaises(Exception):
                pickle.loads(self.raw, encoding="latin1")

    # ---- Successful conversions. ----

    def check_output(self, n_shape, n_expr, with_extras=True, vt=None, ft=None):
        vt = self.vt if vt is None else vt
        ft = self.ft if ft is None else ft
        with np.load(self.out, allow_pickle=False) as z:
            expected_keys = {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights",
                             "kintree_table", "vt", "ft", "n_shape", "n_expr"}
            if with_extras:
                expected_keys |= {"l_eyelid", "r_eyelid"} | {"mask_" + k for k in self.masks}
            self.assertEqual(set(z.files), expected_keys)
            a = self.arrays
            np.testing.assert_array_equal(z["v_template"], a["v_template"])
            self.assertEqual(z["v_template"].shape, (NV, 3))
            self.assertEqual(z["f"].shape, (NF, 3))
            self.assertEqual(z["f"].dtype.kind, "i")
            np.testing.assert_array_equal(z["f"], a["f"].astype(np.int64))
            self.assertEqual(z["shapedirs"].shape, (NV, 3, n_shape + n_expr))
            np.testing.assert_array_equal(z["shapedirs"][:, :, :n_shape], a["shapedirs"][:, :, :n_shape])
            np.testing.assert_array_equal(z["shapedirs"][:, :, n_shape:], a["shapedirs"][:, :, 300:300 + n_expr])
            self.assertEqual(z["posedirs"].shape, (NV, 3, 36))
            np.testing.assert_array_equal(z["posedirs"], a["posedirs"])
            self.assertEqual(z["J_regressor"].shape, (5, NV))
            np.testing.assert_array_equal(z["J_regressor"], a["J_regressor"])
            self.assertEqual(z["weights"].shape, (NV, 5))
            np.testing.assert_array_equal(z["weights"], a["weights"])
            self.assertEqual(z["kintree_table"].dtype, np.int64)
            np.testing.assert_array_equal(z["kintree_table"], [[-1, 0, 1, 1, 1], [0, 1, 2, 3, 4]])
            self.assertEqual(z["vt"].shape, (NT, 2))
            np.testing.assert_allclose(z["vt"], vt, rtol=0, atol=1e-12)
            self.assertEqual(z["ft"].shape, (NF, 3))
            np.testing.assert_array_equal(z["ft"], ft)
            self.assertEqual(z["n_shape"].shape, ())
            self.assertEqual(z["n_shape"].dtype, np.int64)
            self.assertEqual(int(z["n_shape"]), n_shape)
            self.assertEqual(z["n_expr"].dtype, np.int64)
            self.assertEqual(int(z["n_expr"]), n_expr)
            if with_extras:
                np.testing.assert_array_equal(z["l_eyelid"], self.l_eyelid)
                np.testing.assert_array_equal(z["r_eyelid"], self.r_eyelid)
                for k, v in self.masks.items():
                    m = z["mask_" + k]
                    self.assertEqual(m.ndim, 1)
                    self.assertEqual(m.dtype.kind, "i")
                    np.testing.assert_array_equal(m, np.unique(v))
            # Stored, not compressed (np.savez).
        import zipfile
        with zipfile.ZipFile(self.out) as zf:
            self.assertTrue(all(i.compress_type == zipfile.ZIP_STORED for i in zf.infolist()))

    def full_args(self):
        return ["--masks", os.path.join(self.dir, "FLAME_masks.pkl"),
                "--l-eyelid", os.path.join(self.dir, "l_eyelid.npy"),
                "--r-eyelid", os.path.join(self.dir, "r_eyelid.npy")]

    def test_converts_everything(self):
        r = self.run_tool(*self.full_args())
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_output(300, 100)

    def test_fewer_components(self):
        r = self.run_tool("--n-shape", "100", "--n-expr", "50")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_output(100, 50, with_extras=False)

    def test_new_scipy_module_path_and_protocol_0(self):
        # FLAME 2023-era pickles reference scipy.sparse._csc; old Python 2 dumps may use protocol 0/1
        # (copy_reg._reconstructor instead of NEWOBJ).
        for module, protocol in (("scipy.sparse._csc", 4), ("scipy.sparse.csc", 0), ("scipy.sparse._csc", 1)):
            with self.subTest(module=module, protocol=protocol):
                raw = write_fake_pickle(self.pkl, self.arrays, sparse_module=module, protocol=protocol)
                self.assertIn(module.encode(), raw)
                r = self.run_tool(*self.full_args())
                self.assertEqual(r.returncode, 0, r.stderr)
                self.check_output(300, 100)
                os.remove(self.out)

    def test_uv_from_flame_texture_npz(self):
        tex = os.path.join(self.dir, "FLAME_texture.npz")
        vt = self.rng.uniform(0, 1, size=(NT + 3, 2))
        ft = self.rng.integers(0, NT + 3, size=(NF, 3))
        np.savez(tex, mean=np.zeros((4, 4, 3)), tex_dir=np.zeros((4, 4, 3, 2)), vt=vt, ft=ft)
        r = self.run_tool(uv=tex)
        self.assertEqual(r.returncode, 0, r.stderr)
        with np.load(self.out) as z:
            np.testing.assert_array_equal(z["vt"], vt)
            np.testing.assert_array_equal(z["ft"], ft)

    def test_dense_arrays_and_uint_kintree(self):
        # FLAME 2023 Open style: everything may already be plain numpy; kintree as uint32.
        arrays = dict(self.arrays)
        arrays["kintree_table"] = np.array([[4294967295, 0, 1, 1, 1], [0, 1, 2, 3, 4]], dtype=np.uint32)
        with open(self.pkl, "wb") as fh:
            pickle.dump(arrays, fh, protocol=2)
        r = self.run_tool()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_output(300, 100, with_extras=False)

    # ---- Bad inputs: exit 2 and a message naming the key. ----

    def test_missing_key(self):
        for key in ("v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table", "f"):
            with self.subTest(key=key):
                write_fake_pickle(self.pkl, self.arrays, drop=key)
                self.assert_fails(self.run_tool(), key, "missing")

    def test_wrong_shapedirs_shape(self):
        bad = self.arrays["shapedirs"][:, :, :350]  # 300 + 50: not enough for 100 expression comps
        write_fake_pickle(self.pkl, self.arrays, override={"shapedirs": Ch(bad)})
        self.assert_fails(self.run_tool(), "shapedirs", "(%d, 3, 400)" % NV)
        bad = self.arrays["shapedirs"][:NV - 1]
        write_fake_pickle(self.pkl, self.arrays, override={"shapedirs": Ch(bad)})
        self.assert_fails(self.run_tool(), "shapedirs")

    def test_wrong_posedirs_and_regressor_shape(self):
        write_fake_pickle(self.pkl, self.arrays, override={"posedirs": self.arrays["posedirs"][:, :, :27]})
        self.assert_fails(self.run_tool(), "posedirs", "(%d, 3, 36)" % NV)
        write_fake_pickle(self.pkl, self.arrays, override={"J_regressor": csc_matrix(np.ones((4, NV)) / NV)})
        self.assert_fails(self.run_tool(), "J_regressor", "(5, %d)" % NV)
        write_fake_pickle(self.pkl, self.arrays, override={"weights": self.arrays["weights"][:, :4]})
        self.assert_fails(self.run_tool(), "weights", "(%d, 5)" % NV)

    def test_face_index_out_of_range(self):
        f = self.arrays["f"].copy()
        f[3, 1] = NV
        write_fake_pickle(self.pkl, self.arrays, override={"f": f})
        self.assert_fails(self.run_tool(), "f:")

    def test_obj_face_count_mismatch(self):
        write_obj(self.obj, self.arrays["v_template"], self.vt, self.arrays["f"][:-1], self.ft[:-1])
        self.assert_fails(self.run_tool(), "ft", "(%d, 3)" % NF)

    def test_obj_face_order_mismatch(self):
        f = self.arrays["f"][::-1]
        write_obj(self.obj, self.arrays["v_template"], self.vt, f, self.ft)
        self.assert_fails(self.run_tool(), "f:", "order")

    def test_obj_without_vt_indices(self):
        with open(self.obj, "w") as fh:
            for p in self.arrays["v_template"]:
                fh.write("v %f %f %f\n" % tuple(p))
            for t in self.vt:
                fh.write("vt %f %f\n" % tuple(t))
            for a in self.arrays["f"]:
                fh.write("f %d %d %d\n" % tuple(a + 1))
        self.assert_fails(self.run_tool(), "vt")

    def test_bad_eyelid_shape(self):
        np.save(os.path.join(self.dir, "r_eyelid.npy"), np.zeros((NV, 2)))
        self.assert_fails(self.run_tool(*self.full_args()), "r_eyelid", "(%d, 3)" % NV)
        self.assert_fails(self.run_tool("--l-eyelid", os.path.join(self.dir, "l_eyelid.npy")), "r_eyelid")

    def test_mask_out_of_range(self):
        with open(os.path.join(self.dir, "FLAME_masks.pkl"), "wb") as fh:
            pickle.dump({"face": np.array([0, NV])}, fh)
        self.assert_fails(self.run_tool("--masks", os.path.join(self.dir, "FLAME_masks.pkl")), "mask_face")

    def write_static_embedding(self, faces, bary):
        path = os.path.join(self.dir, "flame_static_embedding.pkl")
        with open(path, "wb") as fh:
            pickle.dump({"lmk_face_idx": faces, "lmk_b_coords": bary}, fh, protocol=2)
        return path

    def test_landmarks_from_flame_static_embedding(self):
        faces = self.rng.integers(0, NF, size=51).astype(np.uint32)
        bary = self.rng.dirichlet([1, 1, 1], size=51)
        r = self.run_tool("--landmarks", self.write_static_embedding(faces, bary))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("landmarks=51", r.stdout)
        with np.load(self.out, allow_pickle=False) as z:
            np.testing.assert_array_equal(z["lmk_faces_idx"], faces.astype(np.int64))
            np.testing.assert_array_equal(z["lmk_bary_coords"], bary)

    def test_landmarks_from_deca_npy_prefer_all_68(self):
        faces68 = self.rng.integers(0, NF, size=(1, 68))
        bary68 = self.rng.dirichlet([1, 1, 1], size=(1, 68))
        d = {"full_lmk_faces_idx": faces68, "full_lmk_bary_coords": bary68,
             "static_lmk_faces_idx": faces68[0, 17:], "static_lmk_bary_coords": bary68[0, 17:]}
        path = os.path.join(self.dir, "landmark_embedding.npy")
        np.save(path, np.array(d, dtype=object), allow_pickle=True)
        r = self.run_tool("--landmarks", path)
        self.assertEqual(r.returncode, 0, r.stderr)
        with np.load(self.out, allow_pickle=False) as z:
            np.testing.assert_array_equal(z["lmk_faces_idx"], faces68[0])
            np.testing.assert_array_equal(z["lmk_bary_coords"], bary68[0])

    def test_landmark_errors_name_the_key(self):
        bary = np.full((51, 3), 1.0 / 3)
        self.assert_fails(self.run_tool("--landmarks", self.write_static_embedding(np.full(51, NF), bary)),
                          "lmk_face_idx", "F = %d faces" % NF)
        self.assert_fails(self.run_tool("--landmarks", self.write_static_embedding(np.zeros(50, np.int64), bary[:50])),
                          "lmk_face_idx: 50 landmarks")
        path = os.path.join(self.dir, "plain.npy")
        np.save(path, np.zeros(3))
        self.assert_fails(self.run_tool("--landmarks", path), "landmarks", "expected a pickled dict")

    def test_uv_is_required(self):
        cmd = [PYTHON, TOOL, self.pkl, "--out", self.out]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--uv", r.stderr)

    def test_chumpy_object_without_array(self):
        undo = _install_fakes("scipy.sparse.csc")
        try:
            d = dict(self.arrays)
            ch = Ch(d["shapedirs"])
            del ch.x
            ch.a = 1
            d["shapedirs"] = ch
            d["J_regressor"] = csc_matrix(d["J_regressor"])
            with open(self.pkl, "wb") as fh:
                pickle.dump(d, fh, protocol=2)
        finally:
            undo()
        self.assert_fails(self.run_tool(), "shapedirs", "chumpy")


def write_sample(out_dir):
    """Writes a fake FLAME pickle, OBJ, eyelids and masks into out_dir and converts them to
    out_dir/head.npz (used by tests/tools/flame_to_npz_test.cc to load the result in C++)."""
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(11)
    arrays = fake_flame(rng)
    pkl = os.path.join(out_dir, "generic_model.pkl")
    write_fake_pickle(pkl, arrays)
    obj = os.path.join(out_dir, "head_template.obj")
    vt = rng.uniform(0, 1, size=(NT, 2))
    ft = (arrays["f"].astype(np.int64) + rng.integers(0, 3, size=(NF, 3))) % NT
    write_obj(obj, arrays["v_template"], vt, arrays["f"], ft)
    np.save(os.path.join(out_dir, "l_eyelid.npy"), rng.normal(size=(NV, 3)) * 1e-3)
    np.save(os.path.join(out_dir, "r_eyelid.npy"), rng.normal(size=(NV, 3)) * 1e-3)
    with open(os.path.join(out_dir, "FLAME_masks.pkl"), "wb") as fh:
        pickle.dump({"face": np.array([4, 2, 9]), "left_eyeball": np.arange(10, 14),
                     "right_eyeball": np.arange(14, 18)}, fh, protocol=2)
    with open(os.path.join(out_dir, "flame_static_embedding.pkl"), "wb") as fh:
        pickle.dump({"lmk_face_idx": np.arange(51) % NF, "lmk_b_coords": np.full((51, 3), 0.25) + np.eye(3)[np.arange(51) % 3] * 0.25},
                    fh, protocol=2)
    cmd = [PYTHON, TOOL, pkl, "--uv", obj, "--masks", os.path.join(out_dir, "FLAME_masks.pkl"),
           "--landmarks", os.path.join(out_dir, "flame_static_embedding.pkl"),
           "--l-eyelid", os.path.join(out_dir, "l_eyelid.npy"),
           "--r-eyelid", os.path.join(out_dir, "r_eyelid.npy"),
           "--n-shape", "300", "--n-expr", "100", "--out", os.path.join(out_dir, "head.npz")]
    return subprocess.run(cmd).returncode


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--write-sample":
        sys.exit(write_sample(sys.argv[2]))
    unittest.main(verbosity=2)
