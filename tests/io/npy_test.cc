// File: npy_test.cc
//
// Tests of the .npy reader/writer (core/io/npy.h): round trips of every dtype over 0-d, 1-d and
// 3-d shapes, the header variants numpy writes (versions 1.0/2.0/3.0, '=' and '|' byte orders),
// and each rejection with its status code and a piece of its message.
//
//   ./build/release/tests/gaia_tests --gtest_filter='Npy*'

#include "core/io/npy.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

// A version 1.0 .npy file with the given header dict (padded like numpy) and raw data.
std::string NpyWithHeader(const std::string& dict, const std::string& data, int major = 1) {
  const size_t preamble = major == 1 ? 10 : 12;
  std::string header = dict;
  header += std::string((64 - (preamble + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY", 6);
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  if (major == 1) {
    const uint16_t len = static_cast<uint16_t>(header.size());
    out.append(reinterpret_cast<const char*>(&len), 2);
  } else {
    const uint32_t len = static_cast<uint32_t>(header.size());
    out.append(reinterpret_cast<const char*>(&len), 4);
  }
  return out + header + data;
}

std::string Dict(const std::string& descr, const std::string& shape, bool fortran = false) {
  return "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
         ", 'shape': " + shape + ", }";
}

void ExpectInvalid(const absl::StatusOr<NpyArray>& result, const std::string& substring) {
  ASSERT_FALSE(result.ok()) << "expected an error containing: " << substring;
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << result.status();
  EXPECT_THAT(std::string(result.status().message()), HasSubstr(substring));
}

struct DTypeCase {
  NpyDType dtype;
  int item_size;
  const char* descr;
};

TEST(NpyTest, RoundTripsEveryDTypeAndRank) {
  const std::vector<DTypeCase> cases = {
      {NpyDType::kFloat32, 4, "<f4"}, {NpyDType::kFloat64, 8, "<f8"},
      {NpyDType::kInt8, 1, "|i1"},    {NpyDType::kUInt8, 1, "|u1"},
      {NpyDType::kInt16, 2, "<i2"},   {NpyDType::kUInt16, 2, "<u2"},
      {NpyDType::kInt32, 4, "<i4"},   {NpyDType::kUInt32, 4, "<u4"},
      {NpyDType::kInt64, 8, "<i8"},   {NpyDType::kUInt64, 8, "<u8"},
      {NpyDType::kBool, 1, "|b1"},    {NpyDType::kUnicode, 12, "<U3"},
  };
  const std::vector<std::vector<int64_t>> shapes = {{}, {5}, {2, 3, 4}, {0}, {3, 0, 2}};
  for (const DTypeCase& c : cases) {
    for (const auto& shape : shapes) {
      NpyArray array;
      array.dtype = c.dtype;
      array.item_size = c.item_size;
      array.shape = shape;
      array.data.resize(static_cast<size_t>(array.num_elements() * c.item_size));
      for (size_t i = 0; i < array.data.size(); ++i) {
        array.data[i] = c.dtype == NpyDType::kBool ? static_cast<uint8_t>(i % 2)
                        : c.dtype == NpyDType::kUnicode
                            ? static_cast<uint8_t>(i % 4 == 0 ? 'a' + i % 26 : 0)
                            : static_cast<uint8_t>(i * 37 + 11);
      }
      const std::string bytes = SerializeNpy(array);
      SCOPED_TRACE(std::string(c.descr) + " " + ShapeToString(shape));
      EXPECT_NE(bytes.find(std::string("'descr': '") + c.descr + "'"), std::string::npos);
      // numpy aligns the data to 64 bytes.
      EXPECT_EQ((bytes.size() - array.data.size()) % 64, 0u);
      EXPECT_EQ(bytes[6], '\x01');
      absl::StatusOr<NpyArray> parsed = ParseNpy(bytes);
      ASSERT_TRUE(parsed.ok()) << parsed.status();
      EXPECT_EQ(parsed->dtype, c.dtype);
      EXPECT_EQ(parsed->item_size, c.item_size);
      EXPECT_EQ(parsed->shape, shape);
      EXPECT_EQ(parsed->data, array.data);
      EXPECT_EQ(parsed->num_elements(), array.num_elements());
    }
  }
}

TEST(NpyTest, MakeNpyOverloads) {
  const float f[6] = {0.5f, -1.0f, 2.25f, 3.0f, 1e-30f, -0.0f};
  const double d[2] = {1.0 / 3.0, -1e300};
  const int32_t i32[3] = {-1, 0, 2147483647};
  const int64_t i64 = -9000000000000000000;
  const NpyArray af = MakeNpy({2, 3}, f);
  EXPECT_EQ(af.dtype, NpyDType::kFloat32);
  EXPECT_EQ(af.item_size, 4);
  ASSERT_EQ(af.data.size(), sizeof(f));
  EXPECT_EQ(std::memcmp(af.data.data(), f, sizeof(f)), 0);
  const NpyArray ad = MakeNpy({2}, d);
  EXPECT_EQ(ad.dtype, NpyDType::kFloat64);
  EXPECT_EQ(std::memcmp(ad.data.data(), d, sizeof(d)), 0);
  const NpyArray ai = MakeNpy({3}, i32);
  EXPECT_EQ(ai.dtype, NpyDType::kInt32);
  EXPECT_EQ(std::memcmp(ai.data.data(), i32, sizeof(i32)), 0);
  const NpyArray al = MakeNpy({}, &i64);
  EXPECT_EQ(al.dtype, NpyDType::kInt64);
  EXPECT_TRUE(al.shape.empty());
  EXPECT_EQ(al.num_elements(), 1);
  EXPECT_EQ(std::memcmp(al.data.data(), &i64, 8), 0);
  absl::StatusOr<NpyArray> back = ParseNpy(SerializeNpy(al));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->data, al.data);
}

TEST(NpyTest, ShapeToString) {
  EXPECT_EQ(ShapeToString({}), "()");
  EXPECT_EQ(ShapeToString({7}), "(7,)");
  EXPECT_EQ(ShapeToString({5023, 3, 36}), "(5023, 3, 36)");
  EXPECT_EQ(ShapeToString({-1, 3}), "(*, 3)");
}

TEST(NpyTest, AcceptsHeaderVariants) {
  const std::string four_floats(16, '\0');
  // Versions 2.0 and 3.0 use a u32 header length.
  for (int major : {2, 3}) {
    absl::StatusOr<NpyArray> a = ParseNpy(NpyWithHeader(Dict("<f4", "(2, 2)"), four_floats, major));
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(a->shape, (std::vector<int64_t>{2, 2}));
  }
  // Native '=' order; '|' and '<' for 1-byte types; keys in any order, double quotes, no
  // trailing comma, no padding, Python 2 'L' suffixes.
  EXPECT_TRUE(ParseNpy(NpyWithHeader(Dict("=f4", "(4,)"), four_floats)).ok());
  EXPECT_TRUE(ParseNpy(NpyWithHeader(Dict("<u1", "(16,)"), four_floats)).ok());
  EXPECT_TRUE(ParseNpy(NpyWithHeader(Dict("=i1", "(16,)"), four_floats)).ok());
  EXPECT_TRUE(ParseNpy(NpyWithHeader(Dict("|b1", "(4, 4)"), four_floats)).ok());
  absl::StatusOr<NpyArray> odd = ParseNpy(NpyWithHeader(
      "{\"shape\": (2L, 2L), \"fortran_order\": False, \"descr\": \"<i4\"}", four_floats));
  ASSERT_TRUE(odd.ok()) << odd.status();
  EXPECT_EQ(odd->dtype, NpyDType::kInt32);
  EXPECT_EQ(odd->shape, (std::vector<int64_t>{2, 2}));
  absl::StatusOr<NpyArray> scalar = ParseNpy(NpyWithHeader(Dict("<f8", "()"), std::string(8, 0)));
  ASSERT_TRUE(scalar.ok()) << scalar.status();
  EXPECT_TRUE(scalar->shape.empty());
  absl::StatusOr<NpyArray> text = ParseNpy(NpyWithHeader(Dict("<U2", "(2,)"), four_floats));
  ASSERT_TRUE(text.ok()) << text.status();
  EXPECT_EQ(text->dtype, NpyDType::kUnicode);
  EXPECT_EQ(text->item_size, 8);
}

TEST(NpyTest, RejectsBadMagic) {
  std::string bytes = SerializeNpy(MakeNpy({1}, std::vector<float>{1.0f}.data()));
  ExpectInvalid(ParseNpy(""), "bad magic");
  ExpectInvalid(ParseNpy("\x93NUMP"), "bad magic");
  bytes[1] = 'n';
  ExpectInvalid(ParseNpy(bytes), "bad magic");
}

TEST(NpyTest, RejectsTruncatedHeader) {
  const std::string bytes = SerializeNpy(MakeNpy({2}, std::vector<float>{1, 2}.data()));
  ExpectInvalid(ParseNpy(bytes.substr(0, 8)), "truncated header");
  ExpectInvalid(ParseNpy(bytes.substr(0, 40)), "truncated header");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(2,)"), "", 2).substr(0, 11)),
                "truncated header");
}

TEST(NpyTest, RejectsUnsupportedVersion) {
  std::string bytes = SerializeNpy(MakeNpy({2}, std::vector<float>{1, 2}.data()));
  bytes[6] = 4;
  ExpectInvalid(ParseNpy(bytes), "unsupported format version 4.0");
  bytes[6] = 1;
  bytes[7] = 1;
  ExpectInvalid(ParseNpy(bytes), "unsupported format version 1.1");
}

TEST(NpyTest, RejectsFortranOrder) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(2, 2)", true), std::string(16, 0))),
                "fortran order is not supported");
}

