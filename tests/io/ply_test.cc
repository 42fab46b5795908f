// 3DGS PLY I/O: write → read round trips for SH degree 0..3, the exact byte layout of a
// hand-made file (every activation and the channel-major f_rest order), tolerance of other
// property orders, extra properties, double properties and ascii, and the error cases.
#include "core/io/ply.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

GaussianCloud RandomCloud(int n, int degree, uint64_t seed) {
  SplitMix64 rng(seed);
  GaussianCloud cloud(n, degree);
  for (int i = 0; i < n; ++i) {
    cloud.SetPosition(i, Vec3f(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2)));
    cloud.SetScale(i, Vec3f(std::exp(rng.Uniform(-7, 1)), std::exp(rng.Uniform(-7, 1)),
                            std::exp(rng.Uniform(-7, 1))));
    cloud.SetRotation(i, Eigen::Vector4f(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()));
    cloud.opacities[i] = static_cast<float>(rng.Uniform(0.001, 0.999));
    float* sh = cloud.sh_of(i);
    for (int j = 0; j < cloud.sh_coefficients() * 3; ++j) sh[j] = rng.Uniform(-1.5, 1.5);
  }
  return cloud;
}

void ExpectRelativeNear(const std::vector<float>& a, const std::vector<float>& b, double rel,
                        double abs, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t j = 0; j < a.size(); ++j) {
    const double tol = rel * std::max(std::abs(a[j]), std::abs(b[j])) + abs;
    ASSERT_LE(std::abs(static_cast<double>(a[j]) - b[j]), tol) << what << "[" << j << "]";
  }
}

// A PLY file built by hand: a header from property lines, then little-endian records.
class PlyBuilder {
 public:
  PlyBuilder(std::string format, int count, std::vector<std::string> properties)
      : format_(std::move(format)), count_(count), properties_(std::move(properties)) {}
  std::string Header() const {
    std::string h = absl::StrCat("ply\nformat ", format_, " 1.0\ncomment made by hand\n",
                                 "element vertex ", count_, "\n");
    for (const std::string& p : properties_) absl::StrAppend(&h, "property ", p, "\n");
    return h + "end_header\n";
  }
  void Float(float v) { Append(&v, 4); }
  void Double(double v) { Append(&v, 8); }
  void Byte(uint8_t v) { Append(&v, 1); }
  void Floats(std::initializer_list<float> vs) {
    for (float v : vs) Float(v);
  }
  std::string Bytes() const { return Header() + data_; }

 private:
  void Append(const void* p, size_t n) { data_.append(static_cast<const char*>(p), n); }
  std::string format_;
  int count_;
  std::vector<std::string> properties_;
  std::string data_;
};

std::vector<std::string> StandardProperties(int degree) {
  std::vector<std::string> p;
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"}) {
    p.push_back(absl::StrCat("float ", name));
  }
  for (int j = 0; j < 3 * (ShCoefficients(degree) - 1); ++j) {
    p.push_back(absl::StrCat("float f_rest_", j));
  }
  p.push_back("float opacity");
  for (int c = 0; c < 3; ++c) p.push_back(absl::StrCat("float scale_", c));
  for (int c = 0; c < 4; ++c) p.push_back(absl::StrCat("float rot_", c));
  return p;
}

// One degree-0 record of the standard layout.
void StandardRecord(PlyBuilder& b, float opacity_logit = 0, float log_scale = 0) {
  b.Floats({1, 2, 3, 0, 0, 0, 0.1f, 0.2f, 0.3f, opacity_logit, log_scale, log_scale, log_scale, 1,
            0, 0, 0});
}

absl::Status ParseError(const std::string& bytes) { return ParseGaussianPly(bytes).status(); }

