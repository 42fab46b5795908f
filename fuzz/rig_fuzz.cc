// RIG's decoders (core/rig): every input as a static part, and as a frame applied to a fixed
// static part — one triangle (V = 3, E = 2 ψ bases, eyelids) carrying N = 4 Gaussians on a 4 × 4
// grid, D = 2 of them dynamic (fuzz/make_corpus.py writes frames of that shape).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/render/camera.h"
#include "core/rig/rig_frame.h"
#include "core/rig/rig_static.h"
#include "fuzz/fuzz_check.h"

namespace {

std::shared_ptr<const gaia::HeadModel> FixedHead() {
  auto head = std::make_shared<gaia::HeadModel>();
  head->v_template.resize(3, 3);
  head->v_template << 0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0;
  head->n_shape = 1;
  head->n_expr = 2;
  head->shapedirs = gaia::MatXfR::Constant(3, 9, 0.01f);
  head->posedirs = gaia::MatXfR::Zero(gaia::kNumPoseFeatures, 9);
  head->j_regressor = gaia::MatXfR::Constant(gaia::kNumJoints, 3, 1.0f / 3);
  head->weights = gaia::MatXfR::Zero(3, gaia::kNumJoints);
  head->weights.col(0).setOnes();
  head->faces.resize(1, 3);
  head->faces << 0, 1, 2;
  head->l_eyelid = gaia::Points3f::Constant(3, 3, 0.001f);
  head->r_eyelid = gaia::Points3f::Constant(3, 3, -0.001f);
  return head;
}

std::shared_ptr<const gaia::RigStatic> FixedStatic() {
  auto rig = std::make_shared<gaia::AvatarRig>();
  rig->head = FixedHead();
  auto bindings = std::make_shared<gaia::UvBindings>();
  bindings->resolution = 4;
  bindings->texel = {0, 1, 4, 5};
  bindings->vertices.assign(4, Eigen::Vector3i(0, 1, 2));
  bindings->bary = {{1, 0, 0}, {0.5f, 0.5f, 0}, {0.2f, 0.3f, 0.5f}, {0, 0, 1}};
  rig->bindings = bindings;
  gaia::LiftedAttributes lifted;
  lifted.Resize(4);
  for (int g = 0; g < 4; ++g) {
    lifted.rotations[4 * g] = 1;
    for (int i = 0; i < 3; ++i) lifted.scales[3 * g + i] = 0.01f;
    lifted.opacities[g] = 0.5f;
  }
  const std::vector<float> beta = {0.5f};
  const std::vector<int> dynamic = {1, 3};
  const std::string bytes = gaia::EncodeRigStatic({.head = rig->head.get(),
                                                   .beta = beta,
                                                   .rig = rig.get(),
                                                   .lifted = &lifted,
                                                   .dynamic_index = dynamic,
                                                   .expr_dim = 2,
                                                   .camera = gaia::OrbitCamera({}, 16, 16)});
  auto part = gaia::DecodeRigStatic(bytes);
  if (!part.ok()) std::abort();
  return *part;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gaia;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::ExpectOkOrExplained(DecodeRigStatic(bytes));
  static const std::shared_ptr<const RigStatic> part = FixedStatic();
  FlameParams params;
  LiftedAttributes lifted = part->identity;
  fuzz::ExpectOkOrExplained(ApplyRigFrame(bytes, *part, params, lifted));
  return 0;
}
