// The tfjs weights loader: hand-built manifests and shards (every dtype and quantization, shards
// concatenated across a tensor boundary), each malformed field's error, and the real face-api
// files of kDefaultFaceModelsDir.
#include "core/face/tfjs_weights.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/face/face_analysis.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string Floats(std::initializer_list<float> values) {
  std::string bytes(values.size() * 4, '\0');
  std::memcpy(bytes.data(), values.begin(), bytes.size());
  return bytes;
}

std::string Int32s(std::initializer_list<int32_t> values) {
  std::string bytes(values.size() * 4, '\0');
  std::memcpy(bytes.data(), values.begin(), bytes.size());
  return bytes;
}

TfjsShardReader Shards(std::map<std::string, std::string> files) {
  return [files = std::move(files)](const std::string& path) -> absl::StatusOr<std::string> {
    const auto it = files.find(path);
    if (it == files.end()) return absl::NotFoundError("no shard " + path);
    return it->second;
  };
}

absl::StatusOr<TfjsWeights> Parse(const std::string& manifest, std::map<std::string, std::string> files) {
  return ParseTfjsWeights("m.json", manifest, Shards(std::move(files)));
}

TEST(TfjsWeights, DecodesEveryDtypeAndQuantizationAcrossConcatenatedShards) {
  const std::string manifest = R"([{"paths": ["a.bin", "b.bin"], "weights": [
      {"name": "f", "shape": [2, 2], "dtype": "float32"},
      {"name": "q8", "shape": [3], "dtype": "float32", "quantization": {"dtype": "uint8", "scale": 0.5, "min": -1}},
      {"name": "i", "shape": [], "dtype": "int32"},
      {"name": "qi", "shape": [4], "dtype": "int32", "quantization": {"dtype": "uint8", "scale": 0.5, "min": -1.5}},
      {"name": "b", "shape": [2], "dtype": "bool"}]},
    {"paths": ["c.bin"], "weights": [
      {"name": "q16", "shape": [2], "dtype": "float32", "quantization": {"dtype": "uint16", "scale": 0.25, "min": 2}},
      {"name": "h", "shape": [2], "dtype": "float32", "quantization": {"dtype": "float16"}}]}])";
  // Group 1: 16 bytes of f, 3 of q8, 4 of i, 4 of qi, 2 of b = 29 bytes, split inside q8.
  const std::string group1 = Floats({1.5f, -2.0f, 0.25f, 1e-3f}) + std::string("\x00\x03\xff", 3) + Int32s({-7}) +
                             std::string("\x00\x01\x04\x05", 4) + std::string("\x00\x02", 2);
  // Group 2: uint16 codes 4 and 65535; halves 0x3c00 (1.0) and 0xc100 (−2.5).
  const std::string group2 = std::string("\x04\x00\xff\xff", 4) + std::string("\x00\x3c\x00\xc1", 4);
  absl::StatusOr<TfjsWeights> w =
      Parse(manifest, {{"a.bin", group1.substr(0, 18)}, {"b.bin", group1.substr(18)}, {"c.bin", group2}});
  ASSERT_TRUE(w.ok()) << w.status();
  const auto& t = w->tensors();
  EXPECT_EQ(t.at("f").floats, (std::vector<float>{1.5f, -2.0f, 0.25f, 1e-3f}));
  EXPECT_EQ(t.at("f").shape, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(t.at("q8").floats, (std::vector<float>{-1.0f, 0.5f, 126.5f}));  // q·0.5 − 1
  EXPECT_EQ(t.at("i").ints, (std::vector<int32_t>{-7}));
  EXPECT_TRUE(t.at("i").shape.empty());
  // Math.round(q·0.5 − 1.5) for q = 0, 1, 4, 5: round(−1.5) = −1, round(−1) = −1, round(0.5) = 1, round(1) = 1.
  EXPECT_EQ(t.at("qi").ints, (std::vector<int32_t>{-1, -1, 1, 1}));
  EXPECT_EQ(t.at("b").ints, (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(t.at("q16").floats, (std::vector<float>{3.0f, 65535 * 0.25f + 2}));
  EXPECT_EQ(t.at("h").floats, (std::vector<float>{1.0f, -2.5f}));
}

TEST(TfjsWeights, Uint8QuantizationRoundsTheDoubleToFloatAsJavaScriptDoes) {
  // Float32Array stores q·scale + min computed in double, product and sum each rounded (no fused
  // multiply-add in JavaScript, so none here: `volatile` keeps the compiler from fusing them); a
  // float-only evaluation differs.
  const double scale = 0.004853619781194949, min = -0.5872879935245888;
  const std::string manifest = R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [256], "dtype": "float32",
      "quantization": {"dtype": "uint8", "scale": 0.004853619781194949, "min": -0.5872879935245888}}]}])";
  std::string codes(256, '\0');
  for (int q = 0; q < 256; ++q) codes[q] = static_cast<char>(q);
  absl::StatusOr<TfjsWeights> w = Parse(manifest, {{"a.bin", codes}});
  ASSERT_TRUE(w.ok()) << w.status();
  int float_only_differs = 0;
  for (int q = 0; q < 256; ++q) {
    volatile double product = q * scale;
    EXPECT_EQ(w->tensors().at("w").floats[q], static_cast<float>(product + min)) << q;
    float_only_differs += static_cast<float>(q) * static_cast<float>(scale) + static_cast<float>(min) !=
                          static_cast<float>(q * scale + min);
  }
  EXPECT_GT(float_only_differs, 0) << "the case does not tell double from float arithmetic";
}

