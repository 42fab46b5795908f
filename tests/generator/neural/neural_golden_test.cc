// File: neural_golden_test.cc
//
// Golden tests of the neural generator against the clean-room PyTorch reference
// (tests/reference/stylegan2_reference.py, written from stylegan2.md), run here through
// /usr/bin/python3 with OMP_NUM_THREADS=2 (a missing python or torch fails the test):
//
//   LayersMatchTorch        full channel counts: mapping (8 layers, c 25), conv1 512→512, conv0
//                           512→512 and 128→64 (deconv, FIR), a clamped conv1, ToRGB 512→23,
//                           upsample2d; both conv backends; intermediates compared too
//   TwoBranchMatchesTorch   whole two-branch generators at T=32 (expression none / full / fork,
//                           β and camera conditioning, truncation, clamp), both backends, through
//                           the Generator interface; plus determinism over thread counts and a
//                           negative control (a 1e-3 change of one noise strength is caught)
//   ConvertedStateDictMatchesTorch   tools/convert_stylegan_checkpoint.py on checkpoint-style
//                           state_dicts of the reference (foreign prefix, fp16 tensors, GGHead
//                           buffers, an unrelated key), identity-only and two-branch fork
//   AgoraConditionedLayersMatchTorch   AGORA's condition input (bilinear resize + std
//                           normalisation) and conv0 / conv1 at 512+3 → 512 channels, both backends
//   AgoraMatchesTorch       AGORA's DGGHEAD generator at T=32 from a state_dict under AGORA's key
//                           names, through `convert_stylegan_checkpoint.py --layout agora` (mask
//                           from a .npy and from the _deform_mask buffer): the UV displacement
//                           D(β), w_s, Ā and the masked δA, both backends; missing head rejected
//   AgoraDisplacementFromHeadMatchesLbsShapedMesh   D(β) from the procedural head's own UV
//                           bindings against its LBS v_shaped at zero pose, interpolated per texel
//
// Tolerance, per channel c of each HWC tensor (all channels of a pixel contiguous; a vector is one
// channel): max|Δ_c| ≤ 2e-5·max|ref_c|, so an error confined to a small channel (opacity, scale,
// rotation of the attribute maps) is not hidden by a large one (measured ≤ 6.4e-6). The negative
// control (a 1e-3 change of one noise strength) must land ≥ 10× above it (measured 29×). The
// D(β)-vs-LBS check compares with a float difference of positions, not torch, and keeps 1e-4.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/attributes/attribute_maps.h"
#include "core/generator/neural/condition_maps.h"
#include "core/generator/neural/conv_onednn.h"
#include "core/generator/neural/neural_generator.h"
#include "core/generator/neural/random_weights.h"
#include "core/generator/neural/upfirdn.h"
#include "core/generator/neural/uv_displacement.h"
#include "core/head/head_model_source.h"
#include "core/head/lbs.h"
#include "core/uv/uv_bindings.h"
#include "core/util/parallel.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

constexpr double kRelTolerance = 2e-5;
// AgoraDisplacementFromHeadMatchesLbsShapedMesh compares with a float difference of positions.
constexpr double kLbsDifferenceTolerance = 1e-4;

std::string RunReference(const std::string& what, const std::filesystem::path& dir) {
  const CommandResult r = RunCommand(std::string("OMP_NUM_THREADS=2 ") + GAIA_PYTHON,
                                     std::string(GAIA_SOURCE_DIR) + "/tests/reference/stylegan2_golden.py " + what +
                                         " --out " + dir.string());
  return r.exit_code == 0 ? "" : "reference failed (python3 with torch is required): " + r.output;
}

struct ChannelError {
  double relative = 0;  // max over channels c of max|Δ_c| / max|ref_c|
  int channel = 0;      // the channel that gives it
};

// `got` and `want` hold HWC values with `channels` channels (innermost).
ChannelError MaxChannelRelError(const float* got, const std::vector<float>& want, int channels) {
  std::vector<double> max_diff(channels, 0.0), max_ref(channels, 0.0);
  for (size_t i = 0; i < want.size(); ++i) {
    const size_t c = i % static_cast<size_t>(channels);
    max_diff[c] = std::max(max_diff[c], std::abs(static_cast<double>(got[i]) - want[i]));
    max_ref[c] = std::max(max_ref[c], std::abs(static_cast<double>(want[i])));
  }
  ChannelError worst;
  for (int c = 0; c < channels; ++c) {
    const double e = max_diff[c] / std::max(max_ref[c], 1e-30);
    if (e > worst.relative) worst = {e, c};
  }
  return worst;
}

