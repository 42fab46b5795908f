// File: ply.cc
//
// 3DGS PLY reader and writer (see ply.h), written from the PLY format description and the
// 3DGS layout in splatting.md §2.1. The header is parsed line by line; every data read is
// bounds-checked against the input, and the vertex count is checked against the bytes present
// before anything is allocated.
//
//   ASSIGN_OR_RETURN(GaussianCloud cloud, ParseGaussianPly(bytes));
#include "core/io/ply.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the PLY reader decodes binary_little_endian records with memcpy");

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct TypeName {
  const char* name;
  PlyType type;
};
constexpr TypeName kTypeNames[] = {
    {"char", PlyType::kInt8},       {"int8", PlyType::kInt8},       {"uchar", PlyType::kUInt8},
    {"uint8", PlyType::kUInt8},     {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
    {"ushort", PlyType::kUInt16},   {"uint16", PlyType::kUInt16},   {"int", PlyType::kInt32},
    {"int32", PlyType::kInt32},     {"uint", PlyType::kUInt32},     {"uint32", PlyType::kUInt32},
    {"float", PlyType::kFloat32},   {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
    {"float64", PlyType::kFloat64},
};

std::optional<PlyType> ParseType(absl::string_view name) {
  for (const TypeName& t : kTypeNames) {
    if (name == t.name) return t.type;
  }
  return std::nullopt;
}

size_t TypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool IsFloatType(PlyType type) { return type == PlyType::kFloat32 || type == PlyType::kFloat64; }

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  size_t offset = 0;  // byte offset within a binary record (scalar properties only)
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  size_t stride = 0;  // bytes per binary record; meaningful when no property is a list
  bool has_list = false;
};

enum class Format { kBinaryLittleEndian, kAscii };

struct Header {
  Format format = Format::kBinaryLittleEndian;
  std::vector<Element> elements;
  size_t data_offset = 0;  // first byte after the end_header line
};

absl::Status PlyError(absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("ply: ", what));
}

absl::StatusOr<Header> ParseHeader(absl::string_view bytes) {
  if (!absl::StartsWith(bytes, "ply\n") && !absl::StartsWith(bytes, "ply\r\n")) {
    return PlyError("not a PLY file (the first line is not 'ply')");
  }
  Header header;
  size_t pos = 0;
  int line_number = 0;
  bool have_format = false, have_end = false;
  while (pos < bytes.size()) {
    const size_t newline = bytes.find('\n', pos);
    if (newline == absl::string_view::npos) break;
    absl::string_view line = bytes.substr(pos, newline - pos);
    pos = newline + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1) {
      if (line != "ply") return PlyError("not a PLY file (the first line is not 'ply')");
      continue;
    }
    std::vector<absl::string_view> words =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty()) continue;
    const absl::string_view keyword = words[0];
    const std::string where = absl::StrCat("header line ", line_number, " '", line, "'");
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      have_end = true;
      break;
    }
    if (keyword == "format") {
      if (words.size() != 3) return PlyError(absl::StrCat(where, ": expected 'format TYPE 1.0'"));
      if (words[2] != "1.0") {
        return PlyError(absl::StrCat(where, ": unsupported version '", words[2], "' (need 1.0)"));
      }
      if (words[1] == "binary_little_endian") {
        header.format = Format::kBinaryLittleEndian;
      } else if (words[1] == "ascii") {
        header.format = Format::kAscii;
      } else if (words[1] == "binary_big_endian") {
        return PlyError(absl::StrCat(where,
                                     ": binary_big_endian is not supported (only "
                                     "binary_little_endian and ascii)"));
      } else {
        return PlyError(absl::StrCat(where, ": unknown format '", words[1], "'"));
      }
      have_format = true;
      continue;
    }
    if (keyword == "element") {
      uint64_t count = 0;
      if (words.size() != 3 || !absl::SimpleAtoi(words[2], &count)) {
        return PlyError(absl::StrCat(where, ": expected 'element NAME COUNT'"));
      }
      Element element;
      element.name = std::string(words[1]);
      element.count = count;
      header.elements.push_back(std::move(element));
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) {
        return PlyError(absl::StrCat(where, ": property before any element"));
      }
      Element& element = header.elements.back();
      Property property;
      if (words.size() == 5 && words[1] == "list") {
        if (!ParseType(words[2]) || !ParseType(words[3])) {
          return PlyError(absl::StrCat(where, ": unknown list types"));
        }
        property.is_list = true;
        property.name = std::string(words[4]);
        element.has_list = true;
      } else if (words.size() == 3) {
        const std::optional<PlyType> type = ParseType(words[1]);
        if (!type) return PlyError(absl::StrCat(where, ": unknown type '", words[1], "'"));
        property.type = *type;
        property.name = std::string(words[2]);
        property.offset = element.stride;
        element.stride += TypeSize(*type);
      } else {
        return PlyError(absl::StrCat(where,
                                     ": expected 'property TYPE NAME' or 'property list "
                                     "COUNT_TYPE ITEM_TYPE NAME'"));
      }
      for (const Property& other : element.properties) {
        if (other.name == property.name) {
          return PlyError(absl::StrCat(where, ": duplicate property '", property.name,
                                       "' in element '", element.name, "'"));
        }
      }
      element.properties.push_back(std::move(property));
      continue;
    }
    return PlyError(absl::StrCat(where, ": unknown keyword '", keyword, "'"));
  }
  if (!have_end) return PlyError("the header has no end_header line");
  if (!have_format) return PlyError("the header has no format line");
  header.data_offset = pos;
  return header;
}