TEST(TfjsWeights, FloatsChecksDtypeAndShapeAndNamesTheTensor) {
  absl::StatusOr<TfjsWeights> w = Parse(
      R"([{"paths": ["a.bin"], "weights": [{"name": "x/w", "shape": [2], "dtype": "float32"},
                                           {"name": "x/i", "shape": [1], "dtype": "int32"}]}])",
      {{"a.bin", Floats({1, 2}) + Int32s({3})}});
  ASSERT_TRUE(w.ok()) << w.status();
  ASSERT_TRUE(w->Floats("x/w", {2}).ok());
  EXPECT_EQ(*w->Floats("x/w", {2}).value(), (std::vector<float>{1, 2}));
  const absl::Status shape = w->Floats("x/w", {1, 2}).status();
  EXPECT_EQ(shape.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(shape.message(), HasSubstr("tfjs weights 'm.json': tensor 'x/w' is float32 [2], expected float32 [1, 2]"));
  EXPECT_THAT(w->Floats("x/i", {1}).status().message(), HasSubstr("'x/i' is int32 [1]"));
  const absl::Status missing = w->Floats("x/nope", {2}).status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("no tensor 'x/nope'"));
}

struct BadCase {
  std::string manifest;
  std::string shard;
  std::string message;
};

TEST(TfjsWeights, MalformedManifestsAndShardsGiveErrorsNamingFileAndTensor) {
  const std::string ok_weight = R"({"name": "w", "shape": [2], "dtype": "float32"})";
  const std::vector<BadCase> cases = {
      {"not json", "", "the manifest is not valid JSON"},
      {R"({"paths": []})", "", "not a JSON list of weight groups"},
      {"[3]", "", "group 0 is not an object"},
      {R"([{"weights": []}])", "", "group 0 has no non-empty 'paths' list"},
      {R"([{"paths": ["a.bin"]}])", "", "group 0 has no 'weights' list"},
      {R"([{"paths": [1], "weights": []}])", "", "'paths' holds a non-string 1"},
      {R"([{"paths": ["../a.bin"], "weights": []}])", "", "shard path '../a.bin' is not a relative name"},
      {R"([{"paths": ["/etc/a.bin"], "weights": []}])", "", "shard path '/etc/a.bin' is not a relative name"},
      {R"([{"paths": ["a.bin"], "weights": [{"shape": [2], "dtype": "float32"}]}])", "",
       "weights entry 0 has no non-empty string 'name'"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "dtype": "float32"}]}])", "", "tensor 'w': no 'shape'"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [2, -1], "dtype": "float32"}]}])", "",
       "tensor 'w': 'shape' [2,-1] is not a list of integers"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [1,1,1,1,1,1,1,1,1], "dtype": "float32"}]}])", "",
       "tensor 'w': rank 9 exceeds 8"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [17179869184, 17179869184], "dtype": "float32"}]}])",
       "", "has more than 17179869184 values"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [2], "dtype": "string"}]}])", "",
       "tensor 'w': unsupported dtype \"string\""},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [2], "dtype": "float32",
           "quantization": {"dtype": "int4", "scale": 1, "min": 0}}]}])", "", "unsupported quantization dtype 'int4'"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [2], "dtype": "float32",
           "quantization": {"dtype": "uint8", "scale": 1}}]}])", "", "quantization 'min' is missing"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [2], "dtype": "bool",
           "quantization": {"dtype": "uint8", "scale": 1, "min": 0}}]}])", "", "a bool tensor cannot be quantized"},
      {R"([{"paths": ["a.bin"], "weights": [)" + ok_weight + "," + ok_weight + "]}]", "", "tensor 'w': appears twice"},
      {R"([{"paths": ["a.bin"], "weights": [)" + ok_weight + "]}]", std::string(6, '\0'),
       "tensor 'w': the shards a.bin hold 6 bytes of the 8 needed"},
      {R"([{"paths": ["a.bin"], "weights": [)" + ok_weight + "]}]", std::string(9, '\0'),
       "the shards a.bin hold 9 bytes, the manifest's weights need 8"},
      {R"([{"paths": ["a.bin"], "weights": [)" + ok_weight + "]}]", Floats({1.0f, std::nanf("")}),
       "tensor 'w': value 1 is not finite"},
      {R"([{"paths": ["a.bin"], "weights": [{"name": "w", "shape": [1], "dtype": "int32",
           "quantization": {"dtype": "uint8", "scale": 1e308, "min": 0}}]}])", "\xff", "tensor 'w': value 0 is not finite"},
  };
  for (const BadCase& c : cases) {
    const absl::Status s = Parse(c.manifest, {{"a.bin", c.shard}}).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.manifest;
    EXPECT_THAT(s.message(), HasSubstr("tfjs weights 'm.json': ")) << c.manifest;
    EXPECT_THAT(s.message(), HasSubstr(c.message)) << c.manifest;
  }
}