TEST(NpyTest, RejectsBigEndian) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict(">f4", "(2, 2)"), std::string(16, 0))),
                "big-endian dtype '>f4' is not supported");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict(">i8", "(2,)"), std::string(16, 0))),
                "big-endian");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict(">U2", "(2,)"), std::string(16, 0))),
                "big-endian");
}

TEST(NpyTest, RejectsObjectDType) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("|O", "(2,)"), std::string(16, 0))),
                "object dtype '|O'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("|O8", "(2,)"), std::string(16, 0))),
                "object dtype");
}

TEST(NpyTest, RejectsUnsupportedDTypes) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f2", "(8,)"), std::string(16, 0))),
                "unsupported dtype '<f2'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<c8", "(2,)"), std::string(16, 0))),
                "unsupported dtype '<c8'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("|S4", "(4,)"), std::string(16, 0))),
                "unsupported dtype '|S4'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("|f4", "(4,)"), std::string(16, 0))),
                "only valid for 1-byte types");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<U0", "(4,)"), "")), "unicode dtype '<U0'");
  ExpectInvalid(
      ParseNpy(NpyWithHeader(
          "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (2,), }", std::string(8, 0))),
      "structured dtypes");
}

TEST(NpyTest, RejectsShapeDataMismatch) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(2, 3)"), std::string(20, 0))),
                "data is 20 bytes but 'shape' (2, 3) of <f4 needs 24 bytes (truncated)");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(2, 3)"), std::string(28, 0))),
                "(trailing bytes)");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f8", "()"), std::string(4, 0))), "needs 8 bytes");
}

