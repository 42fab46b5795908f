// File: safetensors.h
//
// The safetensors weight format (huggingface/safetensors README), read by an own parser:
//
//   [u64 little-endian N][N bytes of UTF-8 JSON header][byte buffer]
//   header = {"name": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, ...,
//             "__metadata__": {"key": "value", ...}}          (optional, str → str)
//
// Offsets are relative to the byte buffer (file offset 8 + N), `end` exclusive; data is C-order,
// little-endian. Every field is validated as the reference reader does, and more: the header
// is at most 100,000,000 bytes and must be a JSON object; keys are unique; each entry has exactly
// dtype/shape/data_offsets; dtypes are the known ones; shapes are non-negative integers whose
// product (overflow-checked) × item size equals end − begin; the offsets, sorted, tile the
// buffer from 0 with no gap or overlap, and the file ends exactly at the buffer end. Malformed
// input gives INVALID_ARGUMENT naming the tensor and field ("safetensors: tensor 'w':
// data_offsets [0, 12) hold 12 bytes, shape [2, 2] F32 needs 16"); the parser never reads
// outside `bytes`.
//
//   ASSIGN_OR_RETURN(Safetensors st, LoadSafetensors("model.safetensors"));
//   ASSIGN_OR_RETURN(std::vector<float> w, st.ReadFloats("mapping.fc0.weight", {512, 1024}));
//   std::string v = st.metadata().at("img_resolution");
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace gaia {

enum class SafetensorsDType { kBool, kU8, kI8, kI16, kU16, kF16, kBF16, kI32, kU32, kF32, kF64, kI64, kU64 };

std::string_view DTypeName(SafetensorsDType dtype);
int DTypeSize(SafetensorsDType dtype);

struct SafetensorsTensor {
  SafetensorsDType dtype = SafetensorsDType::kF32;
  std::vector<int64_t> shape;
  size_t begin = 0;  // byte offset into the data buffer
  size_t end = 0;
  int64_t numel() const;
};

class Safetensors {
 public:
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  const std::map<std::string, SafetensorsTensor>& tensors() const { return tensors_; }
  bool Has(std::string_view name) const { return tensors_.find(std::string(name)) != tensors_.end(); }

  // NOT_FOUND "safetensors: no tensor 'name'" when absent.
  absl::StatusOr<const SafetensorsTensor*> Get(std::string_view name) const;
  // The raw bytes of a tensor (lives as long as this object).
  std::span<const uint8_t> Bytes(const SafetensorsTensor& t) const;

  // F32, F16 or BF16 converted to float. expected_shape entries of -1 match any extent; the rank
  // must equal expected_shape.size(). INVALID_ARGUMENT "tensor 'name': expected shape [512, 1024]
  // float, got [512, 1000] F32"; also for a non-finite value (naming its flat index).
  absl::StatusOr<std::vector<float>> ReadFloats(std::string_view name, const std::vector<int64_t>& expected_shape) const;

  // A metadata value parsed as an integer / float; `fallback` when absent; INVALID_ARGUMENT when
  // present but not a number in [lo, hi].
  absl::StatusOr<int64_t> MetadataInt(std::string_view key, int64_t fallback, int64_t lo, int64_t hi) const;
  absl::StatusOr<double> MetadataDouble(std::string_view key, double fallback) const;
  std::string MetadataString(std::string_view key, std::string_view fallback) const;

 private:
  friend absl::StatusOr<Safetensors> ParseSafetensors(std::span<const uint8_t> bytes);
  std::shared_ptr<const std::vector<uint8_t>> file_;
  size_t data_start_ = 0;
  std::map<std::string, std::string> metadata_;
  std::map<std::string, SafetensorsTensor> tensors_;
};

// Parses (and copies) a whole safetensors file held in memory.
absl::StatusOr<Safetensors> ParseSafetensors(std::span<const uint8_t> bytes);
// Reads and parses a file; errors name the path.
absl::StatusOr<Safetensors> LoadSafetensors(const std::string& path);

// Serializes F32 tensors (sorted by name, header space-padded to a multiple of 8), the layout of
// the reference writer; used by tests and tools. Shapes must match the value counts.
std::string SerializeSafetensors(const std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>>& tensors,
                                 const std::map<std::string, std::string>& metadata);

}  // namespace gaia