// Where each needed value of a vertex comes from: an index into the vertex properties.
struct Layout {
  int degree = 0;
  int x[3], f_dc[3], opacity, scale[3], rot[4];
  std::vector<int> f_rest;  // 3·(K−1) entries, PLY (channel-major) order
};

absl::StatusOr<Layout> FindLayout(const Element& vertex) {
  for (const Property& p : vertex.properties) {
    if (p.name.rfind("packed_", 0) == 0) {
      return PlyError(absl::StrCat("vertex property '", p.name,
                                   "': this is a compressed (PlayCanvas/SuperSplat) PLY, which is "
                                   "not supported; decompress it to the standard 3DGS layout"));
    }
  }
  auto find = [&](const std::string& name) -> absl::StatusOr<int> {
    for (size_t i = 0; i < vertex.properties.size(); ++i) {
      const Property& p = vertex.properties[i];
      if (p.name != name) continue;
      if (p.is_list) return PlyError(absl::StrCat("vertex property '", name, "' is a list"));
      if (!IsFloatType(p.type)) {
        return PlyError(absl::StrCat("vertex property '", name, "' must be float or double"));
      }
      return static_cast<int>(i);
    }
    return PlyError(absl::StrCat("missing vertex property '", name, "'"));
  };
  Layout layout;
  const char* xyz[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    ASSIGN_OR_RETURN(layout.x[c], find(xyz[c]));
    ASSIGN_OR_RETURN(layout.f_dc[c], find(absl::StrCat("f_dc_", c)));
    ASSIGN_OR_RETURN(layout.scale[c], find(absl::StrCat("scale_", c)));
  }
  for (int c = 0; c < 4; ++c) {
    ASSIGN_OR_RETURN(layout.rot[c], find(absl::StrCat("rot_", c)));
  }
  ASSIGN_OR_RETURN(layout.opacity, find("opacity"));

  int rest_count = 0;
  for (const Property& p : vertex.properties) {
    int index = 0;
    if (p.name.rfind("f_rest_", 0) == 0 && absl::SimpleAtoi(p.name.substr(7), &index)) {
      ++rest_count;
    }
  }
  layout.degree = -1;
  for (int d = 0; d <= kMaxShDegree; ++d) {
    if (rest_count == 3 * (ShCoefficients(d) - 1)) layout.degree = d;
  }
  if (layout.degree < 0) {
    return PlyError(absl::StrFormat(
        "%d f_rest_* vertex properties; expected 0, 9, 24 or 45 (SH degree 0, 1, 2 or 3)",
        rest_count));
  }
  layout.f_rest.resize(rest_count);
  for (int j = 0; j < rest_count; ++j) {
    ASSIGN_OR_RETURN(layout.f_rest[j], find(absl::StrCat("f_rest_", j)));
  }
  return layout;
}

