#include "core/io/safetensors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/numbers.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace gaia {
namespace {

using nlohmann::json;

constexpr uint64_t kMaxHeaderBytes = 100'000'000;
constexpr int kMaxRank = 16;

struct DTypeInfo {
  std::string_view name;
  SafetensorsDType dtype;
  int size;
};
constexpr DTypeInfo kDTypes[] = {
    {"BOOL", SafetensorsDType::kBool, 1}, {"U8", SafetensorsDType::kU8, 1},     {"I8", SafetensorsDType::kI8, 1},
    {"I16", SafetensorsDType::kI16, 2},   {"U16", SafetensorsDType::kU16, 2},   {"F16", SafetensorsDType::kF16, 2},
    {"BF16", SafetensorsDType::kBF16, 2}, {"I32", SafetensorsDType::kI32, 4},   {"U32", SafetensorsDType::kU32, 4},
    {"F32", SafetensorsDType::kF32, 4},   {"F64", SafetensorsDType::kF64, 8},   {"I64", SafetensorsDType::kI64, 8},
    {"U64", SafetensorsDType::kU64, 8},
};

absl::Status Invalid(const std::string& what) { return absl::InvalidArgumentError(absl::StrCat("safetensors: ", what)); }

std::string ShapeString(const std::vector<int64_t>& shape) { return absl::StrCat("[", absl::StrJoin(shape, ", "), "]"); }

// IEEE binary16 → binary32, exactly (subnormals, inf, NaN included).
float HalfToFloat(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h >> 15) << 31;
  const int exponent = (h >> 10) & 0x1f;
  const uint32_t mantissa = h & 0x3ff;
  float magnitude;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);
  } else if (exponent == 31) {
    magnitude = mantissa == 0 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  } else {
    magnitude = std::ldexp(static_cast<float>(mantissa | 0x400), exponent - 25);
  }
  uint32_t bits;
  std::memcpy(&bits, &magnitude, 4);
  bits |= sign;
  float out;
  std::memcpy(&out, &bits, 4);
  return out;
}

// A non-negative JSON integer that fits size_t, or an error naming `what`.
absl::StatusOr<uint64_t> ReadUnsigned(const json& v, const std::string& what) {
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0)) {
    return Invalid(absl::StrCat(what, " must be a non-negative integer, got ", v.dump()));
  }
  return v.get<uint64_t>();
}

absl::StatusOr<SafetensorsTensor> ParseEntry(const std::string& name, const json& entry) {
  const std::string where = absl::StrCat("tensor '", name, "'");
  if (!entry.is_object()) return Invalid(absl::StrCat(where, ": entry must be an object"));
  for (const auto& [key, _] : entry.items()) {
    if (key != "dtype" && key != "shape" && key != "data_offsets") {
      return Invalid(absl::StrCat(where, ": unknown field '", key, "'"));
    }
  }
  if (!entry.contains("dtype") || !entry["dtype"].is_string()) return Invalid(absl::StrCat(where, ": missing string 'dtype'"));
  if (!entry.contains("shape") || !entry["shape"].is_array()) return Invalid(absl::StrCat(where, ": missing array 'shape'"));
  if (!entry.contains("data_offsets") || !entry["data_offsets"].is_array() || entry["data_offsets"].size() != 2) {
    return Invalid(absl::StrCat(where, ": 'data_offsets' must be [begin, end]"));
  }
  SafetensorsTensor t;
  const std::string dtype = entry["dtype"].get<std::string>();
  const auto it = std::find_if(std::begin(kDTypes), std::end(kDTypes), [&](const DTypeInfo& d) { return d.name == dtype; });
  if (it == std::end(kDTypes)) return Invalid(absl::StrCat(where, ": unsupported dtype '", dtype, "'"));
  t.dtype = it->dtype;
  if (entry["shape"].size() > kMaxRank) return Invalid(absl::StrCat(where, ": rank ", entry["shape"].size(), " > ", kMaxRank));
  uint64_t numel = 1;
  bool overflow = false;
  for (const json& d : entry["shape"]) {
    ASSIGN_OR_RETURN(uint64_t extent, ReadUnsigned(d, where + ": shape entry"));
    if (extent > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) overflow = true;
    if (extent != 0 && numel > std::numeric_limits<uint64_t>::max() / extent) overflow = true;
    numel *= extent;
    t.shape.push_back(static_cast<int64_t>(extent));
  }
  ASSIGN_OR_RETURN(uint64_t begin, ReadUnsigned(entry["data_offsets"][0], where + ": data_offsets begin"));
  ASSIGN_OR_RETURN(uint64_t end, ReadUnsigned(entry["data_offsets"][1], where + ": data_offsets end"));
  if (end < begin) return Invalid(absl::StrCat(where, ": data_offsets end ", end, " < begin ", begin));
  if (overflow || numel > std::numeric_limits<uint64_t>::max() / it->size || numel * it->size != end - begin) {
    return Invalid(absl::StrCat(where, ": data_offsets [", begin, ", ", end, ") hold ", end - begin, " bytes, shape ",
                                ShapeString(t.shape), " ", dtype, " needs ", overflow ? "more" : absl::StrCat(numel * it->size)));
  }
  t.begin = begin;
  t.end = end;
  return t;
}