TEST(Ply, RoundTripsEveryShDegree) {
  const std::filesystem::path dir = ScratchDir();
  for (int degree = 0; degree <= kMaxShDegree; ++degree) {
    const GaussianCloud cloud = RandomCloud(200, degree, 7 + degree);
    const std::string path = (dir / absl::StrCat("deg", degree, ".ply")).string();
    ASSERT_TRUE(WriteGaussianPly(path, cloud).ok());
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    const size_t floats = 17 + 3 * (ShCoefficients(degree) - 1);
    const std::string header =
        PlyBuilder("binary_little_endian", 200, StandardProperties(degree)).Header();
    EXPECT_EQ(std::filesystem::file_size(path),
              header.size() - strlen("comment made by hand\n") + 200 * floats * 4);
    const absl::StatusOr<GaussianCloud> back = ReadGaussianPly(path);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->sh_degree, degree);
    ASSERT_EQ(back->size(), 200);
    EXPECT_EQ(back->positions, cloud.positions);
    EXPECT_EQ(back->sh, cloud.sh);
    ExpectRelativeNear(back->scales, cloud.scales, 1e-6, 0, "scales");
    ExpectRelativeNear(back->opacities, cloud.opacities, 1e-6, 0, "opacities");
    ExpectRelativeNear(back->rotations, cloud.rotations, 1e-6, 1e-7, "rotations");
  }
}

TEST(Ply, WriterEmitsTheStandardHeaderAndRecord) {
  GaussianCloud cloud(1, 1);
  cloud.SetPosition(0, Vec3f(1, 2, 3));
  cloud.SetScale(0, Vec3f(0.5f, 1, 2));
  cloud.SetRotation(0, Eigen::Vector4f(1, 0, 0, 0));
  cloud.opacities[0] = 0.75f;
  float* sh = cloud.sh_of(0);
  for (int j = 0; j < 12; ++j) sh[j] = static_cast<float>(j);  // sh[k][c] = 3k + c
  const absl::StatusOr<std::string> bytes = SerializeGaussianPly(cloud);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  std::string expected_header = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n";
  for (const std::string& p : StandardProperties(1)) expected_header += "property " + p + "\n";
  expected_header += "end_header\n";
  ASSERT_EQ(bytes->substr(0, expected_header.size()), expected_header);
  ASSERT_EQ(bytes->size(), expected_header.size() + 26 * 4);
  std::vector<float> record(26);
  std::memcpy(record.data(), bytes->data() + expected_header.size(), 26 * 4);
  const std::vector<float> expected = {1,
                                       2,
                                       3,
                                       0,
                                       0,
                                       0,  // x y z, zero normals
                                       0,
                                       1,
                                       2,  // f_dc = coefficient 0
                                       3,
                                       6,
                                       9,
                                       4,
                                       7,
                                       10,
                                       5,
                                       8,
                                       11,  // f_rest channel-major: R(k=1..3), G, B
                                       static_cast<float>(std::log(3.0)),  // logit(0.75)
                                       static_cast<float>(std::log(0.5)),
                                       0,
                                       static_cast<float>(std::log(2.0)),
                                       1,
                                       0,
                                       0,
                                       0};
  for (int j = 0; j < 26; ++j) EXPECT_EQ(record[j], expected[j]) << j;
}

