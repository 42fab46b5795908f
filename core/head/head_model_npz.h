// File: head_model_npz.h
//
// Loads and saves a HeadModel as an .npz with FLAME's own key names and shapes (the format is
// specified in docs/flame-npz.md): v_template (V,3), f (F,3), shapedirs (V,3,n_shape+n_expr),
// posedirs (V,3,36), J_regressor (5,V), weights (V,5), kintree_table (2,5), vt (T,2), ft (F,3),
// optional l_eyelid/r_eyelid (V,3), mask_<region> index arrays and the landmark embedding
// lmk_faces_idx (N,) + lmk_bary_coords (N,3) with N = 51 or 68, and scalars n_shape, n_expr.
// Every shape is checked against V (taken from v_template) and every index against its limit;
// errors are INVALID_ARGUMENT (NOT_FOUND for a missing key or file) naming the key and the
// expected shape, then the result passes ValidateHeadModel().
//
//   ASSIGN_OR_RETURN(HeadModel flame, LoadHeadModelNpz("models/flame2023.npz"));
//   RETURN_IF_ERROR(SaveHeadModelNpz(flame, "/tmp/copy.npz"));
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/head/head_model.h"
#include "core/io/npz.h"

namespace gaia {

// Builds a HeadModel from the arrays of an npz (float32 or float64 for real arrays, any integer
// dtype for index arrays). Keys other than those of docs/flame-npz.md are ignored.
absl::StatusOr<HeadModel> HeadModelFromNpz(const Npz& npz, std::string name);

// ReadNpz(path) then HeadModelFromNpz(npz, path); errors are prefixed with the path.
absl::StatusOr<HeadModel> LoadHeadModelNpz(const std::string& path);

// The arrays SaveHeadModelNpz writes: float32 arrays, int32 index arrays (f, ft, kintree_table,
// mask_<region>, lmk_faces_idx: 68 entries, or 51 for points 17–67), and n_shape/n_expr as 0-d
// int64. The model must pass ValidateHeadModel().
absl::StatusOr<Npz> HeadModelToNpz(const HeadModel& model);

// HeadModelToNpz written with WriteNpz (STORED members, crash-safe rename).
absl::Status SaveHeadModelNpz(const HeadModel& model, const std::string& path);

}  // namespace gaia