TEST(TfjsWeights, LoadNamesTheMissingManifestOrShard) {
  const std::filesystem::path dir = ScratchDir();
  const absl::Status no_manifest = LoadTfjsWeights(dir.string(), "net").status();
  EXPECT_EQ(no_manifest.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(no_manifest.message(), HasSubstr((dir / "net-weights_manifest.json").string()));
  std::ofstream(dir / "net-weights_manifest.json")
      << R"([{"paths": ["net.bin"], "weights": [{"name": "w", "shape": [1], "dtype": "float32"}]}])";
  const absl::Status no_shard = LoadTfjsWeights(dir.string(), "net").status();
  EXPECT_EQ(no_shard.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(no_shard.message(), HasSubstr((dir / "net.bin").string()));
  EXPECT_THAT(no_shard.message(), HasSubstr("a shard of '" + (dir / "net-weights_manifest.json").string() + "'"));
  std::ofstream(dir / "net.bin", std::ios::binary) << Floats({0.5f});
  absl::StatusOr<TfjsWeights> w = LoadTfjsWeights(dir.string(), "net");
  ASSERT_TRUE(w.ok()) << w.status();
  EXPECT_EQ(w->tensors().at("w").floats, std::vector<float>{0.5f});
}

// The installed face-api files (deploy/fetch-face-models.sh): the tensor counts of
// /work/shared/reference/faces.md, and every uint8-quantized value on its manifest's grid.
TEST(TfjsWeights, LoadsTheInstalledFaceApiNets) {
  absl::StatusOr<TfjsWeights> ssd = LoadTfjsWeights(kDefaultFaceModelsDir, kFaceDetectorModel);
  ASSERT_TRUE(ssd.ok()) << ssd.status();
  EXPECT_EQ(ssd->tensors().size(), 151u);
  ASSERT_TRUE(ssd->Floats("Output/extra_dim", {1, 5118, 4}).ok());
  EXPECT_EQ(ssd->tensors().at("Postprocessor/stack/1").ints, std::vector<int32_t>{5118});
  absl::StatusOr<TfjsWeights> landmarks = LoadTfjsWeights(kDefaultFaceModelsDir, kFaceLandmarkModel);
  ASSERT_TRUE(landmarks.ok()) << landmarks.status();
  EXPECT_EQ(landmarks->tensors().size(), 49u);
  absl::StatusOr<const std::vector<float>*> bias = landmarks->Floats("fc/bias", {136});
  ASSERT_TRUE(bias.ok()) << bias.status();
  // fc/bias: uint8 with scale 0.0025084222648658005, min 0.07683877646923065.
  for (const float v : **bias) {
    const double q = (v - 0.07683877646923065) / 0.0025084222648658005;
    EXPECT_NEAR(q, std::round(q), 1e-3);
    EXPECT_GE(q, -1e-3);
    EXPECT_LE(q, 255 + 1e-3);
  }
}

}  // namespace
}  // namespace gaia