double Sigmoid(double x) {
  if (x >= 0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

// Fills vertex `i` of `cloud` from its property values `v` (indexed like the properties).
absl::Status StoreVertex(const Element& vertex, const Layout& layout, const double* v, int i,
                         GaussianCloud& cloud) {
  int bad = -1;  // the first property whose value is not a finite float
  auto value = [&](int index) {
    const double x = v[index];
    // Also rejects NaN; a double beyond the float range must not be cast.
    if (!(std::abs(x) <= std::numeric_limits<float>::max())) {
      if (bad < 0) bad = index;
      return 0.0f;
    }
    return static_cast<float>(x);
  };
  const int k_count = ShCoefficients(layout.degree);
  const size_t i3 = 3 * static_cast<size_t>(i);
  float* sh = cloud.sh_of(i);
  float log_scale[3];
  for (int c = 0; c < 3; ++c) {
    cloud.positions[i3 + c] = value(layout.x[c]);
    sh[c] = value(layout.f_dc[c]);
    for (int k = 1; k < k_count; ++k) {
      sh[3 * k + c] = value(layout.f_rest[c * (k_count - 1) + (k - 1)]);
    }
    log_scale[c] = value(layout.scale[c]);
  }
  const float logit = value(layout.opacity);
  Eigen::Vector4f q;
  for (int c = 0; c < 4; ++c) q[c] = value(layout.rot[c]);
  if (bad >= 0) {
    return PlyError(absl::StrFormat("vertex %d: property '%s' = %g is not a finite float", i,
                                    vertex.properties[bad].name, v[bad]));
  }
  for (int c = 0; c < 3; ++c) {
    const double scale = std::exp(static_cast<double>(log_scale[c]));
    if (scale > std::numeric_limits<float>::max()) {
      return PlyError(absl::StrFormat(
          "vertex %d: property 'scale_%d' = %g: exp() overflows float (log scale must be < 88.7)",
          i, c, log_scale[c]));
    }
    cloud.scales[i3 + c] = static_cast<float>(scale);
  }
  cloud.opacities[i] = static_cast<float>(Sigmoid(logit));
  cloud.SetRotation(i, q);
  return absl::OkStatus();
}

template <typename T>
double LoadAs(const char* p) {
  T x;
  std::memcpy(&x, p, sizeof(T));
  return static_cast<double>(x);
}

double LoadBinary(const char* p, PlyType type) {
  switch (type) {
    case PlyType::kInt8: return LoadAs<int8_t>(p);
    case PlyType::kUInt8: return LoadAs<uint8_t>(p);
    case PlyType::kInt16: return LoadAs<int16_t>(p);
    case PlyType::kUInt16: return LoadAs<uint16_t>(p);
    case PlyType::kInt32: return LoadAs<int32_t>(p);
    case PlyType::kUInt32: return LoadAs<uint32_t>(p);
    case PlyType::kFloat32: return LoadAs<float>(p);
    case PlyType::kFloat64: return LoadAs<double>(p);
  }
  return 0;
}

absl::Status CheckVertexCount(const Element& vertex) {
  if (vertex.count > static_cast<uint64_t>(std::numeric_limits<int32_t>::max())) {
    return PlyError(absl::StrFormat("element vertex %d: more than %d vertices", vertex.count,
                                    std::numeric_limits<int32_t>::max()));
  }
  return absl::OkStatus();
}

absl::StatusOr<GaussianCloud> ParseBinary(absl::string_view bytes, const Header& header,
                                          size_t vertex_index, const Layout& layout) {
  size_t offset = header.data_offset;
  for (size_t e = 0; e < vertex_index; ++e) {
    const Element& element = header.elements[e];
    if (element.count == 0) continue;
    const size_t remaining = bytes.size() - offset;
    if (element.stride == 0 || element.count > remaining / element.stride) {
      return PlyError(
          absl::StrFormat("element '%s': %d records of %d bytes do not fit the %d "
                          "bytes after the header",
                          element.name, element.count, element.stride, remaining));
    }
    offset += element.count * element.stride;
  }
  const Element& vertex = header.elements[vertex_index];
  RETURN_IF_ERROR(CheckVertexCount(vertex));
  const size_t remaining = bytes.size() - offset;
  const size_t stride = vertex.stride;
  if (vertex.count > remaining / stride) {
    return PlyError(absl::StrFormat(
        "truncated: element vertex declares %d vertices of %d bytes (%d bytes) but only %d bytes "
        "follow",
        vertex.count, stride, vertex.count * static_cast<uint64_t>(stride), remaining));
  }
  const int n = static_cast<int>(vertex.count);
  GaussianCloud cloud(n, layout.degree);
  const size_t num_properties = vertex.properties.size();
  std::vector<double> values(num_properties, 0.0);
  for (int i = 0; i < n; ++i) {
    const char* record = bytes.data() + offset + static_cast<size_t>(i) * stride;
    for (size_t j = 0; j < num_properties; ++j) {
      const Property& p = vertex.properties[j];
      if (IsFloatType(p.type)) values[j] = LoadBinary(record + p.offset, p.type);
    }
    RETURN_IF_ERROR(StoreVertex(vertex, layout, values.data(), i, cloud));
  }
  return cloud;
}

// Whitespace-separated tokens, read one at a time.
class Tokens {
 public:
  explicit Tokens(absl::string_view text) : text_(text) {}
  bool Next(absl::string_view* token) {
    while (pos_ < text_.size() && absl::ascii_isspace(static_cast<unsigned char>(text_[pos_]))) {
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const size_t start = pos_;
    while (pos_ < text_.size() && !absl::ascii_isspace(static_cast<unsigned char>(text_[pos_]))) {
      ++pos_;
    }
    *token = text_.substr(start, pos_ - start);
    return true;
  }

 private:
  absl::string_view text_;
  size_t pos_ = 0;
};

absl::StatusOr<GaussianCloud> ParseAscii(absl::string_view bytes, const Header& header,
                                         size_t vertex_index, const Layout& layout) {
  const absl::string_view data = bytes.substr(header.data_offset);
  Tokens tokens(data);
  absl::string_view token;
  for (size_t e = 0; e < vertex_index; ++e) {
    const Element& element = header.elements[e];
    if (element.count == 0) continue;
    // Each value takes at least two bytes (a digit and a separator).
    const uint64_t per = element.properties.size();
    if (per == 0 || element.count > data.size() / (2 * per) + 1) {
      return PlyError(absl::StrFormat("element '%s': %d records do not fit the %d bytes of data",
                                      element.name, element.count, data.size()));
    }
    for (uint64_t t = 0; t < element.count * per; ++t) {
      if (!tokens.Next(&token)) {
        return PlyError(
            absl::StrFormat("truncated: ascii data ends inside element '%s'", element.name));
      }
    }
  }
  const Element& vertex = header.elements[vertex_index];
  RETURN_IF_ERROR(CheckVertexCount(vertex));
  const uint64_t per = vertex.properties.size();
  if (vertex.count > data.size() / (2 * per) + 1) {
    return PlyError(absl::StrFormat(
        "truncated: element vertex declares %d vertices of %d values but the ascii data has only "
        "%d bytes",
        vertex.count, per, data.size()));
  }
  const int n = static_cast<int>(vertex.count);
  GaussianCloud cloud(n, layout.degree);
  std::vector<double> values(per, 0.0);
  for (int i = 0; i < n; ++i) {
    for (size_t j = 0; j < per; ++j) {
      if (!tokens.Next(&token)) {
        return PlyError(absl::StrFormat("truncated: ascii data ends at vertex %d of %d", i, n));
      }
      if (!absl::SimpleAtod(token, &values[j])) {
        return PlyError(absl::StrFormat("vertex %d: property '%s': '%s' is not a number", i,
                                        vertex.properties[j].name, token));
      }
    }
    RETURN_IF_ERROR(StoreVertex(vertex, layout, values.data(), i, cloud));
  }
  return cloud;
}

void AppendFloat(std::string& out, float value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

}  // namespace

absl::StatusOr<GaussianCloud> ParseGaussianPly(std::string_view input) {
  const absl::string_view bytes(input.data(), input.size());
  ASSIGN_OR_RETURN(const Header header, ParseHeader(bytes));
  size_t vertex_index = header.elements.size();
  for (size_t e = 0; e < header.elements.size(); ++e) {
    if (header.elements[e].name == "chunk") {
      return PlyError(
          "element 'chunk': this is a compressed (PlayCanvas/SuperSplat) PLY, which "
          "is not supported; decompress it to the standard 3DGS layout");
    }
    if (header.elements[e].name == "vertex" && vertex_index == header.elements.size()) {
      vertex_index = e;
    }
  }
  if (vertex_index == header.elements.size()) return PlyError("no 'element vertex' in the header");
  const Element& vertex = header.elements[vertex_index];
  ASSIGN_OR_RETURN(const Layout layout, FindLayout(vertex));
  if (header.format == Format::kBinaryLittleEndian && vertex.has_list) {
    for (const Property& p : vertex.properties) {
      if (p.is_list) {
        return PlyError(absl::StrCat("vertex property '", p.name,
                                     "' is a list (only scalar vertex properties are supported)"));
      }
    }
  }
  // Records before 'vertex' are skipped by their fixed size, so they may not hold lists.
  for (size_t e = 0; e < vertex_index; ++e) {
    const Element& element = header.elements[e];
    if (element.count > 0 && element.has_list) {
      return PlyError(absl::StrCat("element '", element.name,
                                   "' before 'vertex' has list properties (not supported)"));
    }
  }
  GaussianCloud cloud;
  if (header.format == Format::kAscii) {
    if (vertex.has_list) {
      return PlyError("ascii vertex element with list properties is not supported");
    }
    ASSIGN_OR_RETURN(cloud, ParseAscii(bytes, header, vertex_index, layout));
  } else {
    ASSIGN_OR_RETURN(cloud, ParseBinary(bytes, header, vertex_index, layout));
  }
  RETURN_IF_ERROR(ValidateGaussianCloud(cloud));
  return cloud;
}

absl::StatusOr<GaussianCloud> ReadGaussianPly(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path, "ply"));
  absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(bytes);
  if (!cloud.ok()) return WithPath(cloud.status(), path);
  return cloud;
}

absl::StatusOr<std::string> SerializeGaussianPly(const GaussianCloud& cloud) {
  RETURN_IF_ERROR(ValidateGaussianCloud(cloud));
  const int n = cloud.size();
  const int k_count = cloud.sh_coefficients();
  const int rest = 3 * (k_count - 1);
  std::string out = absl::StrFormat("ply\nformat binary_little_endian 1.0\nelement vertex %d\n", n);
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"}) {
    absl::StrAppend(&out, "property float ", name, "\n");
  }
  for (int j = 0; j < rest; ++j) absl::StrAppend(&out, "property float f_rest_", j, "\n");
  absl::StrAppend(&out, "property float opacity\n");
  for (int c = 0; c < 3; ++c) absl::StrAppend(&out, "property float scale_", c, "\n");
  for (int c = 0; c < 4; ++c) absl::StrAppend(&out, "property float rot_", c, "\n");
  absl::StrAppend(&out, "end_header\n");

  const size_t floats_per_vertex = 6 + 3 + rest + 1 + 3 + 4;
  out.reserve(out.size() + static_cast<size_t>(n) * floats_per_vertex * 4);
  for (int i = 0; i < n; ++i) {
    const size_t i3 = 3 * static_cast<size_t>(i);
    for (int c = 0; c < 3; ++c) AppendFloat(out, cloud.positions[i3 + c]);
    for (int c = 0; c < 3; ++c) AppendFloat(out, 0.0f);  // normals
    const float* sh = cloud.sh_of(i);
    for (int c = 0; c < 3; ++c) AppendFloat(out, sh[c]);
    for (int c = 0; c < 3; ++c) {
      for (int k = 1; k < k_count; ++k) AppendFloat(out, sh[3 * k + c]);  // channel-major
    }
    const double o =
        Clamp(static_cast<double>(cloud.opacities[i]), kPlyMinOpacity, 1.0 - kPlyMinOpacity);
    AppendFloat(out, static_cast<float>(std::log(o / (1.0 - o))));
    for (int c = 0; c < 3; ++c) {
      const double s = std::max(static_cast<double>(cloud.scales[i3 + c]), kPlyMinScale);
      AppendFloat(out, static_cast<float>(std::log(s)));
    }
    for (int c = 0; c < 4; ++c) AppendFloat(out, cloud.rotations[4 * static_cast<size_t>(i) + c]);
  }
  return out;
}

absl::Status WriteGaussianPly(const std::string& path, const GaussianCloud& cloud) {
  ASSIGN_OR_RETURN(const std::string bytes, SerializeGaussianPly(cloud));
  return WriteFileAtomically(path, bytes, "ply");
}

}  // namespace gaia