TEST(Ply, ReadsAHandMadeFileWithEveryActivation) {
  PlyBuilder b("binary_little_endian", 2, StandardProperties(1));
  // Vertex 0: f_rest_j = 10 + j, so coefficient k of channel c is 10 + c·3 + (k − 1).
  b.Floats({1, 2, 3, 0.5f, 0.5f, 0.5f, 0.1f, 0.2f, 0.3f});
  for (int j = 0; j < 9; ++j) b.Float(10.0f + j);
  b.Floats({0.0f, std::log(0.5f), 0.0f, std::log(2.0f), 2, 0, 0, 0});
  // Vertex 1: logit ln 3 → 0.75, rotation (1,1,1,1) → 0.5 each, logit −ln 3 → 0.25.
  b.Floats({-1, -2, -3, 0, 0, 0, -0.1f, 0, 0.1f});
  for (int j = 0; j < 9; ++j) b.Float(-1.0f * j);
  b.Floats({std::log(3.0f), -1, -2, -3, 1, 1, 1, 1});
  const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(b.Bytes());
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  ASSERT_EQ(cloud->size(), 2);
  EXPECT_EQ(cloud->sh_degree, 1);
  EXPECT_EQ(cloud->positions, (std::vector<float>{1, 2, 3, -1, -2, -3}));
  EXPECT_FLOAT_EQ(cloud->opacities[0], 0.5f);
  EXPECT_FLOAT_EQ(cloud->opacities[1], 0.75f);
  const float scales[6] = {0.5f, 1, 2, std::exp(-1.0f), std::exp(-2.0f), std::exp(-3.0f)};
  for (int j = 0; j < 6; ++j) EXPECT_FLOAT_EQ(cloud->scales[j], scales[j]) << j;
  const float rotations[8] = {1, 0, 0, 0, 0.5f, 0.5f, 0.5f, 0.5f};
  for (int j = 0; j < 8; ++j) EXPECT_FLOAT_EQ(cloud->rotations[j], rotations[j]) << j;
  const float* sh0 = cloud->sh_of(0);
  EXPECT_EQ(sh0[0], 0.1f);
  EXPECT_EQ(sh0[1], 0.2f);
  EXPECT_EQ(sh0[2], 0.3f);
  for (int k = 1; k < 4; ++k) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(sh0[3 * k + c], 10.0f + c * 3 + (k - 1)) << "k=" << k << " c=" << c;
    }
  }
  const float* sh1 = cloud->sh_of(1);
  EXPECT_EQ(sh1[3 * 2 + 1], -1.0f * (1 * 3 + 1));  // k = 2, channel G
}

TEST(Ply, ToleratesOtherOrdersExtraAndDoubleProperties) {
  // Reversed property order, a uchar `binding_0` and a double `opacity`, CRLF header lines.
  std::vector<std::string> props = StandardProperties(0);
  std::reverse(props.begin(), props.end());
  props.insert(props.begin() + 3, "uchar binding_0");
  for (std::string& p : props) {
    if (p == "float opacity") p = "double opacity";
    if (p == "float x") p = "float32 x";
  }
  PlyBuilder b("binary_little_endian", 1, props);
  // Reversed: rot_3 rot_2 rot_1 [binding_0] rot_0 scale_2 scale_1 scale_0 opacity f_dc_2 ...
  b.Floats({0, 0, 0});
  b.Byte(7);
  b.Floats({1, std::log(3.0f), std::log(2.0f), std::log(1.0f)});
  b.Double(std::log(4.0));  // opacity 0.8
  b.Floats({0.3f, 0.2f, 0.1f, 0, 0, 0, 3, 2, 1});
  std::string bytes = b.Bytes();
  // CRLF line ends in the header.
  std::string crlf;
  const size_t header_end = bytes.find("end_header\n") + strlen("end_header\n");
  for (size_t i = 0; i < header_end; ++i) {
    if (bytes[i] == '\n') crlf += '\r';
    crlf += bytes[i];
  }
  crlf += bytes.substr(header_end);
  for (const std::string& input : {bytes, crlf}) {
    const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(input);
    ASSERT_TRUE(cloud.ok()) << cloud.status();
    EXPECT_EQ(cloud->positions, (std::vector<float>{1, 2, 3}));
    EXPECT_FLOAT_EQ(cloud->opacities[0], 0.8f);
    EXPECT_FLOAT_EQ(cloud->scales[0], 1.0f);
    EXPECT_FLOAT_EQ(cloud->scales[1], 2.0f);
    EXPECT_FLOAT_EQ(cloud->scales[2], 3.0f);
    EXPECT_EQ(cloud->sh, (std::vector<float>{0.1f, 0.2f, 0.3f}));
  }
}

TEST(Ply, SkipsOtherElements) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement camera 2\nproperty float a\nproperty uchar b\n"
      "element vertex 1\n";
  for (const std::string& p : StandardProperties(0)) bytes += "property " + p + "\n";
  bytes += "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  bytes += std::string(10, '\x55');  // two camera records of 5 bytes
  PlyBuilder record("", 0, {});
  StandardRecord(record, 0, 0);
  bytes += record.Bytes().substr(record.Header().size());
  bytes += std::string("\x03\0\0\0\0\x01\0\0\0\x02\0\0\0", 13);
  const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(bytes);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->positions, (std::vector<float>{1, 2, 3}));
}