std::vector<float> Read(const Safetensors& st, const std::string& name) {
  auto t = st.Get(name);
  EXPECT_TRUE(t.ok()) << name;
  if (!t.ok()) return {};
  std::vector<int64_t> shape = (*t)->shape;
  auto v = st.ReadFloats(name, shape);
  EXPECT_TRUE(v.ok()) << v.status();
  return v.ok() ? *v : std::vector<float>{};
}

#define EXPECT_CLOSE_TO(got, want, channels, tolerance, what)                                       \
  do {                                                                                               \
    const ChannelError e_ = MaxChannelRelError(got, want, channels);                                 \
    std::printf("  %-44s max rel err %.3g (channel %d of %d)\n", std::string(what).c_str(), e_.relative, \
                e_.channel, channels);                                                               \
    EXPECT_LE(e_.relative, tolerance) << what << ", channel " << e_.channel;                         \
  } while (false)
#define EXPECT_CLOSE(got, want, channels, what) EXPECT_CLOSE_TO(got, want, channels, kRelTolerance, what)

std::vector<std::shared_ptr<const ConvBackend>> Backends() {
  return {std::shared_ptr<const ConvBackend>(NewReferenceConvBackend()),
          std::shared_ptr<const ConvBackend>(NewOneDnnConvBackend())};
}

TEST(NeuralGolden, LayersMatchTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("layers", dir), "");
  auto weights = LoadSafetensors((dir / "layers.safetensors").string());
  auto io = LoadSafetensors((dir / "layers.io.safetensors").string());
  ASSERT_TRUE(weights.ok() && io.ok());

  auto mapping = MappingNetwork::Load(*weights, "mapping", 512);
  ASSERT_TRUE(mapping.ok()) << mapping.status();
  EXPECT_EQ(mapping->num_layers(), 8);
  std::vector<float> w(512), scratch;
  mapping->Map(Read(*io, "mapping.z"), Read(*io, "mapping.c"), 0.7f, w, scratch);
  EXPECT_CLOSE(w.data(), Read(*io, "mapping.w"), 1, "mapping (8 fc, c 25, psi 0.7)");

  struct Case { const char* name; int cin, res, up; std::optional<float> clamp; };
  for (const Case& c : {Case{"conv1_512", 512, 16, 1, {}}, Case{"conv0_512", 512, 16, 2, {}},
                        Case{"conv0_128", 128, 64, 2, {}}, Case{"conv1_clamp", 64, 32, 1, 0.5f}}) {
    auto layer = SynthesisLayer::Load(*weights, c.name, c.cin, c.res, c.up, c.clamp);
    ASSERT_TRUE(layer.ok()) << layer.status();
    const std::vector<float> x = Read(*io, std::string(c.name) + ".x");
    const std::vector<float> ws = Read(*io, std::string(c.name) + ".w");
    for (const auto& backend : Backends()) {
      const std::string tag = std::string(c.name) + " " + std::string(backend->name());
      ModulatedLayerState state = layer->NewState(*backend);
      const ConvShape s = layer->conv_shape();
      std::vector<float> deconv(static_cast<size_t>(s.out_h()) * s.out_w() * s.cout);
      std::vector<float> fir_tmp(deconv.size()), y(static_cast<size_t>(c.res) * c.res * s.cout);
      layer->Modulate(ws.data(), state);
      if (c.up == 2) {
        state.conv->Run(x.data(), state.weight.data(), deconv.data(), nullptr);
        EXPECT_CLOSE(deconv.data(), Read(*io, std::string(c.name) + ".deconv"), s.cout, tag + " deconv");
        FirAfterDeconv(deconv.data(), c.res / 2, c.res / 2, s.cout, fir_tmp.data(), y.data(), nullptr);
      } else {
        state.conv->Run(x.data(), state.weight.data(), y.data(), nullptr);
      }
      EXPECT_CLOSE(y.data(), Read(*io, std::string(c.name) + ".conv"), s.cout, tag + " conv");
      ThreadPool pool(2);
      layer->Forward(ws.data(), x.data(), state, deconv.data(), fir_tmp.data(), y.data(), &pool);
      EXPECT_CLOSE(y.data(), Read(*io, std::string(c.name) + ".y"), s.cout, tag + " output");
    }
  }

  auto rgb = ToRgbLayer::Load(*weights, "torgb", 512, {});
  ASSERT_TRUE(rgb.ok()) << rgb.status();
  ModulatedLayerState state = rgb->NewState();
  std::vector<float> y(8 * 8 * 23);
  rgb->Forward(Read(*io, "torgb.w").data(), Read(*io, "torgb.x").data(), 64, state, y.data(), false, nullptr);
  EXPECT_CLOSE(y.data(), Read(*io, "torgb.y"), 23, "torgb 512->23");
  std::vector<float> up(16 * 16 * 23);
  Upsample2d(Read(*io, "upsample.x").data(), 8, 8, 23, up.data(), nullptr);
  EXPECT_CLOSE(up.data(), Read(*io, "upsample.y"), 23, "upsample2d");
}