TEST(NpyTest, RejectsOverflowingAndNegativeShapes) {
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(4294967296, 4294967296)"), "")),
                "overflows int64");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f8", "(2305843009213693952,)"), "")),
                "overflows int64");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(99999999999999999999,)"), "")),
                "overflows int64");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(0, 4294967296, 4294967296)"), "")),
                "overflows int64");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(-1, 3)"), "")), "negative dimension");
  // Empty arrays with large (but not overflowing) extents are fine.
  EXPECT_TRUE(ParseNpy(NpyWithHeader(Dict("<f4", "(0, 1000000000000)"), "")).ok());
}

TEST(NpyTest, RejectsMalformedHeaders) {
  const std::string data(16, 0);
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4', 'shape': (4,), }", data)),
                "missing key 'fortran_order'");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'fortran_order': False, 'shape': (4,), }", data)),
                "missing key 'descr'");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4', 'fortran_order': False}", data)),
                "missing key 'shape'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(4,)") + "x", data)), "unexpected characters");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4, 'fortran_order': False}", data)),
                "malformed header");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4', 'fortran_order': False, "
                                       "'shape': (4,), 'extra': 1}",
                                       data)),
                "malformed header");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, "
                                       "'shape': (4,)}",
                                       data)),
                "duplicate key 'descr'");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "(4)"), data)), "must be a tuple");
  ExpectInvalid(ParseNpy(NpyWithHeader(Dict("<f4", "[4]"), data)), "unexpected list value");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f4', 'fortran_order': 0, 'shape': (4,)}", data)),
                "malformed header");
  ExpectInvalid(ParseNpy(NpyWithHeader("['descr', '<f4']", data)), "expected '{'");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': '<f\\4', 'fortran_order': False, 'shape': (4,)}",
                                       data)),
                "escape sequences");
  ExpectInvalid(ParseNpy(NpyWithHeader("{'descr': 4, 'fortran_order': False, 'shape': (4,)}",
                                       data)),
                "malformed header");
}

}  // namespace
}  // namespace gaia