TEST(Ply, ReadsAscii) {
  std::string text = PlyBuilder("ascii", 2, StandardProperties(0)).Header();
  text += "1 2 3 0 0 0 0.1 0.2 0.3 0 0 0 0 1 0 0 0\n";
  text += "4 5 6 0 0 0 0 0 0 1.0986122886681098 -0.6931471805599453 0 0.6931471805599453 0 0 0 2\n";
  const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(text);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->positions, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_FLOAT_EQ(cloud->opacities[1], 0.75f);
  EXPECT_FLOAT_EQ(cloud->scales[3], 0.5f);
  EXPECT_FLOAT_EQ(cloud->scales[5], 2.0f);
  EXPECT_EQ(cloud->rotations[7], 1.0f);
  EXPECT_EQ(cloud->sh[1], 0.2f);

  const absl::Status short_data =
      ParseError(PlyBuilder("ascii", 2, StandardProperties(0)).Header() +
                 "1 2 3 0 0 0 0.1 0.2 0.3 0 0 0 0 1 0 0 0\n4 5 6\n");
  EXPECT_THAT(std::string(short_data.message()), HasSubstr("ascii data ends at vertex 1 of 2"));
  const absl::Status word = ParseError(PlyBuilder("ascii", 1, StandardProperties(0)).Header() +
                                       "1 2 three 0 0 0 0.1 0.2 0.3 0 0 0 0 1 0 0 0\n");
  EXPECT_THAT(std::string(word.message()), HasSubstr("vertex 0: property 'z': 'three'"));
}

TEST(Ply, OpacityAndScaleExtremesStayFinite) {
  GaussianCloud cloud(3, 0);
  cloud.opacities = {0.0f, 1.0f, 0.5f};
  for (int i = 0; i < 3; ++i) cloud.SetRotation(i, Eigen::Vector4f(1, 0, 0, 0));
  cloud.SetScale(1, Vec3f(0, 1e-30f, 1));
  const absl::StatusOr<std::string> bytes = SerializeGaussianPly(cloud);
  ASSERT_TRUE(bytes.ok());
  const absl::StatusOr<GaussianCloud> back = ParseGaussianPly(*bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_NEAR(back->opacities[0], kPlyMinOpacity, 1e-9);
  EXPECT_NEAR(back->opacities[1], 1 - kPlyMinOpacity, 1e-7);
  EXPECT_NEAR(back->scales[3], kPlyMinScale, 1e-25);
  EXPECT_NEAR(back->scales[4], kPlyMinScale, 1e-25);
  EXPECT_FLOAT_EQ(back->scales[5], 1.0f);
}

TEST(Ply, ZeroQuaternionReadsAsIdentityAndEmptyCloudRoundTrips) {
  PlyBuilder b("binary_little_endian", 1, StandardProperties(0));
  b.Floats({1, 2, 3, 0, 0, 0, 0.1f, 0.2f, 0.3f, 0, 0, 0, 0, 0, 0, 0, 0});
  const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(b.Bytes());
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(cloud->rotations, (std::vector<float>{1, 0, 0, 0}));

  const absl::StatusOr<std::string> empty = SerializeGaussianPly(GaussianCloud(0, 2));
  ASSERT_TRUE(empty.ok());
  const absl::StatusOr<GaussianCloud> back = ParseGaussianPly(*empty);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->size(), 0);
  EXPECT_EQ(back->sh_degree, 2);
}

