// File: npy.cc
//
// .npy reader and writer (see npy.h). The header is parsed by a small recursive-descent reader
// for the subset of Python literal syntax numpy writes: a dict of str keys whose values are str,
// True/False or a tuple of non-negative ints. Every read is bounds-checked against the input.

#include "core/io/npy.h"

#include <bit>
#include <cstring>
#include <limits>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace gaia {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the .npy reader stores data little-endian and assumes a little-endian host");

constexpr std::string_view kMagic("\x93NUMPY", 6);
// Longest unicode element accepted ('<U<n>' with n up to this), so 4 * n fits an int.
constexpr int64_t kMaxUnicodeChars = int64_t{1} << 24;

absl::Status HeaderError(absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("npy: malformed header: ", what));
}

// One parsed header value.
struct HeaderValue {
  enum class Kind { kString, kBool, kTuple } kind = Kind::kString;
  std::string str;
  bool boolean = false;
  std::vector<int64_t> ints;
};

// Reads the header dict. Positions never pass text_.size().
class HeaderParser {
 public:
  explicit HeaderParser(std::string_view text) : text_(text) {}

  // Parses the whole dict into (key, value) pairs in order of appearance.
  absl::Status Parse(std::vector<std::pair<std::string, HeaderValue>>* entries) {
    SkipSpace();
    if (!Consume('{')) return HeaderError("expected '{' at the start of the header dict");
    SkipSpace();
    if (!Consume('}')) {
      while (true) {
        SkipSpace();
        std::string key;
        if (Peek() != '\'' && Peek() != '"') return HeaderError("expected a quoted dict key");
        auto key_or = ParseString();
        if (!key_or.ok()) return key_or.status();
        key = *std::move(key_or);
        SkipSpace();
        if (!Consume(':')) return HeaderError(absl::StrCat("expected ':' after key '", key, "'"));
        SkipSpace();
        auto value_or = ParseValue(key);
        if (!value_or.ok()) return value_or.status();
        entries->emplace_back(std::move(key), *std::move(value_or));
        SkipSpace();
        if (Consume('}')) break;
        if (!Consume(',')) return HeaderError("expected ',' or '}' in the header dict");
        SkipSpace();
        if (Consume('}')) break;  // trailing comma
      }
    }
    SkipSpace();
    if (pos_ != text_.size()) return HeaderError("unexpected characters after the header dict");
    return absl::OkStatus();
  }