struct E2eCase {
  std::unique_ptr<NeuralGenerator> generator;
  IdentitySpec spec;
  std::vector<float> cond;
};

E2eCase LoadCase(const Safetensors& weights, const Safetensors& io, std::shared_ptr<const ConvBackend> backend) {
  E2eCase c;
  auto g = NeuralGenerator::Load(
      weights, {.n_shape = 0, .backend = std::move(backend), .uv_displacement = nullptr, .head = nullptr});
  EXPECT_TRUE(g.ok()) << g.status();
  if (!g.ok()) return c;
  c.generator = std::move(*g);
  c.spec.z = Read(io, "z");
  c.spec.beta = Read(io, "beta");
  const std::vector<float> camera = Read(io, "camera");
  std::copy(camera.begin(), camera.end(), c.spec.camera.begin());
  c.spec.truncation = Read(io, "psi")[0];
  if (io.Has("cond")) c.cond = Read(io, "cond");
  return c;
}

void RunExpression(const NeuralGenerator& g, std::shared_ptr<const GeneratedIdentity> id, const std::vector<float>& cond,
                   AttributeMaps& delta, ThreadPool* pool) {
  auto branch = g.NewExpressionBranch(std::move(id));
  ExpressionInput in;
  in.expr = std::span<const float>(cond.data(), 50);
  std::copy_n(cond.begin() + 50, 3, in.jaw_pose.begin());
  std::copy_n(cond.begin() + 53, 2, in.eyelids.begin());
  in.pool = pool;
  branch->Generate(in, delta);
}

TEST(NeuralGolden, TwoBranchMatchesTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("e2e", dir), "");
  ThreadPool pool(2);
  for (const std::string mode : {"none", "full", "fork"}) {
    auto weights = LoadSafetensors((dir / ("e2e_" + mode + ".safetensors")).string());
    auto io = LoadSafetensors((dir / ("e2e_" + mode + ".io.safetensors")).string());
    ASSERT_TRUE(weights.ok() && io.ok());
    for (const auto& backend : Backends()) {
      const std::string tag = mode + " " + std::string(backend->name());
      E2eCase c = LoadCase(*weights, *io, backend);
      ASSERT_NE(c.generator, nullptr);
      EXPECT_EQ(c.generator->resolution(), 32);
      auto id = c.generator->GenerateIdentity(c.spec, &pool);
      ASSERT_TRUE(id.ok()) << id.status();
      EXPECT_CLOSE(id->w_s.data(), Read(*io, "w"), 1, tag + " w_s");
      EXPECT_CLOSE(id->maps.values.data(), Read(*io, "maps"), kAttrChannels, tag + " identity maps");
      auto shared = std::make_shared<const GeneratedIdentity>(*id);
      if (mode != "none") {
        AttributeMaps delta;
        RunExpression(*c.generator, shared, c.cond, delta, &pool);
        EXPECT_CLOSE(delta.values.data(), Read(*io, "delta"), kAttrChannels, tag + " expression offsets");
      }
      // Determinism: the same spec with no pool (one thread of ours) gives the same bits.
      auto again = c.generator->GenerateIdentity(c.spec, nullptr);
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(again->maps.values, id->maps.values) << tag;
      EXPECT_EQ(again->w_s, id->w_s) << tag;
    }
  }
}

