// File: head_model_npz.cc
//
// HeadModel <-> npz (see head_model_npz.h and docs/flame-npz.md). FLAME stores the blendshape
// bases vertex-major, [V, 3, L]; HeadModel stores them component-major, [L, V*3], so loading and
// saving transpose a [V*3, L] row-major matrix.

#include "core/head/head_model_npz.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

// Largest V (and F, T) accepted, so that V * 3 fits an int.
constexpr int64_t kMaxRows = std::numeric_limits<int>::max() / 3;
// Largest n_shape / n_expr accepted.
constexpr int64_t kMaxComponents = int64_t{1} << 20;
// FLAME's pickle stores the root's parent as uint32(-1).
constexpr int64_t kUInt32MinusOne = 4294967295;

absl::StatusOr<int> ReadCount(const Npz& npz, std::string_view key) {
  ASSIGN_OR_RETURN(const double value, npz.ReadScalar(key));
  if (value < 0 || value > static_cast<double>(kMaxComponents) || std::floor(value) != value) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: expected a non-negative integer scalar (at most %d), got %g", key, kMaxComponents,
        value));
  }
  return static_cast<int>(value);
}

// Every entry of `indices` must lie in [0, limit).
absl::Status CheckIndexRange(std::string_view key, const std::vector<int64_t>& indices,
                             int64_t limit, std::string_view limit_name) {
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] < 0 || indices[i] >= limit) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: index %d at flat index %d is out of range [0, %d) (%s = %d)", key, indices[i], i,
          limit, limit_name, limit));
    }
  }
  return absl::OkStatus();
}

Faces3i ToFaces(const std::vector<int64_t>& values) {
  Faces3i faces(static_cast<Eigen::Index>(values.size() / 3), 3);
  for (size_t i = 0; i < values.size(); ++i) faces.data()[i] = static_cast<int>(values[i]);
  return faces;
}

// [V, 3, L] (C order) → [L, V*3].
MatXfR ToComponentMajor(const std::vector<float>& flame, int64_t v, int64_t l) {
  return Eigen::Map<const MatXfR>(flame.data(), v * 3, l).transpose();
}

// [L, V*3] → [V, 3, L] (C order), as a float32 npy array.
NpyArray ToVertexMajor(const MatXfR& dirs, int64_t v) {
  const MatXfR t = dirs.transpose();  // [V*3, L] row-major
  return MakeNpy({v, 3, static_cast<int64_t>(dirs.rows())}, t.data());
}

absl::Status CheckKintree(const std::vector<int64_t>& table) {
  std::vector<int64_t> parents(table.begin(), table.begin() + kNumJoints);
  if (parents[0] == kUInt32MinusOne) parents[0] = -1;
  bool ok = true;
  for (int j = 0; j < kNumJoints; ++j) {
    ok = ok && parents[j] == kFlameParents[j] && table[kNumJoints + j] == j;
  }
  if (!ok) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "kintree_table: expected [[-1, 0, 1, 1, 1], [0, 1, 2, 3, 4]] (root parent stored as -1 "
        "or 4294967295), got [[%s], [%s]]",
        absl::StrJoin(table.begin(), table.begin() + kNumJoints, ", "),
        absl::StrJoin(table.begin() + kNumJoints, table.end(), ", ")));
  }
  return absl::OkStatus();
}

// FLAME's static landmark embedding: lmk_faces_idx (N,) and lmk_bary_coords (N, 3) with N = 51
// (iBUG points 17–67) or 68 (all of them), and optionally lmk_offsets (N, 3), each point's offset
// off the surface (landmark_embedding.h; absent: none).
absl::StatusOr<LandmarkEmbedding> ReadLandmarks(const Npz& npz, int64_t num_faces) {
  LandmarkEmbedding e;
  const bool has_faces = npz.Has("lmk_faces_idx"), has_bary = npz.Has("lmk_bary_coords");
  if (has_faces != has_bary) {
    return absl::InvalidArgumentError(absl::StrCat(
        has_faces ? "lmk_faces_idx: present without lmk_bary_coords"
                  : "lmk_bary_coords: present without lmk_faces_idx",
        "; give both landmark arrays or neither"));
  }
  if (!has_faces) return e;
  std::vector<int64_t> shape;
  ASSIGN_OR_RETURN(const std::vector<int64_t> faces, npz.ReadInts("lmk_faces_idx", {-1}, &shape));
  const int64_t n = shape[0];
  if (n != kNumInnerLandmarks && n != kNumLandmarks) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "lmk_faces_idx: expected shape (%d,) (iBUG points %d-67) or (%d,), got %s", kNumInnerLandmarks,
        kFirstInnerLandmark, kNumLandmarks, ShapeToString(shape)));
  }
  RETURN_IF_ERROR(CheckIndexRange("lmk_faces_idx", faces, num_faces, "F"));
  ASSIGN_OR_RETURN(const std::vector<float> bary, npz.ReadFloats("lmk_bary_coords", {n, 3}));
  const int first = static_cast<int>(kNumLandmarks - n);
  for (int64_t k = 0; k < n; ++k) {
    e.face[first + k] = static_cast<int>(faces[k]);
    e.bary[first + k] = Eigen::Vector3f(bary[3 * k], bary[3 * k + 1], bary[3 * k + 2]);
  }
  RETURN_IF_ERROR(ValidateLandmarkEmbedding(e, static_cast<int>(num_faces), "lmk_bary_coords"));
  if (npz.Has("lmk_offsets")) {
    ASSIGN_OR_RETURN(const std::vector<float> offsets, npz.ReadFloats("lmk_offsets", {n, 3}));
    for (int64_t k = 0; k < n; ++k) {
      e.offset[first + k] = Eigen::Vector3f(offsets[3 * k], offsets[3 * k + 1], offsets[3 * k + 2]);
    }
    RETURN_IF_ERROR(ValidateLandmarkEmbedding(e, static_cast<int>(num_faces), "lmk_offsets"));
  }
  return e;
}