TEST(Ply, RejectsBadHeaders) {
  auto with = [](const std::vector<std::string>& props,
                 const std::string& format = "binary_little_endian") {
    return PlyBuilder(format, 1, props).Header();
  };
  std::vector<std::string> no_rot3 = StandardProperties(0);
  no_rot3.pop_back();
  std::vector<std::string> uchar_opacity = StandardProperties(0);
  for (std::string& p : uchar_opacity) {
    if (p == "float opacity") p = "uchar opacity";
  }
  std::vector<std::string> five_rest = StandardProperties(0);
  for (int j = 0; j < 5; ++j) five_rest.push_back(absl::StrCat("float f_rest_", j));
  std::vector<std::string> gap_rest = StandardProperties(0);
  for (int j = 0; j < 9; ++j) gap_rest.push_back(absl::StrCat("float f_rest_", j == 4 ? 40 : j));
  std::vector<std::string> duplicate = StandardProperties(0);
  duplicate.push_back("float x");
  std::vector<std::string> list = StandardProperties(0);
  list.push_back("list uchar float extra");
  std::vector<std::string> packed = {"uint packed_position", "uint packed_rotation"};
  struct Case {
    std::string bytes;
    const char* message;
  } cases[] = {
      {"", "the first line is not 'ply'"},
      {"PLY\n", "the first line is not 'ply'"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1\n", "no end_header line"},
      {"ply\nelement vertex 0\nend_header\n", "no format line"},
      {with(StandardProperties(0), "binary_big_endian"), "binary_big_endian is not supported"},
      {with(StandardProperties(0), "utf8"), "unknown format 'utf8'"},
      {"ply\nformat ascii 2.0\nend_header\n", "unsupported version '2.0'"},
      {"ply\nformat ascii 1.0\nelement vertex many\nend_header\n", "expected 'element NAME COUNT'"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty half x\nend_header\n",
       "unknown type 'half'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nfrobnicate\nend_header\n",
       "header line 4 'frobnicate': unknown keyword 'frobnicate'"},
      {"ply\nformat binary_little_endian 1.0\nelement face 0\nend_header\n", "no 'element vertex'"},
      {with(no_rot3), "missing vertex property 'rot_3'"},
      {with(uchar_opacity), "vertex property 'opacity' must be float or double"},
      {with(five_rest), "5 f_rest_* vertex properties; expected 0, 9, 24 or 45"},
      {with(gap_rest), "missing vertex property 'f_rest_4'"},
      {with(duplicate), "duplicate property 'x'"},
      {with(list), "vertex property 'extra' is a list"},
      {with(packed), "compressed (PlayCanvas/SuperSplat) PLY"},
      {"ply\nformat binary_little_endian 1.0\nelement chunk 1\nproperty float min_x\n"
       "element vertex 0\nend_header\n",
       "compressed (PlayCanvas/SuperSplat) PLY"},
  };
  for (const Case& c : cases) {
    const absl::Status status = ParseError(c.bytes);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.bytes;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message)) << c.bytes;
  }
}

TEST(Ply, RejectsTruncatedAndAbsurdlyLargeData) {
  PlyBuilder two("binary_little_endian", 2, StandardProperties(0));
  StandardRecord(two);
  StandardRecord(two);
  const std::string full = two.Bytes();
  ASSERT_TRUE(ParseGaussianPly(full).ok());
  const absl::Status truncated = ParseError(full.substr(0, full.size() - 1));
  EXPECT_EQ(truncated.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(truncated.message()),
              HasSubstr("truncated: element vertex declares 2 vertices of 68 bytes (136 bytes) "
                        "but only 135 bytes follow"));
  // A huge count fails on the size check, before any allocation.
  PlyBuilder huge("binary_little_endian", 2000000000, StandardProperties(3));
  StandardRecord(huge);
  EXPECT_THAT(std::string(ParseError(huge.Bytes()).message()),
              HasSubstr("declares 2000000000 vertices"));
  std::string beyond_int = "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999\n";
  for (const std::string& p : StandardProperties(0)) beyond_int += "property " + p + "\n";
  beyond_int += "end_header\n";
  EXPECT_THAT(std::string(ParseError(beyond_int).message()), HasSubstr("more than 2147483647"));
  const std::string ascii_huge =
      PlyBuilder("ascii", 1000000000, StandardProperties(0)).Header() + "1 2 3\n";
  EXPECT_THAT(std::string(ParseError(ascii_huge).message()), HasSubstr("truncated"));
}

