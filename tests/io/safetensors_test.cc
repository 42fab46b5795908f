// Tests of the safetensors parser: round trips, F16/BF16 conversion, metadata, and rejection
// (with a message naming the field) of every malformed-header class the reference reader rejects.
#include "core/io/safetensors.h"

#include <cstring>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string File(const std::string& header, const std::string& data) {
  std::string out(8, '\0');
  const uint64_t n = header.size();
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((n >> (8 * i)) & 0xff);
  return out + header + data;
}

absl::StatusOr<Safetensors> Parse(const std::string& bytes) {
  return ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
}

std::string ErrorOf(const std::string& bytes) {
  auto st = Parse(bytes);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(st.status().message());
}

TEST(Safetensors, RoundTripsF32TensorsAndMetadata) {
  const std::string bytes = SerializeSafetensors(
      {{"a.weight", {{2, 3}, {1, 2, 3, 4, 5, 6}}}, {"b", {{}, {7.5f}}}, {"empty", {{0, 4}, {}}}},
      {{"img_resolution", "256"}, {"note", "x"}});
  EXPECT_EQ((bytes.size() - 8 - (2 * 3 + 1) * 4) % 8, 0u);  // header padded to 8
  auto st = Parse(bytes);
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->tensors().size(), 3u);
  EXPECT_EQ(st->metadata().at("note"), "x");
  EXPECT_EQ(*st->MetadataInt("img_resolution", 0, 4, 4096), 256);
  EXPECT_EQ(*st->MetadataInt("absent", 9, 0, 10), 9);
  EXPECT_THAT(std::string(st->MetadataInt("note", 0, 0, 10).status().message()), HasSubstr("'note'"));
  EXPECT_EQ(*st->ReadFloats("a.weight", {2, -1}), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(*st->ReadFloats("b", {}), (std::vector<float>{7.5f}));
  EXPECT_TRUE(st->ReadFloats("empty", {0, 4})->empty());
  EXPECT_THAT(std::string(st->ReadFloats("a.weight", {3, 2}).status().message()),
              HasSubstr("tensor 'a.weight': expected shape [3, 2] F32/F16/BF16, got [2, 3] F32"));
  EXPECT_EQ(st->ReadFloats("missing", {1}).status().code(), absl::StatusCode::kNotFound);
}

TEST(Safetensors, ConvertsF16AndBf16Exactly) {
  // F16: 1.0 (0x3c00), -2.5 (0xc100), 65504 (0x7bff), smallest subnormal 2^-24 (0x0001).
  const uint16_t half[] = {0x3c00, 0xc100, 0x7bff, 0x0001};
  // BF16: 1.0 (0x3f80), -0.15625 (0xbe20).
  const uint16_t bf[] = {0x3f80, 0xbe20};
  std::string data(reinterpret_cast<const char*>(half), 8);
  data.append(reinterpret_cast<const char*>(bf), 4);
  const std::string header =
      R"({"h":{"dtype":"F16","shape":[4],"data_offsets":[0,8]},"b":{"dtype":"BF16","shape":[2],"data_offsets":[8,12]}})";
  auto st = Parse(File(header, data));
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(*st->ReadFloats("h", {4}), (std::vector<float>{1.0f, -2.5f, 65504.0f, 0x1.0p-24f}));
  EXPECT_EQ(*st->ReadFloats("b", {2}), (std::vector<float>{1.0f, -0.15625f}));
}

TEST(Safetensors, RejectsNonFiniteValuesByIndex) {
  const uint16_t half[] = {0x3c00, 0x7c00};  // 1, +inf
  auto st = Parse(File(R"({"h":{"dtype":"F16","shape":[2],"data_offsets":[0,4]}})", std::string(reinterpret_cast<const char*>(half), 4)));
  ASSERT_TRUE(st.ok());
  EXPECT_THAT(std::string(st->ReadFloats("h", {2}).status().message()), HasSubstr("non-finite value at flat index 1"));
}

TEST(Safetensors, RejectsMalformedFilesNamingTheField) {
  const std::string four(4, '\0');
  auto entry = [](const std::string& body) { return "{\"t\":" + body + "}"; };
  EXPECT_THAT(ErrorOf("abc"), HasSubstr("shorter than the 8-byte header length"));
  EXPECT_THAT(ErrorOf(std::string("\xff\xff\xff\xff\x00\x00\x00\x00", 8)), HasSubstr("header length 4294967295 > 100000000"));
  EXPECT_THAT(ErrorOf(std::string("\x10\x00\x00\x00\x00\x00\x00\x00{}", 10)), HasSubstr("runs past the end"));
  EXPECT_THAT(ErrorOf(File("{\"t\":", "")), HasSubstr("not valid JSON"));
  EXPECT_THAT(ErrorOf(File("[1,2]", "")), HasSubstr("must be a JSON object"));
  EXPECT_THAT(ErrorOf(File(R"({"t":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},"t":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                           four + four)),
              HasSubstr("duplicate key 't'"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F33","shape":[1],"data_offsets":[0,4]})"), four)), HasSubstr("tensor 't': unsupported dtype 'F33'"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[-1],"data_offsets":[0,4]})"), four)), HasSubstr("tensor 't': shape entry must be a non-negative integer"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1.5],"data_offsets":[0,4]})"), four)), HasSubstr("shape entry"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[2],"data_offsets":[0,4]})"), four)), HasSubstr("hold 4 bytes, shape [2] F32 needs 8"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[4294967296,4294967296,4294967296],"data_offsets":[0,4]})"), four)), HasSubstr("needs more"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1],"data_offsets":[4,0]})"), four)), HasSubstr("end 0 < begin 4"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1],"data_offsets":[0]})"), four)), HasSubstr("'data_offsets' must be [begin, end]"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1]})"), four)), HasSubstr("'data_offsets' must be [begin, end]"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"shape":[1],"data_offsets":[0,4]})"), four)), HasSubstr("missing string 'dtype'"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1],"data_offsets":[0,4],"x":1})"), four)), HasSubstr("unknown field 'x'"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1],"data_offsets":[4,8]})"), four + four)), HasSubstr("gap or overlap at byte 0"));
  EXPECT_THAT(ErrorOf(File(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", four + four)),
              HasSubstr("gap or overlap"));
  EXPECT_THAT(ErrorOf(File(entry(R"({"dtype":"F32","shape":[1],"data_offsets":[0,4]})"), four + "x")), HasSubstr("cover 4 bytes but the buffer after the header holds 5"));
  EXPECT_THAT(ErrorOf(File(R"({"__metadata__":{"k":1}})", "")), HasSubstr("__metadata__ 'k' must be a string"));
  EXPECT_THAT(ErrorOf(File(R"({"__metadata__":[1]})", "")), HasSubstr("__metadata__ must be an object"));
  EXPECT_THAT(ErrorOf(File(R"({"t":[[[[1]]]]})", "")), HasSubstr("nests deeper"));
  EXPECT_THAT(ErrorOf(File("{\"t\":\"\xff\"}", "")), HasSubstr("not valid JSON"));
}

TEST(Safetensors, LoadNamesThePath) {
  auto st = LoadSafetensors("/nonexistent/model.safetensors");
  EXPECT_EQ(st.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(st.status().message()), HasSubstr("/nonexistent/model.safetensors"));
}

}  // namespace
}  // namespace gaia