// The header JSON with duplicate keys and nesting deeper than 3 detected (nlohmann keeps the
// last duplicate silently).
absl::StatusOr<json> ParseHeaderJson(const uint8_t* begin, const uint8_t* end) {
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  bool too_deep = false;
  json::parser_callback_t callback = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
      if (depth > 2) too_deep = true;
    } else if (event == json::parse_event_t::array_start) {
      if (depth > 2) too_deep = true;
    } else if (event == json::parse_event_t::object_end) {
      if (!keys.empty()) keys.pop_back();
    } else if (event == json::parse_event_t::key && !keys.empty() && parsed.is_string()) {
      if (!keys.back().insert(parsed.get<std::string>()).second && duplicate.empty()) duplicate = parsed.get<std::string>();
    }
    return !too_deep;
  };
  json header = json::parse(begin, end, callback, /*allow_exceptions=*/false);
  if (header.is_discarded()) return Invalid("header is not valid JSON");
  if (too_deep) return Invalid("header nests deeper than {name: {field: [..]}}");
  if (!duplicate.empty()) return Invalid(absl::StrCat("duplicate key '", duplicate, "' in the header"));
  if (!header.is_object()) return Invalid("header must be a JSON object");
  return header;
}

}  // namespace

std::string_view DTypeName(SafetensorsDType dtype) {
  for (const DTypeInfo& d : kDTypes) {
    if (d.dtype == dtype) return d.name;
  }
  return "?";
}

int DTypeSize(SafetensorsDType dtype) {
  for (const DTypeInfo& d : kDTypes) {
    if (d.dtype == dtype) return d.size;
  }
  return 0;
}

int64_t SafetensorsTensor::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

absl::StatusOr<Safetensors> ParseSafetensors(std::span<const uint8_t> bytes) {
  if (bytes.size() < 8) return Invalid(absl::StrCat("file of ", bytes.size(), " bytes is shorter than the 8-byte header length"));
  uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | bytes[i];
  if (header_len > kMaxHeaderBytes) return Invalid(absl::StrCat("header length ", header_len, " > ", kMaxHeaderBytes));
  if (header_len > bytes.size() - 8) {
    return Invalid(absl::StrCat("header length ", header_len, " runs past the end of the ", bytes.size(), "-byte file"));
  }
  ASSIGN_OR_RETURN(json header, ParseHeaderJson(bytes.data() + 8, bytes.data() + 8 + header_len));
  Safetensors st;
  st.data_start_ = 8 + header_len;
  const size_t buffer_size = bytes.size() - st.data_start_;
  std::vector<std::pair<size_t, size_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) return Invalid("__metadata__ must be an object of strings");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) return Invalid(absl::StrCat("__metadata__ '", std::string(key), "' must be a string, got ", value.dump()));
        st.metadata_[key] = value.get<std::string>();
      }
      continue;
    }
    ASSIGN_OR_RETURN(SafetensorsTensor t, ParseEntry(name, entry));
    ranges.emplace_back(t.begin, t.end);
    st.tensors_[name] = std::move(t);
  }
  std::sort(ranges.begin(), ranges.end());
  size_t expected = 0;
  for (const auto& [begin, end] : ranges) {
    if (begin != expected) {
      return Invalid(absl::StrCat("data_offsets leave a gap or overlap at byte ", std::min(begin, expected), " of the buffer"));
    }
    expected = end;
  }
  if (expected != buffer_size) {
    return Invalid(absl::StrCat("tensors cover ", expected, " bytes but the buffer after the header holds ", buffer_size));
  }
  st.file_ = std::make_shared<const std::vector<uint8_t>>(bytes.begin(), bytes.end());
  return st;
}