 private:
  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  bool AtEnd() const { return pos_ >= text_.size(); }
  bool Consume(char c) {
    if (!AtEnd() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool ConsumeWord(std::string_view word) {
    if (text_.substr(pos_).starts_with(word)) {
      pos_ += word.size();
      return true;
    }
    return false;
  }
  void SkipSpace() {
    while (!AtEnd() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
                        text_[pos_] == '\r')) {
      ++pos_;
    }
  }

  absl::StatusOr<std::string> ParseString() {
    const char quote = Peek();
    ++pos_;
    std::string out;
    while (true) {
      if (AtEnd()) return HeaderError("unterminated string literal");
      const char c = text_[pos_++];
      if (c == quote) return out;
      if (c == '\\') return HeaderError("escape sequences in string literals are not supported");
      if (c == '\n') return HeaderError("newline inside a string literal");
      out.push_back(c);
    }
  }

  absl::StatusOr<int64_t> ParseDimension(absl::string_view key) {
    if (Peek() == '-') {
      return absl::InvalidArgumentError(
          absl::StrCat("npy: '", key, "' has a negative dimension"));
    }
    if (Peek() < '0' || Peek() > '9') {
      return HeaderError(absl::StrCat("expected an integer in '", key, "'"));
    }
    int64_t value = 0;
    while (Peek() >= '0' && Peek() <= '9') {
      const int digit = text_[pos_++] - '0';
      if (value > (std::numeric_limits<int64_t>::max() - digit) / 10) {
        return absl::InvalidArgumentError(
            absl::StrCat("npy: '", key, "' has a dimension that overflows int64"));
      }
      value = value * 10 + digit;
    }
    Consume('L');  // Python 2 long suffix, written by very old numpy.
    return value;
  }

  absl::StatusOr<HeaderValue> ParseValue(absl::string_view key) {
    HeaderValue value;
    const char c = Peek();
    if (c == '\'' || c == '"') {
      value.kind = HeaderValue::Kind::kString;
      auto s = ParseString();
      if (!s.ok()) return s.status();
      value.str = *std::move(s);
      return value;
    }
    if (ConsumeWord("True")) {
      value.kind = HeaderValue::Kind::kBool;
      value.boolean = true;
      return value;
    }
    if (ConsumeWord("False")) {
      value.kind = HeaderValue::Kind::kBool;
      value.boolean = false;
      return value;
    }
    if (c == '[') {
      if (key == "descr") {
        return absl::InvalidArgumentError(
            "npy: structured dtypes (a list 'descr') are not supported");
      }
      return HeaderError(absl::StrCat("unexpected list value for '", key, "'"));
    }
    if (c == '(') {
      ++pos_;
      value.kind = HeaderValue::Kind::kTuple;
      SkipSpace();
      if (Consume(')')) return value;
      bool trailing_comma = false;
      while (true) {
        SkipSpace();
        auto dim = ParseDimension(key);
        if (!dim.ok()) return dim.status();
        value.ints.push_back(*dim);
        SkipSpace();
        if (Consume(')')) {
          trailing_comma = false;
          break;
        }
        if (!Consume(',')) return HeaderError(absl::StrCat("expected ',' or ')' in '", key, "'"));
        trailing_comma = true;
        SkipSpace();
        if (Consume(')')) break;
      }
      if (value.ints.size() == 1 && !trailing_comma) {
        // "(5)" is an int in Python, not a tuple.
        return HeaderError(absl::StrCat("'", key, "' must be a tuple, e.g. (5,)"));
      }
      return value;
    }
    return HeaderError(absl::StrCat("unsupported value for '", key, "'"));
  }

  std::string_view text_;
  size_t pos_ = 0;
};

constexpr absl::string_view kSupportedDescrs =
    "<f4 <f8 |i1 |u1 <i2 <u2 <i4 <u4 <i8 <u8 |b1 <U<n>";

// Maps a descr string to (dtype, item_size).
absl::StatusOr<std::pair<NpyDType, int>> ParseDescr(absl::string_view descr) {
  auto unsupported = [&]() {
    return absl::InvalidArgumentError(absl::StrCat("npy: unsupported dtype '", descr,
                                                   "' in 'descr'; supported: ", kSupportedDescrs));
  };
  if (descr.size() < 2) return unsupported();
  const char order = descr[0];
  const char kind = descr[1];
  const absl::string_view size_text = descr.substr(2);
  if (order != '<' && order != '>' && order != '=' && order != '|') return unsupported();
  if (kind == 'O') {
    return absl::InvalidArgumentError(absl::StrCat(
        "npy: object dtype '", descr, "' (pickled Python objects) is not supported"));
  }
  // Parse the decimal size.
  if (size_text.empty() || size_text.size() > 9) return unsupported();
  int64_t size = 0;
  for (char c : size_text) {
    if (c < '0' || c > '9') return unsupported();
    size = size * 10 + (c - '0');
  }
  NpyDType dtype;
  int64_t item_size = size;
  if (kind == 'f' && size == 4) {
    dtype = NpyDType::kFloat32;
  } else if (kind == 'f' && size == 8) {
    dtype = NpyDType::kFloat64;
  } else if (kind == 'i' && size == 1) {
    dtype = NpyDType::kInt8;
  } else if (kind == 'u' && size == 1) {
    dtype = NpyDType::kUInt8;
  } else if (kind == 'i' && size == 2) {
    dtype = NpyDType::kInt16;
  } else if (kind == 'u' && size == 2) {
    dtype = NpyDType::kUInt16;
  } else if (kind == 'i' && size == 4) {
    dtype = NpyDType::kInt32;
  } else if (kind == 'u' && size == 4) {
    dtype = NpyDType::kUInt32;
  } else if (kind == 'i' && size == 8) {
    dtype = NpyDType::kInt64;
  } else if (kind == 'u' && size == 8) {
    dtype = NpyDType::kUInt64;
  } else if (kind == 'b' && size == 1) {
    dtype = NpyDType::kBool;
  } else if (kind == 'U') {
    if (size < 1 || size > kMaxUnicodeChars) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "npy: unicode dtype '%s' must have between 1 and %d characters", descr,
          kMaxUnicodeChars));
    }
    dtype = NpyDType::kUnicode;
    item_size = 4 * size;
  } else {
    return unsupported();
  }
  const bool multibyte = dtype == NpyDType::kUnicode || item_size > 1;
  if (multibyte && order == '>') {
    std::string little(descr);
    little[0] = '<';
    return absl::InvalidArgumentError(absl::StrCat("npy: big-endian dtype '", descr,
                                                   "' is not supported (byte-swap it to '",
                                                   little, "')"));
  }
  if (multibyte && order == '|') {
    return absl::InvalidArgumentError(absl::StrCat(
        "npy: byte order '|' in dtype '", descr, "' is only valid for 1-byte types"));
  }
  return std::make_pair(dtype, static_cast<int>(item_size));
}

uint32_t ReadU32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

