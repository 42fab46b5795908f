#include "core/face/tfjs_weights.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

static_assert(std::endian::native == std::endian::little, "tfjs shards are little-endian");

using nlohmann::json;

constexpr int kMaxRank = 8;
constexpr int64_t kMaxValues = int64_t{1} << 34;  // per tensor; far above any face net

enum class Quantization { kNone, kUint8, kUint16, kFloat16 };

struct WeightSpec {
  std::string name;
  std::vector<int64_t> shape;
  int64_t count = 1;  // prod(shape)
  TfjsDType dtype = TfjsDType::kFloat32;
  Quantization quantization = Quantization::kNone;
  double scale = 1, min = 0;
};

struct WeightGroup {
  std::vector<std::string> paths;
  std::vector<WeightSpec> weights;
};

std::string ShapeString(const std::vector<int64_t>& shape) { return absl::StrCat("[", absl::StrJoin(shape, ", "), "]"); }

const char* DTypeName(TfjsDType dtype) {
  switch (dtype) {
    case TfjsDType::kFloat32: return "float32";
    case TfjsDType::kInt32: return "int32";
    case TfjsDType::kBool: return "bool";
  }
  return "?";
}

// Builds errors that name the manifest ("tfjs weights 'x-weights_manifest.json': ...").
class ErrorContext {
 public:
  explicit ErrorContext(const std::string& source) : prefix_(absl::StrCat("tfjs weights '", source, "': ")) {}
  absl::Status Invalid(const std::string& what) const { return absl::InvalidArgumentError(absl::StrCat(prefix_, what)); }
  absl::Status Tensor(const std::string& name, const std::string& what) const {
    return Invalid(absl::StrCat("tensor '", name, "': ", what));
  }

 private:
  std::string prefix_;
};

absl::StatusOr<std::vector<int64_t>> ParseShape(const json& j, const std::string& name, const ErrorContext& err) {
  if (!j.is_array()) return err.Tensor(name, "'shape' is not a list");
  if (j.size() > kMaxRank) return err.Tensor(name, absl::StrCat("rank ", j.size(), " exceeds ", kMaxRank));
  std::vector<int64_t> shape;
  for (const json& d : j) {
    if (!d.is_number_integer() || d.get<int64_t>() < 0 || d.get<int64_t>() > kMaxValues) {
      return err.Tensor(name, absl::StrCat("'shape' ", j.dump(), " is not a list of integers in [0, ", kMaxValues, "]"));
    }
    shape.push_back(d.get<int64_t>());
  }
  return shape;
}

absl::StatusOr<int64_t> ValueCount(const std::vector<int64_t>& shape, const std::string& name, const ErrorContext& err) {
  int64_t count = 1;
  for (const int64_t d : shape) {
    if (d != 0 && count > kMaxValues / d) {
      return err.Tensor(name, absl::StrCat("shape ", ShapeString(shape), " has more than ", kMaxValues, " values"));
    }
    count *= d;
  }
  return count;
}

absl::StatusOr<TfjsDType> ParseDType(const json& j, const std::string& name, const ErrorContext& err) {
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "float32") return TfjsDType::kFloat32;
    if (s == "int32") return TfjsDType::kInt32;
    if (s == "bool") return TfjsDType::kBool;
  }
  return err.Tensor(name, absl::StrCat("unsupported dtype ", j.dump(), " (expected float32, int32 or bool)"));
}

absl::Status ParseQuantization(const json& j, WeightSpec& spec, const ErrorContext& err) {
  if (!j.is_object() || !j.contains("dtype") || !j["dtype"].is_string()) {
    return err.Tensor(spec.name, "'quantization' is not an object with a string 'dtype'");
  }
  const std::string& q = j["dtype"].get_ref<const std::string&>();
  if (q == "float16") {
    if (spec.dtype != TfjsDType::kFloat32) return err.Tensor(spec.name, "float16 quantization needs dtype float32");
    spec.quantization = Quantization::kFloat16;
    return absl::OkStatus();
  }
  if (q != "uint8" && q != "uint16") {
    return err.Tensor(spec.name, absl::StrCat("unsupported quantization dtype '", q, "' (uint8, uint16 or float16)"));
  }
  if (spec.dtype == TfjsDType::kBool) return err.Tensor(spec.name, "a bool tensor cannot be quantized");
  spec.quantization = q == "uint8" ? Quantization::kUint8 : Quantization::kUint16;
  for (const char* key : {"scale", "min"}) {
    if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>())) {
      return err.Tensor(spec.name, absl::StrCat("quantization '", key, "' is missing or not a finite number"));
    }
  }
  spec.scale = j["scale"].get<double>();
  spec.min = j["min"].get<double>();
  return absl::OkStatus();
}