absl::StatusOr<Safetensors> LoadSafetensors(const std::string& path) {
  auto bytes = ReadFileBytes(path, "safetensors");
  if (!bytes.ok()) return bytes.status();
  auto st = ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size()});
  if (!st.ok()) return WithPath(st.status(), path);
  return st;
}

absl::StatusOr<const SafetensorsTensor*> Safetensors::Get(std::string_view name) const {
  const auto it = tensors_.find(std::string(name));
  if (it == tensors_.end()) return absl::NotFoundError(absl::StrCat("safetensors: no tensor '", std::string(name), "'"));
  return &it->second;
}

std::span<const uint8_t> Safetensors::Bytes(const SafetensorsTensor& t) const {
  return {file_->data() + data_start_ + t.begin, t.end - t.begin};
}

absl::StatusOr<std::vector<float>> Safetensors::ReadFloats(std::string_view name,
                                                           const std::vector<int64_t>& expected_shape) const {
  ASSIGN_OR_RETURN(const SafetensorsTensor* t, Get(name));
  bool match = t->shape.size() == expected_shape.size();
  for (size_t i = 0; match && i < expected_shape.size(); ++i) {
    match = expected_shape[i] < 0 || expected_shape[i] == t->shape[i];
  }
  const bool is_float = t->dtype == SafetensorsDType::kF32 || t->dtype == SafetensorsDType::kF16 ||
                        t->dtype == SafetensorsDType::kBF16;
  if (!match || !is_float) {
    return Invalid(absl::StrCat("tensor '", std::string(name), "': expected shape ", ShapeString(expected_shape),
                                " F32/F16/BF16, got ", ShapeString(t->shape), " ", std::string(DTypeName(t->dtype))));
  }
  const std::span<const uint8_t> raw = Bytes(*t);
  const size_t n = static_cast<size_t>(t->numel());
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) {
    if (t->dtype == SafetensorsDType::kF32) {
      std::memcpy(&out[i], raw.data() + 4 * i, 4);
    } else {
      const uint16_t h = static_cast<uint16_t>(raw[2 * i] | (raw[2 * i + 1] << 8));
      if (t->dtype == SafetensorsDType::kF16) {
        out[i] = HalfToFloat(h);
      } else {
        const uint32_t bits = static_cast<uint32_t>(h) << 16;
        std::memcpy(&out[i], &bits, 4);
      }
    }
    if (!std::isfinite(out[i])) return Invalid(absl::StrCat("tensor '", std::string(name), "': non-finite value at flat index ", i));
  }
  return out;
}

absl::StatusOr<int64_t> Safetensors::MetadataInt(std::string_view key, int64_t fallback, int64_t lo, int64_t hi) const {
  const auto it = metadata_.find(std::string(key));
  if (it == metadata_.end()) return fallback;
  int64_t v = 0;
  if (!absl::SimpleAtoi(it->second, &v) || v < lo || v > hi) {
    return Invalid(absl::StrCat("__metadata__ '", std::string(key), "' = '", it->second, "' must be an integer in [", lo, ", ", hi, "]"));
  }
  return v;
}

absl::StatusOr<double> Safetensors::MetadataDouble(std::string_view key, double fallback) const {
  const auto it = metadata_.find(std::string(key));
  if (it == metadata_.end()) return fallback;
  double v = 0;
  if (!absl::SimpleAtod(it->second, &v) || !std::isfinite(v)) {
    return Invalid(absl::StrCat("__metadata__ '", std::string(key), "' = '", it->second, "' must be a finite number"));
  }
  return v;
}

std::string Safetensors::MetadataString(std::string_view key, std::string_view fallback) const {
  const auto it = metadata_.find(std::string(key));
  return it == metadata_.end() ? std::string(fallback) : it->second;
}

std::string SerializeSafetensors(const std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>>& tensors,
                                 const std::map<std::string, std::string>& metadata) {
  json header = json::object();
  if (!metadata.empty()) header["__metadata__"] = metadata;
  size_t offset = 0;
  for (const auto& [name, t] : tensors) {
    const size_t bytes = t.second.size() * 4;
    header[name] = {{"dtype", "F32"}, {"shape", t.first}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string h = header.dump();
  h.append((8 - h.size() % 8) % 8, ' ');
  std::string out(8, '\0');
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((static_cast<uint64_t>(h.size()) >> (8 * i)) & 0xff);
  out += h;
  for (const auto& [name, t] : tensors) out.append(reinterpret_cast<const char*>(t.second.data()), t.second.size() * 4);
  return out;
}

}  // namespace gaia
