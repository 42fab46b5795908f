// File: npz.cc
//
// .npz reading and writing (see npz.h) over libzip's in-memory sources: ParseNpz opens the bytes
// with zip_source_buffer_create + zip_open_from_source, checks each member's declared sizes before
// allocating, and reads it with zip_fread; SerializeNpz builds the archive into a buffer source.

#include "core/io/npz.h"

#include <zip.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

// Largest uncompressed member accepted.
constexpr uint64_t kMaxMemberBytes = uint64_t{4} << 30;
// Deflate cannot expand by more than ~1032:1; allow that plus a little slack.
constexpr uint64_t kMaxDeflateRatio = 1032;
constexpr uint64_t kDeflateSlack = 1024;
// An empty ZIP archive: just the end-of-central-directory record.
constexpr std::string_view kEmptyZip(
    "PK\x05\x06\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 22);
// Fixed member timestamp (1980-01-01, the DOS epoch) so archives are byte-reproducible.
constexpr time_t kMemberMtime = 315532800;

absl::Status WithPrefix(absl::string_view prefix, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, status.message()));
}

struct ZipDiscarder {
  void operator()(zip_t* za) const { zip_discard(za); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};

std::string ZipErrorString(zip_error_t* error) {
  std::string message = zip_error_strerror(error);
  zip_error_fini(error);
  return message;
}

// Reads member `index` (already size-checked) into a string of exactly `size` bytes.
absl::StatusOr<std::string> ReadMember(zip_t* za, zip_uint64_t index, uint64_t size,
                                       const std::string& name) {
  std::unique_ptr<zip_file_t, ZipFileCloser> file(zip_fopen_index(za, index, 0));
  if (file == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("npz: cannot open member '", name, "': ", zip_strerror(za)));
  }
  std::string buffer(size, '\0');
  uint64_t done = 0;
  while (done < size) {
    const zip_int64_t n = zip_fread(file.get(), buffer.data() + done, size - done);
    if (n < 0) {
      return absl::InvalidArgumentError(absl::StrCat("npz: cannot read member '", name,
                                                     "': ", zip_file_strerror(file.get())));
    }
    if (n == 0) break;
    done += static_cast<uint64_t>(n);
  }
  if (done != size) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "npz: member '%s' has %d bytes but declares %d", name, done, size));
  }
  // Reading past the end makes libzip verify the CRC and proves there is no extra data.
  char extra;
  const zip_int64_t n = zip_fread(file.get(), &extra, 1);
  if (n < 0) {
    return absl::InvalidArgumentError(absl::StrCat("npz: cannot read member '", name,
                                                   "': ", zip_file_strerror(file.get())));
  }
  if (n > 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("npz: member '%s' is longer than its declared %d bytes", name, size));
  }
  if (const int err = zip_fclose(file.release()); err != 0) {
    zip_error_t error;
    zip_error_init_with_code(&error, err);
    return absl::InvalidArgumentError(
        absl::StrCat("npz: cannot read member '", name, "': ", ZipErrorString(&error)));
  }
  return buffer;
}

// Checks that the stored array's bytes agree with its shape and dtype, so the typed reads below
// can index data directly. Arrays from ParseNpy always pass; Set() accepts anything.
absl::Status CheckConsistent(std::string_view key, const NpyArray& a) {
  const int64_t n = a.num_elements();
  const bool size_ok = a.dtype == NpyDType::kUnicode
                           ? a.item_size > 0 && a.item_size % 4 == 0
                           : a.item_size == NpyDTypeSize(a.dtype);
  int64_t bytes = 0;
  if (n < 0 || !size_ok || __builtin_mul_overflow(n, int64_t{a.item_size}, &bytes) ||
      static_cast<uint64_t>(bytes) != a.data.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: inconsistent array: %d data bytes for shape %s of %s", key, a.data.size(),
        ShapeToString(a.shape), NpyTypeName(a.dtype, a.item_size)));
  }
  return absl::OkStatus();
}