uint16_t ReadU16(const char* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

std::string PythonShape(const std::vector<int64_t>& shape) {
  if (shape.size() == 1) return absl::StrCat("(", shape[0], ",)");
  return absl::StrCat("(", absl::StrJoin(shape, ", "), ")");
}

template <typename T>
NpyArray MakeTyped(std::vector<int64_t> shape, const T* data, NpyDType dtype) {
  NpyArray array;
  array.dtype = dtype;
  array.item_size = sizeof(T);
  array.shape = std::move(shape);
  const int64_t n = array.num_elements();
  if (n > 0 && data != nullptr) {
    array.data.resize(static_cast<size_t>(n) * sizeof(T));
    std::memcpy(array.data.data(), data, array.data.size());
  }
  return array;
}

}  // namespace

int64_t NpyArray::num_elements() const {
  int64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0 || __builtin_mul_overflow(n, d, &n)) return -1;
  }
  return n;
}

int NpyDTypeSize(NpyDType dtype) {
  switch (dtype) {
    case NpyDType::kInt8:
    case NpyDType::kUInt8:
    case NpyDType::kBool:
      return 1;
    case NpyDType::kInt16:
    case NpyDType::kUInt16:
      return 2;
    case NpyDType::kFloat32:
    case NpyDType::kInt32:
    case NpyDType::kUInt32:
    case NpyDType::kUnicode:
      return 4;
    case NpyDType::kFloat64:
    case NpyDType::kInt64:
    case NpyDType::kUInt64:
      return 8;
  }
  return 0;
}

std::string NpyDescr(NpyDType dtype, int item_size) {
  switch (dtype) {
    case NpyDType::kFloat32: return "<f4";
    case NpyDType::kFloat64: return "<f8";
    case NpyDType::kInt8: return "|i1";
    case NpyDType::kUInt8: return "|u1";
    case NpyDType::kInt16: return "<i2";
    case NpyDType::kUInt16: return "<u2";
    case NpyDType::kInt32: return "<i4";
    case NpyDType::kUInt32: return "<u4";
    case NpyDType::kInt64: return "<i8";
    case NpyDType::kUInt64: return "<u8";
    case NpyDType::kBool: return "|b1";
    case NpyDType::kUnicode: return absl::StrCat("<U", item_size / 4);
  }
  return "?";
}

std::string NpyTypeName(NpyDType dtype, int item_size) {
  switch (dtype) {
    case NpyDType::kFloat32: return "float32";
    case NpyDType::kFloat64: return "float64";
    case NpyDType::kInt8: return "int8";
    case NpyDType::kUInt8: return "uint8";
    case NpyDType::kInt16: return "int16";
    case NpyDType::kUInt16: return "uint16";
    case NpyDType::kInt32: return "int32";
    case NpyDType::kUInt32: return "uint32";
    case NpyDType::kInt64: return "int64";
    case NpyDType::kUInt64: return "uint64";
    case NpyDType::kBool: return "bool";
    case NpyDType::kUnicode: return NpyDescr(dtype, item_size);
  }
  return "?";
}

std::string ShapeToString(const std::vector<int64_t>& shape) {
  std::vector<std::string> parts;
  parts.reserve(shape.size());
  for (int64_t d : shape) parts.push_back(d < 0 ? "*" : absl::StrCat(d));
  if (parts.size() == 1) return absl::StrCat("(", parts[0], ",)");
  return absl::StrCat("(", absl::StrJoin(parts, ", "), ")");
}