TEST(Ply, RejectsNonFiniteValuesNamingVertexAndProperty) {
  struct Case {
    int vertex;
    int field;  // index into the degree-0 record
    float value;
    const char* message;
  } cases[] = {
      {1, 10, std::numeric_limits<float>::quiet_NaN(),
       "vertex 1: property 'scale_0' = nan is not a finite float"},
      {0, 1, std::numeric_limits<float>::infinity(), "vertex 0: property 'y' = inf"},
      {1, 9, -std::numeric_limits<float>::infinity(), "vertex 1: property 'opacity' = -inf"},
      {0, 15, std::numeric_limits<float>::quiet_NaN(), "vertex 0: property 'rot_2'"},
      {1, 12, 100.0f, "vertex 1: property 'scale_2' = 100: exp() overflows float"},
  };
  for (const Case& c : cases) {
    PlyBuilder b("binary_little_endian", 2, StandardProperties(0));
    for (int v = 0; v < 2; ++v) {
      float record[17] = {1, 2, 3, 0, 0, 0, 0.1f, 0.2f, 0.3f, 0, 0, 0, 0, 1, 0, 0, 0};
      if (v == c.vertex) record[c.field] = c.value;
      for (float f : record) b.Float(f);
    }
    const absl::Status status = ParseError(b.Bytes());
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
  // A double that does not fit a float.
  std::vector<std::string> props = StandardProperties(0);
  props[0] = "double x";
  PlyBuilder b("binary_little_endian", 1, props);
  b.Double(1e300);
  b.Floats({2, 3, 0, 0, 0, 0.1f, 0.2f, 0.3f, 0, 0, 0, 0, 1, 0, 0, 0});
  EXPECT_THAT(std::string(ParseError(b.Bytes()).message()),
              HasSubstr("vertex 0: property 'x' = 1e+300 is not a finite float"));
}

TEST(Ply, FileErrorsNameThePath) {
  const std::filesystem::path dir = ScratchDir();
  const absl::StatusOr<GaussianCloud> missing = ReadGaussianPly((dir / "none.ply").string());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("none.ply"));

  const std::string bad = (dir / "bad.ply").string();
  std::ofstream(bad, std::ios::binary) << "ply\nformat binary_big_endian 1.0\nend_header\n";
  const absl::StatusOr<GaussianCloud> big = ReadGaussianPly(bad);
  EXPECT_EQ(big.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(big.status().message()), HasSubstr("bad.ply"));

  const std::filesystem::path as_dir = dir / "directory.ply";
  std::filesystem::create_directories(as_dir);
  EXPECT_FALSE(ReadGaussianPly(as_dir.string()).ok());

  GaussianCloud invalid(1, 0);  // zero rotation: not unit length
  const absl::Status write_invalid = WriteGaussianPly((dir / "invalid.ply").string(), invalid);
  EXPECT_EQ(write_invalid.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(write_invalid.message()), HasSubstr("rotations[0]"));
  EXPECT_FALSE(std::filesystem::exists(dir / "invalid.ply"));

  const absl::Status no_dir =
      WriteGaussianPly((dir / "no" / "such" / "dir.ply").string(), RandomCloud(1, 0, 1));
  EXPECT_FALSE(no_dir.ok());
  EXPECT_THAT(std::string(no_dir.message()), HasSubstr("dir.ply"));
}

// Every prefix and many single-byte corruptions of a valid file parse or fail cleanly, and
// whatever parses is a valid cloud.
TEST(Ply, SurvivesTruncationAndCorruption) {
  const absl::StatusOr<std::string> bytes = SerializeGaussianPly(RandomCloud(3, 1, 5));
  ASSERT_TRUE(bytes.ok());
  for (size_t n = 0; n < bytes->size(); ++n) {
    EXPECT_FALSE(ParseGaussianPly(bytes->substr(0, n)).ok()) << n;
  }
  SplitMix64 rng(3);
  int parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string corrupt = *bytes;
    const int flips = 1 + static_cast<int>(rng.NextU64() % 3);
    for (int f = 0; f < flips; ++f) {
      corrupt[rng.NextU64() % corrupt.size()] = static_cast<char>(rng.NextU64() & 0xff);
    }
    const absl::StatusOr<GaussianCloud> cloud = ParseGaussianPly(corrupt);
    if (cloud.ok()) {
      ++parsed;
      EXPECT_TRUE(ValidateGaussianCloud(*cloud).ok());
    }
  }
  EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace gaia