absl::Status WriteLandmarks(const LandmarkEmbedding& e, Npz& npz) {
  if (e.empty()) return absl::OkStatus();
  const bool all = e.count() == kNumLandmarks;
  if (!all && !e.inner_only()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "landmarks: %d points defined; lmk_faces_idx holds all 68 or exactly points %d-67", e.count(),
        kFirstInnerLandmark));
  }
  const int first = all ? 0 : kFirstInnerLandmark;
  std::vector<int32_t> faces;
  std::vector<float> bary, offsets;
  bool any_offset = false;
  for (int i = first; i < kNumLandmarks; ++i) {
    faces.push_back(e.face[i]);
    bary.insert(bary.end(), e.bary[i].data(), e.bary[i].data() + 3);
    offsets.insert(offsets.end(), e.offset[i].data(), e.offset[i].data() + 3);
    any_offset |= !e.offset[i].isZero();
  }
  const int64_t n = static_cast<int64_t>(faces.size());
  npz.Set("lmk_faces_idx", MakeNpy({n}, faces.data()));
  npz.Set("lmk_bary_coords", MakeNpy({n, 3}, bary.data()));
  if (any_offset) npz.Set("lmk_offsets", MakeNpy({n, 3}, offsets.data()));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<HeadModel> HeadModelFromNpz(const Npz& npz, std::string name) {
  HeadModel model;
  model.name = std::move(name);
  std::vector<int64_t> shape;

  ASSIGN_OR_RETURN(const std::vector<float> v_template,
                   npz.ReadFloats("v_template", {-1, 3}, &shape));
  const int64_t v = shape[0];
  if (v < 1 || v > kMaxRows) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "v_template: expected shape (V, 3) with 1 <= V <= %d, got %s", kMaxRows,
        ShapeToString(shape)));
  }
  model.v_template = Eigen::Map<const Points3f>(v_template.data(), v, 3);

  ASSIGN_OR_RETURN(model.n_shape, ReadCount(npz, "n_shape"));
  ASSIGN_OR_RETURN(model.n_expr, ReadCount(npz, "n_expr"));
  const int64_t l = int64_t{model.n_shape} + model.n_expr;
  ASSIGN_OR_RETURN(const std::vector<float> shapedirs,
                   npz.ReadFloats("shapedirs", {v, 3, -1}, &shape));
  if (shape[2] != l) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "shapedirs: expected shape %s (V, 3, n_shape + n_expr) with n_shape = %d, n_expr = %d, "
        "got %s",
        ShapeToString({v, 3, l}), model.n_shape, model.n_expr, ShapeToString(shape)));
  }
  model.shapedirs = ToComponentMajor(shapedirs, v, l);

  ASSIGN_OR_RETURN(const std::vector<float> posedirs,
                   npz.ReadFloats("posedirs", {v, 3, kNumPoseFeatures}));
  model.posedirs = ToComponentMajor(posedirs, v, kNumPoseFeatures);

  ASSIGN_OR_RETURN(const std::vector<float> j_regressor,
                   npz.ReadFloats("J_regressor", {kNumJoints, v}));
  model.j_regressor = Eigen::Map<const MatXfR>(j_regressor.data(), kNumJoints, v);

  ASSIGN_OR_RETURN(const std::vector<float> weights, npz.ReadFloats("weights", {v, kNumJoints}));
  model.weights = Eigen::Map<const MatXfR>(weights.data(), v, kNumJoints);

  ASSIGN_OR_RETURN(const std::vector<int64_t> kintree,
                   npz.ReadInts("kintree_table", {2, kNumJoints}));
  RETURN_IF_ERROR(CheckKintree(kintree));
  model.parents = kFlameParents;

  ASSIGN_OR_RETURN(const std::vector<int64_t> f, npz.ReadInts("f", {-1, 3}, &shape));
  const int64_t num_faces = shape[0];
  if (num_faces < 1 || num_faces > kMaxRows) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "f: expected shape (F, 3) with 1 <= F <= %d, got %s", kMaxRows, ShapeToString(shape)));
  }
  RETURN_IF_ERROR(CheckIndexRange("f", f, v, "V"));
  model.faces = ToFaces(f);

  ASSIGN_OR_RETURN(const std::vector<float> vt, npz.ReadFloats("vt", {-1, 2}, &shape));
  const int64_t num_uv = shape[0];
  if (num_uv > kMaxRows) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "vt: expected shape (T, 2) with T <= %d, got %s", kMaxRows, ShapeToString(shape)));
  }
  model.uv = Eigen::Map<const Points2f>(vt.data(), num_uv, 2);

  ASSIGN_OR_RETURN(const std::vector<int64_t> ft, npz.ReadInts("ft", {num_faces, 3}));
  RETURN_IF_ERROR(CheckIndexRange("ft", ft, num_uv, "T"));
  model.uv_faces = ToFaces(ft);

  const bool has_l = npz.Has("l_eyelid");
  const bool has_r = npz.Has("r_eyelid");
  if (has_l != has_r) {
    return absl::InvalidArgumentError(absl::StrCat(
        has_l ? "l_eyelid: present without r_eyelid" : "r_eyelid: present without l_eyelid",
        "; give both eyelid arrays (V, 3) or neither"));
  }
  if (has_l) {
    ASSIGN_OR_RETURN(const std::vector<float> l_eyelid, npz.ReadFloats("l_eyelid", {v, 3}));
    ASSIGN_OR_RETURN(const std::vector<float> r_eyelid, npz.ReadFloats("r_eyelid", {v, 3}));
    model.l_eyelid = Eigen::Map<const Points3f>(l_eyelid.data(), v, 3);
    model.r_eyelid = Eigen::Map<const Points3f>(r_eyelid.data(), v, 3);
  }

  for (const std::string& key : npz.Keys()) {
    if (!key.starts_with("mask_")) continue;
    const std::string region = key.substr(5);
    if (region.empty()) {
      return absl::InvalidArgumentError("mask_: empty region name (expected mask_<region>)");
    }
    ASSIGN_OR_RETURN(std::vector<int64_t> indices, npz.ReadInts(key, {-1}));
    RETURN_IF_ERROR(CheckIndexRange(key, indices, v, "V"));
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
    model.masks[region] = std::vector<int>(indices.begin(), indices.end());
  }
  ASSIGN_OR_RETURN(model.landmarks, ReadLandmarks(npz, num_faces));

  RETURN_IF_ERROR(ValidateHeadModel(model));
  return model;
}