TEST(NeuralGolden, ToleranceCatchesAOneInAThousandWeightChange) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("e2e", dir), "");
  auto weights = LoadSafetensors((dir / "e2e_none.safetensors").string());
  auto io = LoadSafetensors((dir / "e2e_none.io.safetensors").string());
  ASSERT_TRUE(weights.ok() && io.ok());
  std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> tensors;
  for (const auto& [name, t] : weights->tensors()) tensors[name] = {t.shape, *weights->ReadFloats(name, t.shape)};
  tensors["synthesis.b16.conv1.noise_strength"].second[0] *= 1.001f;
  const std::string bytes = SerializeSafetensors(tensors, weights->metadata());
  auto changed = ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  ASSERT_TRUE(changed.ok()) << changed.status();
  E2eCase c = LoadCase(*changed, *io, std::shared_ptr<const ConvBackend>(NewReferenceConvBackend()));
  ASSERT_NE(c.generator, nullptr);
  auto id = c.generator->GenerateIdentity(c.spec, nullptr);
  ASSERT_TRUE(id.ok());
  const ChannelError e = MaxChannelRelError(id->maps.values.data(), Read(*io, "maps"), kAttrChannels);
  std::printf("  negative control: max rel err %.3g (channel %d), %.1f× the tolerance\n", e.relative, e.channel,
              e.relative / kRelTolerance);
  EXPECT_GE(e.relative, 10 * kRelTolerance);
}

TEST(NeuralGolden, ConvertedStateDictMatchesTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("convert", dir), "");
  const std::string converter = std::string(GAIA_SOURCE_DIR) + "/tools/convert_stylegan_checkpoint.py ";
  const std::string common = " --beta-dim 10 --gghead-quaternion-permutation 0";
  struct Case { std::string mode, args; };
  for (const Case& c : {Case{"none", common}, Case{"fork", common + " --layout two-branch --expression fork "
                                                              "--fork-resolution 8 --conv-clamp 2.0"}}) {
    const std::string out = (dir / (c.mode + ".safetensors")).string();
    const CommandResult r = RunCommand(GAIA_PYTHON, converter + (dir / ("convert_" + c.mode + ".pt")).string() + " " +
                                                        out + c.args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("dropped: discriminator_ema.step"), std::string::npos) << r.output;
    auto weights = LoadSafetensors(out);
    auto io = LoadSafetensors((dir / ("convert_" + c.mode + ".io.safetensors")).string());
    ASSERT_TRUE(weights.ok() && io.ok());
    EXPECT_TRUE(weights->Has("gghead._uv_grid") && weights->Has("gghead._flame_vertices"));
    E2eCase e = LoadCase(*weights, *io, std::shared_ptr<const ConvBackend>(NewOneDnnConvBackend()));
    ASSERT_NE(e.generator, nullptr);
    auto id = e.generator->GenerateIdentity(e.spec, nullptr);
    ASSERT_TRUE(id.ok()) << id.status();
    EXPECT_CLOSE(id->maps.values.data(), Read(*io, "maps"), kAttrChannels, "converted " + c.mode + " identity maps");
    if (c.mode == "fork") {
      AttributeMaps delta;
      RunExpression(*e.generator, std::make_shared<const GeneratedIdentity>(*id), e.cond, delta, nullptr);
      EXPECT_CLOSE(delta.values.data(), Read(*io, "delta"), kAttrChannels, "converted fork expression offsets");
    }
  }
}