bool ShapeMatches(const std::vector<int64_t>& actual, const std::vector<int64_t>& expected) {
  if (actual.size() != expected.size()) return false;
  for (size_t i = 0; i < actual.size(); ++i) {
    if (expected[i] >= 0 && actual[i] != expected[i]) return false;
  }
  return true;
}

absl::Status Mismatch(std::string_view key, const std::vector<int64_t>& expected,
                      std::string_view expected_type, const NpyArray& a) {
  return absl::InvalidArgumentError(absl::StrFormat(
      "%s: expected shape %s %s, got %s %s", key, ShapeToString(expected), expected_type,
      ShapeToString(a.shape), NpyTypeName(a.dtype, a.item_size)));
}

bool IsFloat(NpyDType d) { return d == NpyDType::kFloat32 || d == NpyDType::kFloat64; }

bool IsInteger(NpyDType d) {
  switch (d) {
    case NpyDType::kInt8:
    case NpyDType::kUInt8:
    case NpyDType::kInt16:
    case NpyDType::kUInt16:
    case NpyDType::kInt32:
    case NpyDType::kUInt32:
    case NpyDType::kInt64:
    case NpyDType::kUInt64:
      return true;
    default:
      return false;
  }
}

template <typename T>
T LoadAt(const uint8_t* data, int64_t i) {
  T v;
  std::memcpy(&v, data + static_cast<size_t>(i) * sizeof(T), sizeof(T));
  return v;
}

template <typename Out, typename In>
std::vector<Out> ConvertAll(const NpyArray& a) {
  const int64_t n = a.num_elements();
  std::vector<Out> out(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) out[i] = static_cast<Out>(LoadAt<In>(a.data.data(), i));
  return out;
}

// Reads a float array as Out (float or double); checks finiteness in the source precision and,
// for f8 → f4, that the value fits.
template <typename Out>
absl::StatusOr<std::vector<Out>> ReadFloating(std::string_view key, const NpyArray& a) {
  if (a.dtype == NpyDType::kFloat32) {
    std::vector<Out> out = ConvertAll<Out, float>(a);
    for (size_t i = 0; i < out.size(); ++i) {
      if (!std::isfinite(out[i])) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s: non-finite value %g at flat index %d", key, out[i], i));
      }
    }
    return out;
  }
  const int64_t n = a.num_elements();
  std::vector<Out> out(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const double v = LoadAt<double>(a.data.data(), i);
    if (!std::isfinite(v)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: non-finite value %g at flat index %d", key, v, i));
    }
    out[i] = static_cast<Out>(v);
    if (!std::isfinite(out[i])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: value %g at flat index %d does not fit float32", key, v, i));
    }
  }
  return out;
}

}  // namespace

bool Npz::Has(std::string_view key) const { return arrays_.find(key) != arrays_.end(); }

absl::StatusOr<const NpyArray*> Npz::Get(std::string_view key) const {
  const auto it = arrays_.find(key);
  if (it == arrays_.end()) {
    return absl::NotFoundError(absl::StrFormat("npz: missing key '%s'", key));
  }
  return &it->second;
}

std::vector<std::string> Npz::Keys() const {
  std::vector<std::string> keys;
  keys.reserve(arrays_.size());
  for (const auto& [key, array] : arrays_) keys.push_back(key);
  return keys;
}

void Npz::Set(std::string key, NpyArray array) { arrays_[std::move(key)] = std::move(array); }

template <typename T>
absl::StatusOr<std::vector<T>> Npz::ReadFloatingAs(std::string_view key,
                                                   const std::vector<int64_t>& expected_shape,
                                                   std::vector<int64_t>* actual_shape) const {
  ASSIGN_OR_RETURN(const NpyArray* a, Get(key));
  if (!IsFloat(a->dtype) || !ShapeMatches(a->shape, expected_shape)) {
    return Mismatch(key, expected_shape, "float32/float64", *a);
  }
  RETURN_IF_ERROR(CheckConsistent(key, *a));
  ASSIGN_OR_RETURN(std::vector<T> out, ReadFloating<T>(key, *a));
  if (actual_shape != nullptr) *actual_shape = a->shape;
  return out;
}