absl::StatusOr<HeadModel> LoadHeadModelNpz(const std::string& path) {
  ASSIGN_OR_RETURN(const Npz npz, ReadNpz(path));
  absl::StatusOr<HeadModel> model = HeadModelFromNpz(npz, path);
  if (!model.ok()) {
    return absl::Status(model.status().code(),
                        absl::StrCat(path, ": ", model.status().message()));
  }
  return model;
}

absl::StatusOr<Npz> HeadModelToNpz(const HeadModel& model) {
  RETURN_IF_ERROR(ValidateHeadModel(model));
  const int64_t v = model.num_vertices();
  Npz npz;
  npz.Set("v_template", MakeNpy({v, 3}, model.v_template.data()));
  npz.Set("f", MakeNpy({model.faces.rows(), 3}, model.faces.data()));
  npz.Set("shapedirs", ToVertexMajor(model.shapedirs, v));
  npz.Set("posedirs", ToVertexMajor(model.posedirs, v));
  npz.Set("J_regressor", MakeNpy({kNumJoints, v}, model.j_regressor.data()));
  npz.Set("weights", MakeNpy({v, kNumJoints}, model.weights.data()));
  int32_t kintree[2 * kNumJoints];
  for (int j = 0; j < kNumJoints; ++j) {
    kintree[j] = model.parents[j];
    kintree[kNumJoints + j] = j;
  }
  npz.Set("kintree_table", MakeNpy({2, kNumJoints}, kintree));
  npz.Set("vt", MakeNpy({model.uv.rows(), 2}, model.uv.data()));
  npz.Set("ft", MakeNpy({model.uv_faces.rows(), 3}, model.uv_faces.data()));
  if (model.has_eyelids()) {
    npz.Set("l_eyelid", MakeNpy({v, 3}, model.l_eyelid.data()));
    npz.Set("r_eyelid", MakeNpy({v, 3}, model.r_eyelid.data()));
  }
  for (const auto& [region, indices] : model.masks) {
    if (region.empty()) {
      return absl::InvalidArgumentError("masks: empty region name (saved as mask_<region>)");
    }
    npz.Set(absl::StrCat("mask_", region),
            MakeNpy({static_cast<int64_t>(indices.size())}, indices.data()));
  }
  RETURN_IF_ERROR(WriteLandmarks(model.landmarks, npz));
  const int64_t n_shape = model.n_shape;
  const int64_t n_expr = model.n_expr;
  npz.Set("n_shape", MakeNpy({}, &n_shape));
  npz.Set("n_expr", MakeNpy({}, &n_expr));
  return npz;
}

absl::Status SaveHeadModelNpz(const HeadModel& model, const std::string& path) {
  ASSIGN_OR_RETURN(const Npz npz, HeadModelToNpz(model));
  return WriteNpz(path, npz, /*compress=*/false);
}

}  // namespace gaia