TEST(NeuralGolden, AgoraConditionedLayersMatchTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("agora", dir), "");
  auto weights = LoadSafetensors((dir / "agora_layers.safetensors").string());
  auto io = LoadSafetensors((dir / "agora_layers.io.safetensors").string());
  ASSERT_TRUE(weights.ok() && io.ok());
  const ConditionMaps condition = MakeConditionMaps(Read(*io, "cond_layers.map").data(), 32, 3);
  ASSERT_EQ(condition.resolutions, (std::vector<int>{4, 8, 16, 32}));
  struct Case { const char* name; int res, up; };
  for (const Case& c : {Case{"conv0_cond", 16, 2}, Case{"conv1_cond", 16, 1}}) {
    const std::string name = c.name;
    EXPECT_CLOSE(condition.at(c.res / c.up), Read(*io, name + ".cond"), 3, name + " resized normalised condition");
    auto layer = SynthesisLayer::Load(*weights, name, 512, c.res, c.up, {}, 3);
    ASSERT_TRUE(layer.ok()) << layer.status();
    const std::vector<float> x = Read(*io, name + ".x");
    const std::vector<float> ws = Read(*io, name + ".w");
    for (const auto& backend : Backends()) {
      ModulatedLayerState state = layer->NewState(*backend);
      const ConvShape s = layer->conv_shape();
      EXPECT_EQ(s.cin, 515);
      std::vector<float> deconv(static_cast<size_t>(s.out_h()) * s.out_w() * s.cout), fir_tmp(deconv.size());
      std::vector<float> concat(static_cast<size_t>(s.h) * s.w * s.cin), y(static_cast<size_t>(c.res) * c.res * s.cout);
      ThreadPool pool(2);
      layer->Forward(ws.data(), x.data(), state, deconv.data(), fir_tmp.data(), y.data(), &pool,
                     condition.at(c.res / c.up), concat.data());
      EXPECT_CLOSE(y.data(), Read(*io, name + ".y"), s.cout, name + " " + std::string(backend->name()) + " output");
    }
  }
}

absl::StatusOr<UvDisplacement> DisplacementFromIo(const Safetensors& io, int resolution) {
  const std::vector<float> texel_f = Read(io, "texel"), tri_f = Read(io, "tri"), bary_f = Read(io, "bary");
  const std::vector<float> v = Read(io, "v_template"), basis = Read(io, "shape_basis");
  std::vector<int> texel(texel_f.begin(), texel_f.end());
  std::vector<Eigen::Vector3i> tri(texel.size());
  std::vector<Vec3f> bary(texel.size());
  for (size_t g = 0; g < texel.size(); ++g) {
    for (int k = 0; k < 3; ++k) {
      tri[g][k] = static_cast<int>(tri_f[3 * g + k]);
      bary[g][k] = bary_f[3 * g + k];
    }
  }
  const int n_vertices = static_cast<int>(v.size() / 3);
  const Points3f v_template = Eigen::Map<const Points3f>(v.data(), n_vertices, 3);
  const MatXfR shape_basis = Eigen::Map<const MatXfR>(basis.data(), static_cast<int>(basis.size()) / (3 * n_vertices),
                                                      3 * n_vertices);
  return UvDisplacement::Create(resolution, texel, tri, bary, v_template, shape_basis);
}