absl::StatusOr<WeightSpec> ParseWeightSpec(const json& j, size_t index, const ErrorContext& err) {
  if (!j.is_object() || !j.contains("name") || !j["name"].is_string() || j["name"].get_ref<const std::string&>().empty()) {
    return err.Invalid(absl::StrCat("weights entry ", index, " has no non-empty string 'name'"));
  }
  WeightSpec spec;
  spec.name = j["name"].get<std::string>();
  if (!j.contains("shape")) return err.Tensor(spec.name, "no 'shape'");
  ASSIGN_OR_RETURN(spec.shape, ParseShape(j["shape"], spec.name, err));
  ASSIGN_OR_RETURN(spec.count, ValueCount(spec.shape, spec.name, err));
  if (!j.contains("dtype")) return err.Tensor(spec.name, "no 'dtype'");
  ASSIGN_OR_RETURN(spec.dtype, ParseDType(j["dtype"], spec.name, err));
  if (j.contains("quantization")) RETURN_IF_ERROR(ParseQuantization(j["quantization"], spec, err));
  return spec;
}

absl::Status CheckShardPath(const std::string& path, const ErrorContext& err) {
  const bool escapes = path.empty() || path.front() == '/' || path.find('\0') != std::string::npos ||
                       [&] {
                         for (const absl::string_view part : absl::StrSplit(path, '/')) {
                           if (part == "..") return true;
                         }
                         return false;
                       }();
  if (escapes) return err.Invalid(absl::StrCat("shard path '", path, "' is not a relative name inside the folder"));
  return absl::OkStatus();
}

absl::StatusOr<WeightGroup> ParseGroup(const json& j, size_t index, std::set<std::string>& names, const ErrorContext& err) {
  const std::string where = absl::StrCat("group ", index);
  if (!j.is_object()) return err.Invalid(absl::StrCat(where, " is not an object"));
  if (!j.contains("paths") || !j["paths"].is_array() || j["paths"].empty()) {
    return err.Invalid(absl::StrCat(where, " has no non-empty 'paths' list"));
  }
  if (!j.contains("weights") || !j["weights"].is_array()) return err.Invalid(absl::StrCat(where, " has no 'weights' list"));
  WeightGroup group;
  for (const json& p : j["paths"]) {
    if (!p.is_string()) return err.Invalid(absl::StrCat(where, ": 'paths' holds a non-string ", p.dump()));
    RETURN_IF_ERROR(CheckShardPath(p.get<std::string>(), err));
    group.paths.push_back(p.get<std::string>());
  }
  for (const json& w : j["weights"]) {
    ASSIGN_OR_RETURN(WeightSpec spec, ParseWeightSpec(w, group.weights.size(), err));
    if (!names.insert(spec.name).second) return err.Tensor(spec.name, "appears twice in the manifest");
    group.weights.push_back(std::move(spec));
  }
  return group;
}

absl::StatusOr<std::vector<WeightGroup>> ParseManifest(std::string_view text, const ErrorContext& err) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return err.Invalid("the manifest is not valid JSON");
  if (!j.is_array()) return err.Invalid("the manifest is not a JSON list of weight groups");
  std::vector<WeightGroup> groups;
  std::set<std::string> names;
  for (const json& g : j) {
    ASSIGN_OR_RETURN(WeightGroup group, ParseGroup(g, groups.size(), names, err));
    groups.push_back(std::move(group));
  }
  return groups;
}

int64_t BytesPerValue(const WeightSpec& spec) {
  switch (spec.quantization) {
    case Quantization::kUint8: return 1;
    case Quantization::kUint16:
    case Quantization::kFloat16: return 2;
    case Quantization::kNone: return spec.dtype == TfjsDType::kBool ? 1 : 4;
  }
  return 4;
}

// The code q at index i of a uint8 / uint16 / float16 array.
uint32_t Code(const uint8_t* bytes, int64_t i, int64_t width) {
  if (width == 1) return bytes[i];
  uint16_t v;
  std::memcpy(&v, bytes + 2 * i, 2);
  return v;
}

// q·scale + min in double, as JavaScript evaluates it (no fused multiply-add: this file is
// compiled with -ffp-contract=off).
double Dequantized(const WeightSpec& spec, const uint8_t* bytes, int64_t i) {
  return Code(bytes, i, BytesPerValue(spec)) * spec.scale + spec.min;
}

float DecodeFloat(const WeightSpec& spec, const uint8_t* bytes, int64_t i) {
  switch (spec.quantization) {
    case Quantization::kNone: {
      float v;
      std::memcpy(&v, bytes + 4 * i, 4);
      return v;
    }
    case Quantization::kFloat16:
      return static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(static_cast<uint16_t>(Code(bytes, i, 2))));
    case Quantization::kUint8:
    case Quantization::kUint16: break;
  }
  return static_cast<float>(Dequantized(spec, bytes, i));  // Float32Array rounds to nearest
}

