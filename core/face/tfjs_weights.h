// File: tfjs_weights.h
//
// TensorFlow.js weight files, read by an own parser: a manifest `NAME-weights_manifest.json`
// and its binary shards. The manifest is a JSON list of groups
//
//   [{"paths": ["NAME.bin", ...],
//     "weights": [{"name": "dense0/conv0/filters", "shape": [3, 3, 3, 32], "dtype": "float32",
//                  "quantization": {"dtype": "uint8", "scale": 0.0048, "min": -0.58}}, ...]}, ...]
//
// A group's shards, concatenated in `paths` order, hold its weights one after the other in
// manifest order, each prod(shape) values (a scalar, shape [], is one): float32 / int32
// little-endian, bool one byte each, or — with `quantization` — uint8 / uint16 codes q decoded as
// tfjs does (io_utils decodeWeight): float32 = q·scale + min (computed in double, then rounded
// to float), int32 = round(q·scale + min); float16-quantized float32 as IEEE halves. The shard
// bytes must add up exactly to what the weights need. Every field is validated: the manifest is
// a list of groups with non-empty `paths` (relative names inside the model's folder: no '/'
// prefix, no '..') and `weights` entries with a unique non-empty name, a shape of non-negative
// integers (rank ≤ 8, product overflow-checked), a known dtype and, when quantized, a known
// quantization dtype with finite `scale` and `min`; decoded floats must be finite. Errors are
// INVALID_ARGUMENT (NOT_FOUND for a missing shard or tensor) naming the file and the tensor:
// "tfjs weights 'DIR/x-weights_manifest.json': tensor 'fc/bias': shards hold 130 bytes of the 136 needed".
//
//   ASSIGN_OR_RETURN(TfjsWeights w, LoadTfjsWeights("/usr/local/share/gaia/face-models", "face_landmark_68_model"));
//   ASSIGN_OR_RETURN(const std::vector<float>* bias, w.Floats("fc/bias", {136}));
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace gaia {

enum class TfjsDType { kFloat32, kInt32, kBool };

// Reads the shard `path` (a manifest `paths` entry); NOT_FOUND when it does not exist.
using TfjsShardReader = std::function<absl::StatusOr<std::string>(const std::string& path)>;

struct TfjsTensor {
  TfjsDType dtype = TfjsDType::kFloat32;
  std::vector<int64_t> shape;
  std::vector<float> floats;  // float32 tensors
  std::vector<int32_t> ints;  // int32 and bool tensors
};

class TfjsWeights {
 public:
  const std::map<std::string, TfjsTensor>& tensors() const { return tensors_; }

  // A float32 tensor of exactly `shape`: NOT_FOUND when absent, INVALID_ARGUMENT for another
  // dtype or shape, both naming the source and the tensor.
  absl::StatusOr<const std::vector<float>*> Floats(std::string_view name, const std::vector<int64_t>& shape) const;

 private:
  friend absl::StatusOr<TfjsWeights> ParseTfjsWeights(std::string_view, std::string_view, const TfjsShardReader&);
  std::string source_;
  std::map<std::string, TfjsTensor> tensors_;
};

// Parses `manifest_json` and decodes the shards `read_shard` returns; `source` names the
// manifest in errors.
absl::StatusOr<TfjsWeights> ParseTfjsWeights(std::string_view source, std::string_view manifest_json,
                                             const TfjsShardReader& read_shard);

// Reads `dir/MODEL-weights_manifest.json` and its shards from `dir`.
absl::StatusOr<TfjsWeights> LoadTfjsWeights(const std::string& dir, std::string_view model);

}  // namespace gaia