absl::StatusOr<std::vector<float>> Npz::ReadFloats(std::string_view key,
                                                   const std::vector<int64_t>& expected_shape,
                                                   std::vector<int64_t>* actual_shape) const {
  return ReadFloatingAs<float>(key, expected_shape, actual_shape);
}

absl::StatusOr<std::vector<double>> Npz::ReadDoubles(std::string_view key,
                                                     const std::vector<int64_t>& expected_shape,
                                                     std::vector<int64_t>* actual_shape) const {
  return ReadFloatingAs<double>(key, expected_shape, actual_shape);
}

absl::StatusOr<std::vector<int64_t>> Npz::ReadInts(std::string_view key,
                                                   const std::vector<int64_t>& expected_shape,
                                                   std::vector<int64_t>* actual_shape) const {
  ASSIGN_OR_RETURN(const NpyArray* a, Get(key));
  if (!IsInteger(a->dtype) || !ShapeMatches(a->shape, expected_shape)) {
    return Mismatch(key, expected_shape, "integer", *a);
  }
  RETURN_IF_ERROR(CheckConsistent(key, *a));
  std::vector<int64_t> out;
  switch (a->dtype) {
    case NpyDType::kInt8: out = ConvertAll<int64_t, int8_t>(*a); break;
    case NpyDType::kUInt8: out = ConvertAll<int64_t, uint8_t>(*a); break;
    case NpyDType::kInt16: out = ConvertAll<int64_t, int16_t>(*a); break;
    case NpyDType::kUInt16: out = ConvertAll<int64_t, uint16_t>(*a); break;
    case NpyDType::kInt32: out = ConvertAll<int64_t, int32_t>(*a); break;
    case NpyDType::kUInt32: out = ConvertAll<int64_t, uint32_t>(*a); break;
    case NpyDType::kInt64: out = ConvertAll<int64_t, int64_t>(*a); break;
    case NpyDType::kUInt64: {
      const int64_t n = a->num_elements();
      out.resize(static_cast<size_t>(n));
      for (int64_t i = 0; i < n; ++i) {
        const uint64_t v = LoadAt<uint64_t>(a->data.data(), i);
        if (v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "%s: value %d at flat index %d does not fit int64", key, v, i));
        }
        out[i] = static_cast<int64_t>(v);
      }
      break;
    }
    default:
      return Mismatch(key, expected_shape, "integer", *a);
  }
  if (actual_shape != nullptr) *actual_shape = a->shape;
  return out;
}

absl::StatusOr<double> Npz::ReadScalar(std::string_view key) const {
  ASSIGN_OR_RETURN(const NpyArray* a, Get(key));
  if (a->dtype == NpyDType::kUnicode || a->num_elements() != 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: expected a numeric scalar (shape () or one element), got %s %s", key,
        ShapeToString(a->shape), NpyTypeName(a->dtype, a->item_size)));
  }
  RETURN_IF_ERROR(CheckConsistent(key, *a));
  const uint8_t* d = a->data.data();
  double v = 0;
  switch (a->dtype) {
    case NpyDType::kFloat32: v = LoadAt<float>(d, 0); break;
    case NpyDType::kFloat64: v = LoadAt<double>(d, 0); break;
    case NpyDType::kInt8: v = LoadAt<int8_t>(d, 0); break;
    case NpyDType::kUInt8: v = LoadAt<uint8_t>(d, 0); break;
    case NpyDType::kInt16: v = LoadAt<int16_t>(d, 0); break;
    case NpyDType::kUInt16: v = LoadAt<uint16_t>(d, 0); break;
    case NpyDType::kInt32: v = LoadAt<int32_t>(d, 0); break;
    case NpyDType::kUInt32: v = LoadAt<uint32_t>(d, 0); break;
    case NpyDType::kInt64: v = static_cast<double>(LoadAt<int64_t>(d, 0)); break;
    case NpyDType::kUInt64: v = static_cast<double>(LoadAt<uint64_t>(d, 0)); break;
    case NpyDType::kBool: v = LoadAt<uint8_t>(d, 0) != 0 ? 1.0 : 0.0; break;
    case NpyDType::kUnicode: break;
  }
  if (!std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: non-finite scalar %g", key, v));
  }
  return v;
}