TEST(NeuralGolden, AgoraMatchesTorch) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunReference("agora", dir), "");
  const std::string converter = GAIA_PYTHON + std::string(" ") + GAIA_SOURCE_DIR + "/tools/convert_stylegan_checkpoint.py " +
                                (dir / "agora.pt").string() + " ";
  const std::string from_npy = (dir / "agora_npy.safetensors").string();
  const std::string from_buffer = (dir / "agora_buffer.safetensors").string();
  const CommandResult r = RunCommand(converter + from_npy, " --layout agora --facial-mask " + (dir / "agora_mask.npy").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dropped: flame_lbs_model.v_template"), std::string::npos) << r.output;
  ASSERT_EQ(RunCommand(converter + from_buffer, " --layout agora").exit_code, 0);
  auto weights = LoadSafetensors(from_npy);
  auto buffer_weights = LoadSafetensors(from_buffer);
  auto io = LoadSafetensors((dir / "agora.io.safetensors").string());
  ASSERT_TRUE(weights.ok() && buffer_weights.ok() && io.ok());
  EXPECT_EQ(Read(*weights, "expression.facial_mask"), Read(*io, "mask"));
  EXPECT_EQ(Read(*buffer_weights, "expression.facial_mask"), Read(*io, "mask"));

  auto displacement = DisplacementFromIo(*io, 32);
  ASSERT_TRUE(displacement.ok()) << displacement.status();
  const std::vector<float> beta = Read(*io, "beta");
  EXPECT_CLOSE(displacement->Compute(beta).data(), Read(*io, "displacement"), 3, "agora UV displacement D(beta)");
  auto shared_displacement = std::make_shared<const UvDisplacement>(*displacement);

  ThreadPool pool(2);
  for (const auto& backend : Backends()) {
    const std::string tag = "agora " + std::string(backend->name());
    auto g = NeuralGenerator::Load(
        *weights, {.n_shape = 0, .backend = backend, .uv_displacement = shared_displacement, .head = nullptr});
    ASSERT_TRUE(g.ok()) << g.status();
    EXPECT_EQ((*g)->expression_mode(), ExpressionMode::kFork);
    EXPECT_TRUE((*g)->agora_masked_expression());
    IdentitySpec spec;
    spec.z = Read(*io, "z");
    spec.beta = beta;
    spec.truncation = Read(*io, "psi")[0];
    auto id = (*g)->GenerateIdentity(spec, &pool);
    ASSERT_TRUE(id.ok()) << id.status();
    EXPECT_CLOSE(id->w_s.data(), Read(*io, "w"), 1, tag + " w_s");
    EXPECT_CLOSE(id->maps.values.data(), Read(*io, "maps"), kAttrChannels, tag + " identity maps");
    AttributeMaps delta;
    RunExpression(**g, std::make_shared<const GeneratedIdentity>(*id), Read(*io, "cond"), delta, &pool);
    EXPECT_CLOSE(delta.values.data(), Read(*io, "delta"), kAttrChannels, tag + " masked expression offsets");
  }
  auto no_head = NeuralGenerator::Load(*weights, {});
  ASSERT_FALSE(no_head.ok());
  EXPECT_THAT(std::string(no_head.status().message()), ::testing::HasSubstr("uv_displacement"));
  // Malformed AGORA fields are named.
  auto error_with = [&](const std::string& tensor, float value, std::map<std::string, std::string> meta) {
    std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> t;
    for (const auto& [n, info] : weights->tensors()) t[n] = {info.shape, *weights->ReadFloats(n, info.shape)};
    if (!tensor.empty()) t[tensor].second[0] = value;
    std::map<std::string, std::string> m = weights->metadata();
    for (const auto& [k, v] : meta) m[k] = v;
    const std::string bytes = SerializeSafetensors(t, m);
    auto g = NeuralGenerator::Load(*ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}),
                                   {.n_shape = 0, .backend = nullptr, .uv_displacement = shared_displacement,
                                    .head = nullptr});
    return g.ok() ? std::string("ok") : std::string(g.status().message());
  };
  EXPECT_EQ(error_with("", 0, {}), "ok");
  EXPECT_THAT(error_with("expression.facial_mask", 0.5f, {}), ::testing::HasSubstr("'expression.facial_mask'[0]"));
  EXPECT_THAT(error_with("", 0, {{"identity_style_padding", "54"}}), ::testing::HasSubstr("identity_style_padding"));
  EXPECT_THAT(error_with("", 0, {{"condition_channels", "4"}}), ::testing::HasSubstr("condition_channels"));
  EXPECT_THAT(error_with("", 0, {{"camera_label", "agora_frontal"}, {"camera_dim", "25"}}),
              ::testing::HasSubstr("camera_dim 12"));
  EXPECT_THAT(error_with("", 0, {{"expression_output", "masked"}}), ::testing::HasSubstr("'expression_output'"));
}

TEST(NeuralGolden, AgoraDisplacementFromHeadMatchesLbsShapedMesh) {
  auto head = LoadHeadModel("procedural");
  ASSERT_TRUE(head.ok()) << head.status();
  auto bindings = RasterizeUvBindings(**head, 32);
  ASSERT_TRUE(bindings.ok()) << bindings.status();
  auto displacement = UvDisplacement::FromHead(**head, *bindings);
  ASSERT_TRUE(displacement.ok()) << displacement.status();
  FlameParams params;
  params.shape.resize((*head)->n_shape);
  for (size_t l = 0; l < params.shape.size(); ++l) params.shape[l] = 0.8f * std::sin(1.7f * static_cast<float>(l) + 0.3f);
  LbsEngine lbs(**head);
  PosedHead posed;
  lbs.Pose(params, posed);
  std::vector<float> want(32 * 32 * 3, 0.0f);
  for (int g = 0; g < bindings->size(); ++g) {
    const Vec3f d = InterpolateVertices(*bindings, g, posed.v_shaped) - InterpolateVertices(*bindings, g, (*head)->v_template);
    for (int c = 0; c < 3; ++c) want[static_cast<size_t>(bindings->texel[g]) * 3 + c] = d[c];
  }
  const std::vector<float> got = displacement->Compute(params.shape);
  // Not a comparison with torch: `want` is a difference of float positions (v_shaped − v_template,
  // |v| ≈ 0.1 m for |D| ≈ 1e-3 m), so it carries ~ε·|v|/|D| ≈ 1e-5 of its own rounding per channel.
  EXPECT_CLOSE_TO(got.data(), want, 3, kLbsDifferenceTolerance, "D(beta) vs LBS v_shaped on the procedural head");
  EXPECT_GT(*std::max_element(want.begin(), want.end()), 1e-3f);  // β moves the head
}