// An int32 or bool value; nullopt when a dequantized value is not finite.
std::optional<int32_t> DecodeInt(const WeightSpec& spec, const uint8_t* bytes, int64_t i) {
  if (spec.quantization == Quantization::kNone) {
    if (spec.dtype == TfjsDType::kBool) return bytes[i] != 0;
    int32_t v;
    std::memcpy(&v, bytes + 4 * i, 4);
    return v;
  }
  // Math.round(q·scale + min) stored into an Int32Array: modulo 2³², as JavaScript converts.
  const double rounded = std::floor(Dequantized(spec, bytes, i) + 0.5);
  if (!std::isfinite(rounded)) return std::nullopt;
  return static_cast<int32_t>(static_cast<uint32_t>(static_cast<int64_t>(std::fmod(rounded, 4294967296.0))));
}

absl::StatusOr<TfjsTensor> DecodeTensor(const WeightSpec& spec, const uint8_t* bytes, const ErrorContext& err) {
  TfjsTensor t{spec.dtype, spec.shape, {}, {}};
  if (spec.dtype == TfjsDType::kFloat32) {
    t.floats.resize(spec.count);
    for (int64_t i = 0; i < spec.count; ++i) {
      t.floats[i] = DecodeFloat(spec, bytes, i);
      if (!std::isfinite(t.floats[i])) return err.Tensor(spec.name, absl::StrCat("value ", i, " is not finite"));
    }
  } else {
    t.ints.resize(spec.count);
    for (int64_t i = 0; i < spec.count; ++i) {
      const std::optional<int32_t> v = DecodeInt(spec, bytes, i);
      if (!v) return err.Tensor(spec.name, absl::StrCat("value ", i, " is not finite"));
      t.ints[i] = *v;
    }
  }
  return t;
}

absl::StatusOr<std::string> ReadGroupBytes(const WeightGroup& group, const TfjsShardReader& read_shard) {
  std::string bytes;
  for (const std::string& path : group.paths) {
    ASSIGN_OR_RETURN(std::string shard, read_shard(path));
    bytes += shard;
  }
  return bytes;
}

}  // namespace

absl::StatusOr<const std::vector<float>*> TfjsWeights::Floats(std::string_view name,
                                                               const std::vector<int64_t>& shape) const {
  const auto it = tensors_.find(std::string(name));
  if (it == tensors_.end()) {
    return absl::NotFoundError(absl::StrCat("tfjs weights '", source_, "': no tensor '", std::string(name), "'"));
  }
  const TfjsTensor& t = it->second;
  if (t.dtype != TfjsDType::kFloat32 || t.shape != shape) {
    return absl::InvalidArgumentError(absl::StrCat("tfjs weights '", source_, "': tensor '", std::string(name), "' is ",
                                                   DTypeName(t.dtype), " ", ShapeString(t.shape), ", expected float32 ",
                                                   ShapeString(shape)));
  }
  return &t.floats;
}

absl::StatusOr<TfjsWeights> ParseTfjsWeights(std::string_view source, std::string_view manifest_json,
                                             const TfjsShardReader& read_shard) {
  const ErrorContext err{std::string(source)};
  ASSIGN_OR_RETURN(const std::vector<WeightGroup> groups, ParseManifest(manifest_json, err));
  TfjsWeights weights;
  weights.source_ = std::string(source);
  for (const WeightGroup& group : groups) {
    ASSIGN_OR_RETURN(const std::string bytes, ReadGroupBytes(group, read_shard));
    size_t offset = 0;
    for (const WeightSpec& spec : group.weights) {
      const size_t needed = static_cast<size_t>(spec.count * BytesPerValue(spec));
      if (bytes.size() - offset < needed) {
        return err.Tensor(spec.name, absl::StrCat("the shards ", absl::StrJoin(group.paths, " + "), " hold ",
                                                  bytes.size() - offset, " bytes of the ", needed, " needed"));
      }
      ASSIGN_OR_RETURN(TfjsTensor t, DecodeTensor(spec, reinterpret_cast<const uint8_t*>(bytes.data()) + offset, err));
      weights.tensors_.emplace(spec.name, std::move(t));
      offset += needed;
    }
    if (offset != bytes.size()) {
      return err.Invalid(absl::StrCat("the shards ", absl::StrJoin(group.paths, " + "), " hold ", bytes.size(),
                                      " bytes, the manifest's weights need ", offset));
    }
  }
  return weights;
}

absl::StatusOr<TfjsWeights> LoadTfjsWeights(const std::string& dir, std::string_view model) {
  const std::filesystem::path folder(dir);
  const std::string manifest_path = (folder / (std::string(model) + "-weights_manifest.json")).string();
  ASSIGN_OR_RETURN(const std::string manifest, ReadFileBytes(manifest_path, "tfjs weights"));
  return ParseTfjsWeights(manifest_path, manifest, [&](const std::string& path) -> absl::StatusOr<std::string> {
    const std::string shard = (folder / path).string();
    absl::StatusOr<std::string> bytes = ReadFileBytes(shard, "tfjs weights");
    if (!bytes.ok()) {
      return absl::Status(bytes.status().code(),
                          absl::StrCat(bytes.status().message(), " (a shard of '", manifest_path, "')"));
    }
    return bytes;
  });
}

}  // namespace gaia