absl::StatusOr<Npz> ParseNpz(std::string_view bytes) {
  if (bytes.empty()) return absl::InvalidArgumentError("npz: empty input (not a ZIP archive)");
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &error);
  if (source == nullptr) {
    return absl::InternalError(absl::StrCat("npz: libzip: ", ZipErrorString(&error)));
  }
  zip_t* raw = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  if (raw == nullptr) {
    zip_source_free(source);
    return absl::InvalidArgumentError(
        absl::StrCat("npz: not a valid ZIP archive: ", ZipErrorString(&error)));
  }
  zip_error_fini(&error);
  std::unique_ptr<zip_t, ZipDiscarder> za(raw);

  const zip_int64_t num_entries = zip_get_num_entries(za.get(), 0);
  if (num_entries < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("npz: cannot list members: ", zip_strerror(za.get())));
  }
  Npz npz;
  uint64_t total_compressed = 0;
  for (zip_int64_t i = 0; i < num_entries; ++i) {
    const zip_uint64_t index = static_cast<zip_uint64_t>(i);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(za.get(), index, 0, &st) != 0) {
      return absl::InvalidArgumentError(absl::StrFormat("npz: cannot stat member %d: %s", i,
                                                        zip_strerror(za.get())));
    }
    constexpr zip_uint64_t kNeeded = ZIP_STAT_NAME | ZIP_STAT_SIZE | ZIP_STAT_COMP_SIZE |
                                     ZIP_STAT_COMP_METHOD | ZIP_STAT_ENCRYPTION_METHOD;
    if ((st.valid & kNeeded) != kNeeded || st.name == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrFormat("npz: member %d has incomplete directory information", i));
    }
    const std::string raw_name = st.name;
    const std::string name = absl::CHexEscape(raw_name);  // for messages
    if (raw_name.size() <= 4 || !raw_name.ends_with(".npy")) {
      return absl::InvalidArgumentError(
          absl::StrCat("npz: member '", name, "' is not a '<key>.npy' file"));
    }
    std::string key = raw_name.substr(0, raw_name.size() - 4);
    if (npz.Has(key)) {
      return absl::InvalidArgumentError(absl::StrCat("npz: duplicate member '", name, "'"));
    }
    if (st.encryption_method != ZIP_EM_NONE) {
      return absl::InvalidArgumentError(
          absl::StrCat("npz: member '", name, "' is encrypted (not supported)"));
    }
    if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npz: member '%s' uses compression method %d (only STORED and DEFLATE are supported)",
          name, st.comp_method));
    }
    if (st.size > kMaxMemberBytes) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npz: member '%s' declares %d uncompressed bytes, over the limit of %d", name, st.size,
          kMaxMemberBytes));
    }
    if (st.comp_size > bytes.size() ||
        (total_compressed += st.comp_size) > bytes.size()) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npz: member '%s' declares %d compressed bytes; members add up to more than the "
          "%d-byte archive",
          name, st.comp_size, bytes.size()));
    }
    if (st.comp_method == ZIP_CM_STORE && st.size != st.comp_size) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npz: stored member '%s' declares %d uncompressed bytes but %d compressed bytes", name,
          st.size, st.comp_size));
    }
    if (st.comp_method == ZIP_CM_DEFLATE &&
        st.size > st.comp_size * kMaxDeflateRatio + kDeflateSlack) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npz: deflated member '%s' declares %d uncompressed bytes from %d compressed bytes, "
          "more than deflate's maximum ratio",
          name, st.size, st.comp_size));
    }
    ASSIGN_OR_RETURN(std::string member, ReadMember(za.get(), index, st.size, name));
    absl::StatusOr<NpyArray> array = ParseNpy(member);
    if (!array.ok()) {
      return WithPrefix(absl::StrCat("npz: member '", name, "': "), array.status());
    }
    npz.Set(std::move(key), *std::move(array));
  }
  return npz;
}