TEST(NeuralGolden, RejectsWrongTensorsNamingThem) {
  const std::string good = RandomNeuralWeights({.resolution = 16, .channel_base = 64, .channel_max = 16, .z_dim = 8,
                                                .w_dim = 8, .expression = "fork", .fork_resolution = 8});
  auto parse = [](const std::string& bytes) {
    return *ParseSafetensors({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  };
  ASSERT_TRUE(NeuralGenerator::Load(parse(good), {}).ok());
  const Safetensors st = parse(good);
  auto error_with = [&](const std::string& name, std::vector<int64_t> shape, std::map<std::string, std::string> meta) {
    std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>> t;
    for (const auto& [n, info] : st.tensors()) t[n] = {info.shape, *st.ReadFloats(n, info.shape)};
    if (!name.empty()) {
      if (shape.empty() && name.back() == '-') {
        t.erase(name.substr(0, name.size() - 1));
      } else {
        int64_t n = 1;
        for (int64_t d : shape) n *= d;
        t[name] = {shape, std::vector<float>(n, 0.5f)};
      }
    }
    std::map<std::string, std::string> m = st.metadata();
    for (const auto& [k, v] : meta) m[k] = v;
    auto g = NeuralGenerator::Load(parse(SerializeSafetensors(t, m)), {});
    return g.ok() ? std::string("ok") : std::string(g.status().message());
  };
  using ::testing::HasSubstr;
  EXPECT_THAT(error_with("synthesis.b8.conv1.weight", {16, 15, 3, 3}, {}), HasSubstr("'synthesis.b8.conv1.weight'"));
  EXPECT_THAT(error_with("synthesis.b16.torgb.weight", {23, 16, 1, 1}, {}), HasSubstr("23"));
  EXPECT_THAT(error_with("mapping.w_avg-", {}, {}), HasSubstr("'mapping.w_avg'"));
  EXPECT_THAT(error_with("synthesis.b4.conv1.resample_filter", {4, 4}, {}), HasSubstr("[1,3,3,1]"));
  EXPECT_THAT(error_with("", {}, {{"gaia.format", "x"}}), HasSubstr("'gaia.format'"));
  EXPECT_THAT(error_with("", {}, {{"camera_dim", "0"}}), HasSubstr("c_dim"));
  EXPECT_THAT(error_with("", {}, {{"expression", "half"}}), HasSubstr("'expression'"));
  EXPECT_THAT(error_with("", {}, {{"expression_fork_resolution", "16"}}), HasSubstr("fork_resolution"));
  EXPECT_THAT(error_with("", {}, {{"conv_clamp", "-1"}}), HasSubstr("conv_clamp"));
  auto g = NeuralGenerator::Load(parse(good),
                                 {.n_shape = 4, .backend = nullptr, .uv_displacement = nullptr, .head = nullptr});
  ASSERT_TRUE(g.ok());
  IdentitySpec spec;
  spec.z = {1, 2, 3};
  EXPECT_THAT(std::string((*g)->GenerateIdentity(spec, nullptr).status().message()), HasSubstr("z: 3 values"));
  spec.z.clear();
  spec.beta.assign(5, 0.1f);
  EXPECT_THAT(std::string((*g)->GenerateIdentity(spec, nullptr).status().message()), HasSubstr("beta: 5 values"));
  spec.beta = {NAN};
  EXPECT_THAT(std::string((*g)->GenerateIdentity(spec, nullptr).status().message()), HasSubstr("beta[0]"));
}

}  // namespace
}  // namespace gaia