absl::StatusOr<NpyArray> ParseNpy(std::string_view bytes) {
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic) {
    return absl::InvalidArgumentError("npy: bad magic (expected \"\\x93NUMPY\")");
  }
  if (bytes.size() < 10) return absl::InvalidArgumentError("npy: truncated header (version)");
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "npy: unsupported format version %d.%d (supported: 1.0, 2.0, 3.0)", major, minor));
  }
  size_t header_start;
  uint64_t header_len;
  if (major == 1) {
    header_start = 10;
    header_len = ReadU16(bytes.data() + 8);
  } else {
    if (bytes.size() < 12) return absl::InvalidArgumentError("npy: truncated header (length)");
    header_start = 12;
    header_len = ReadU32(bytes.data() + 8);
  }
  if (header_len > bytes.size() - header_start) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "npy: truncated header: header length %d exceeds the %d bytes after the preamble",
        header_len, bytes.size() - header_start));
  }
  const std::string_view header = bytes.substr(header_start, header_len);
  const std::string_view payload = bytes.substr(header_start + header_len);

  std::vector<std::pair<std::string, HeaderValue>> entries;
  if (absl::Status s = HeaderParser(header).Parse(&entries); !s.ok()) return s;

  const HeaderValue* descr = nullptr;
  const HeaderValue* fortran = nullptr;
  const HeaderValue* shape = nullptr;
  for (const auto& [key, value] : entries) {
    const HeaderValue** slot = key == "descr"           ? &descr
                               : key == "fortran_order" ? &fortran
                               : key == "shape"         ? &shape
                                                        : nullptr;
    if (slot == nullptr) return HeaderError(absl::StrCat("unexpected key '", key, "'"));
    if (*slot != nullptr) return HeaderError(absl::StrCat("duplicate key '", key, "'"));
    *slot = &value;
  }
  if (descr == nullptr) return HeaderError("missing key 'descr'");
  if (fortran == nullptr) return HeaderError("missing key 'fortran_order'");
  if (shape == nullptr) return HeaderError("missing key 'shape'");
  if (descr->kind != HeaderValue::Kind::kString) {
    return HeaderError("'descr' must be a string such as '<f4'");
  }
  if (fortran->kind != HeaderValue::Kind::kBool) {
    return HeaderError("'fortran_order' must be True or False");
  }
  if (shape->kind != HeaderValue::Kind::kTuple) {
    return HeaderError("'shape' must be a tuple of non-negative integers");
  }
  if (fortran->boolean) {
    return absl::InvalidArgumentError(
        "npy: fortran order is not supported (save a C-contiguous array, "
        "e.g. np.ascontiguousarray)");
  }
  auto dtype = ParseDescr(descr->str);
  if (!dtype.ok()) return dtype.status();

  NpyArray array;
  array.dtype = dtype->first;
  array.item_size = dtype->second;
  array.shape = shape->ints;
  // The byte count must fit int64, and so must the product of the non-zero extents (so that no
  // consumer overflows multiplying extents of an empty array such as (0, 2**62, 2**62)).
  int64_t num_bytes = array.item_size;
  int64_t nonzero_bytes = array.item_size;
  for (int64_t d : array.shape) {
    if (__builtin_mul_overflow(num_bytes, d, &num_bytes) ||
        __builtin_mul_overflow(nonzero_bytes, d == 0 ? 1 : d, &nonzero_bytes)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "npy: 'shape' ", PythonShape(array.shape), " of ", NpyDescr(array.dtype, array.item_size),
          " overflows int64 bytes"));
    }
  }
  if (static_cast<uint64_t>(num_bytes) != payload.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "npy: data is %d bytes but 'shape' %s of %s needs %d bytes (%s)", payload.size(),
        PythonShape(array.shape), NpyDescr(array.dtype, array.item_size), num_bytes,
        payload.size() < static_cast<uint64_t>(num_bytes) ? "truncated" : "trailing bytes"));
  }
  array.data.assign(payload.begin(), payload.end());
  return array;
}

std::string SerializeNpy(const NpyArray& array) {
  std::string dict = absl::StrCat("{'descr': '", NpyDescr(array.dtype, array.item_size),
                                  "', 'fortran_order': False, 'shape': ", PythonShape(array.shape),
                                  ", }");
  // Pad with spaces and a final '\n' so that preamble + header is a multiple of 64.
  auto padded = [&](size_t preamble) {
    const size_t unpadded = preamble + dict.size() + 1;
    return dict + std::string((64 - unpadded % 64) % 64, ' ') + "\n";
  };
  std::string header = padded(10);
  std::string out;
  if (header.size() <= std::numeric_limits<uint16_t>::max()) {
    out.reserve(10 + header.size() + array.data.size());
    out.append(kMagic);
    out.push_back('\x01');
    out.push_back('\x00');
    const uint16_t len = static_cast<uint16_t>(header.size());
    out.append(reinterpret_cast<const char*>(&len), 2);
  } else {
    header = padded(12);
    out.reserve(12 + header.size() + array.data.size());
    out.append(kMagic);
    out.push_back('\x02');
    out.push_back('\x00');
    const uint32_t len = static_cast<uint32_t>(header.size());
    out.append(reinterpret_cast<const char*>(&len), 4);
  }
  out.append(header);
  out.append(reinterpret_cast<const char*>(array.data.data()), array.data.size());
  return out;
}

NpyArray MakeNpy(std::vector<int64_t> shape, const float* data) {
  return MakeTyped(std::move(shape), data, NpyDType::kFloat32);
}
NpyArray MakeNpy(std::vector<int64_t> shape, const double* data) {
  return MakeTyped(std::move(shape), data, NpyDType::kFloat64);
}
NpyArray MakeNpy(std::vector<int64_t> shape, const int32_t* data) {
  return MakeTyped(std::move(shape), data, NpyDType::kInt32);
}
NpyArray MakeNpy(std::vector<int64_t> shape, const int64_t* data) {
  return MakeTyped(std::move(shape), data, NpyDType::kInt64);
}

}  // namespace gaia
