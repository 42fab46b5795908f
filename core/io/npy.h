// File: npy.h
//
// NumPy's .npy array format (format versions 1.0, 2.0 and 3.0), written from the published
// specification: the magic "\x93NUMPY", a major/minor version byte pair, a little-endian header
// length (u16 for 1.0, u32 for 2.0/3.0), then a Python dict literal
// {'descr': '<f4', 'fortran_order': False, 'shape': (5023, 3), } padded with spaces and ended
// by '\n', then the raw C-order data. Only little-endian numeric, bool and unicode ('<U<n>')
// dtypes are supported; object arrays (pickles), structured dtypes, big-endian data and Fortran
// order are rejected with INVALID_ARGUMENT. The parser never reads outside `bytes` and checks the
// element count (product of the shape, overflow-checked) against the data length exactly.
//
//   ASSIGN_OR_RETURN(NpyArray a, ParseNpy(bytes));
//   if (a.dtype == NpyDType::kFloat32) { ... a.data ... }
//   const float xyz[6] = {0, 0, 0, 1, 0, 0};
//   std::string file = SerializeNpy(MakeNpy({2, 3}, xyz));   // == np.save() of a (2, 3) <f4
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace gaia {

enum class NpyDType {
  kFloat32,
  kFloat64,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kBool,
  kUnicode,
};

struct NpyArray {
  NpyDType dtype = NpyDType::kFloat32;
  int item_size = 4;                 // bytes per element (kUnicode: 4 * characters)
  std::vector<int64_t> shape;        // empty for a 0-d scalar
  std::vector<uint8_t> data;         // C order, little-endian
  // Product of `shape` (1 for a 0-d scalar).
  int64_t num_elements() const;
};

// Parses a complete .npy file. INVALID_ARGUMENT for anything malformed or unsupported; the
// message says which part (magic, version, header, 'descr', 'shape', data length) and why.
absl::StatusOr<NpyArray> ParseNpy(std::string_view bytes);

// Writes format version 1.0 (2.0 only if the header would not fit a u16), with the header padded
// so that the data starts at a multiple of 64 bytes, as numpy does. `array` must be consistent
// (data.size() == num_elements() * item_size).
std::string SerializeNpy(const NpyArray& array);

// Copies num_elements(shape) values from `data` (C order) into a new array of the matching dtype.
NpyArray MakeNpy(std::vector<int64_t> shape, const float* data);
NpyArray MakeNpy(std::vector<int64_t> shape, const double* data);
NpyArray MakeNpy(std::vector<int64_t> shape, const int32_t* data);
NpyArray MakeNpy(std::vector<int64_t> shape, const int64_t* data);

// "(5023, 3, 36)"; "(5,)" for 1-d (Python's tuple syntax); "()" for scalars. Negative entries
// (the "any extent" wildcard of Npz's typed reads) print as "*".
std::string ShapeToString(const std::vector<int64_t>& shape);

// "float32", "int64", "bool", ... ; kUnicode with its length, e.g. "<U7".
std::string NpyTypeName(NpyDType dtype, int item_size);

// The numpy descr string for a dtype, e.g. "<f4", "|u1", "<U7".
std::string NpyDescr(NpyDType dtype, int item_size);

// Bytes per element of a fixed-size dtype; for kUnicode, 4 (one UTF-32 character).
int NpyDTypeSize(NpyDType dtype);

}  // namespace gaia
