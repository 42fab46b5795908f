// File: npz.h
//
// NumPy's .npz archives: a ZIP file (read and written with libzip) whose members are "<key>.npy"
// files (see npy.h). Reads handle STORED and DEFLATE members and the ZIP64 headers numpy writes
// (np.savez always opens members with force_zip64=True). Declared member sizes are bounded
// (at most 4 GiB per member, stored members no larger than their compressed bytes, deflated ones
// no more than deflate's maximum ratio, compressed sizes adding up to at most the archive) so a
// malformed archive cannot make the reader allocate absurd amounts of memory, and every member
// must decompress to exactly its declared size with a matching CRC.
//
//   ASSIGN_OR_RETURN(Npz npz, ReadNpz("flame.npz"));
//   std::vector<int64_t> shape;
//   ASSIGN_OR_RETURN(std::vector<float> v, npz.ReadFloats("v_template", {-1, 3}, &shape));
//   ASSIGN_OR_RETURN(double n_shape, npz.ReadScalar("n_shape"));
//   npz.Set("v_template", MakeNpy(shape, v.data()));
//   RETURN_IF_ERROR(WriteNpz("copy.npz", npz, /*compress=*/true));
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/io/npy.h"

namespace gaia {

class Npz {
 public:
  bool Has(std::string_view key) const;
  // NOT_FOUND "npz: missing key 'posedirs'" when absent. The pointer lives as long as the Npz
  // (and until the key is Set again).
  absl::StatusOr<const NpyArray*> Get(std::string_view key) const;
  std::vector<std::string> Keys() const;  // sorted
  void Set(std::string key, NpyArray array);
  size_t size() const { return arrays_.size(); }

  // Typed reads. expected_shape entries of -1 match any extent; the array's rank must equal
  // expected_shape.size(). `actual_shape`, if given, receives the array's shape on success.
  // ReadFloats/ReadDoubles accept <f4 and <f8 only; ReadInts accepts any integer dtype (uint64
  // values must fit int64), not floats or bools. Errors: NOT_FOUND for a missing key;
  // INVALID_ARGUMENT like "posedirs: expected shape (5023, 3, 36) float32/float64, got
  // (5023, 3, 35) float64", or naming the flat index of the first non-finite element.
  absl::StatusOr<std::vector<float>> ReadFloats(std::string_view key,
                                                const std::vector<int64_t>& expected_shape,
                                                std::vector<int64_t>* actual_shape = nullptr) const;
  absl::StatusOr<std::vector<double>> ReadDoubles(
      std::string_view key, const std::vector<int64_t>& expected_shape,
      std::vector<int64_t>* actual_shape = nullptr) const;
  absl::StatusOr<std::vector<int64_t>> ReadInts(std::string_view key,
                                                const std::vector<int64_t>& expected_shape,
                                                std::vector<int64_t>* actual_shape = nullptr) const;
  // A 0-d or 1-element array of any numeric dtype (floats, integers, bool); must be finite.
  absl::StatusOr<double> ReadScalar(std::string_view key) const;

 private:
  template <typename T>
  absl::StatusOr<std::vector<T>> ReadFloatingAs(std::string_view key,
                                                const std::vector<int64_t>& expected_shape,
                                                std::vector<int64_t>* actual_shape) const;
  std::map<std::string, NpyArray, std::less<>> arrays_;
};

// Reads an .npz file. NOT_FOUND if the file does not exist; INVALID_ARGUMENT for malformed
// content (the message starts with the path).
absl::StatusOr<Npz> ReadNpz(const std::string& path);

// Parses an .npz held in memory.
absl::StatusOr<Npz> ParseNpz(std::string_view bytes);

// Builds the .npz archive bytes: one member "<key>.npy" per array, in key order, STORED or
// (compress) DEFLATE. INVALID_ARGUMENT for an empty key or an inconsistent array.
absl::StatusOr<std::string> SerializeNpz(const Npz& npz, bool compress = false);

// The ZIP writer under SerializeNpz: an archive of (member name, raw bytes) pairs, in order, all
// STORED or all DEFLATE, with fixed timestamps (byte-reproducible). Useful to package
// pre-serialized .npy files, including malformed ones in tests.
absl::StatusOr<std::string> SerializeZip(
    const std::vector<std::pair<std::string, std::string>>& members, bool compress = false);

// SerializeNpz, written with WriteFileAtomically (file_bytes.h), so a crash never leaves a
// half-written file under `path`. NOT_FOUND if the directory does not exist.
absl::Status WriteNpz(const std::string& path, const Npz& npz, bool compress = false);

}  // namespace gaia