absl::StatusOr<Npz> ReadNpz(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path, "npz"));
  absl::StatusOr<Npz> npz = ParseNpz(bytes);
  if (!npz.ok()) return WithPrefix(absl::StrCat(path, ": "), npz.status());
  return npz;
}

absl::StatusOr<std::string> SerializeZip(
    const std::vector<std::pair<std::string, std::string>>& members, bool compress) {
  if (members.empty()) return std::string(kEmptyZip);
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* out = zip_source_buffer_create(nullptr, 0, 0, &error);
  if (out == nullptr) {
    return absl::InternalError(absl::StrCat("zip: libzip: ", ZipErrorString(&error)));
  }
  zip_source_keep(out);  // Keep the buffer alive after zip_close() to read the archive back.
  zip_t* za = zip_open_from_source(out, ZIP_TRUNCATE, &error);
  if (za == nullptr) {
    zip_source_free(out);
    zip_source_free(out);
    return absl::InternalError(absl::StrCat("zip: libzip: ", ZipErrorString(&error)));
  }
  zip_error_fini(&error);
  auto fail = [&](const std::string& what) {
    const std::string message = absl::StrCat("zip: ", what, ": ", zip_strerror(za));
    zip_discard(za);
    zip_source_free(out);
    return absl::InternalError(message);
  };
  for (const auto& [name, data] : members) {
    if (name.empty() || name.find('\0') != std::string::npos) {
      zip_discard(za);
      zip_source_free(out);
      return absl::InvalidArgumentError(
          absl::StrCat("zip: invalid member name '", absl::CHexEscape(name), "'"));
    }
    zip_source_t* member = zip_source_buffer(za, data.data(), data.size(), 0);
    if (member == nullptr) return fail("cannot create member source");
    const zip_int64_t index = zip_file_add(za, name.c_str(), member, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(member);
      return fail(absl::StrCat("cannot add member '", absl::CHexEscape(name), "'"));
    }
    const zip_uint64_t idx = static_cast<zip_uint64_t>(index);
    if (zip_set_file_compression(za, idx, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0 ||
        zip_file_set_mtime(za, idx, kMemberMtime, 0) != 0) {
      return fail(absl::StrCat("cannot configure member '", absl::CHexEscape(name), "'"));
    }
  }
  if (zip_close(za) != 0) return fail("cannot write archive");

  std::string bytes;
  if (zip_source_open(out) != 0) {
    zip_source_free(out);
    return absl::InternalError("zip: cannot reopen the archive buffer");
  }
  bool ok = zip_source_seek(out, 0, SEEK_END) == 0;
  const zip_int64_t size = ok ? zip_source_tell(out) : -1;
  ok = ok && size >= 0 && zip_source_seek(out, 0, SEEK_SET) == 0;
  if (ok) {
    bytes.resize(static_cast<size_t>(size));
    ok = zip_source_read(out, bytes.data(), bytes.size()) == size;
  }
  zip_source_close(out);
  zip_source_free(out);
  if (!ok) return absl::InternalError("zip: cannot read back the archive buffer");
  return bytes;
}

absl::StatusOr<std::string> SerializeNpz(const Npz& npz, bool compress) {
  std::vector<std::pair<std::string, std::string>> members;
  members.reserve(npz.size());
  for (const std::string& key : npz.Keys()) {
    if (key.empty() || key.find('\0') != std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("npz: invalid key '", absl::CHexEscape(key), "'"));
    }
    ASSIGN_OR_RETURN(const NpyArray* array, npz.Get(key));
    RETURN_IF_ERROR(CheckConsistent(key, *array));
    members.emplace_back(key + ".npy", SerializeNpy(*array));
  }
  return SerializeZip(members, compress);
}

absl::Status WriteNpz(const std::string& path, const Npz& npz, bool compress) {
  ASSIGN_OR_RETURN(const std::string bytes, SerializeNpz(npz, compress));
  return WriteFileAtomically(path, bytes, "npz");
}

}  // namespace gaia
