// Fuzz target: bytes as the gaia.v1 requests a client sends, through the server's validation
// (server/proto_convert), in the order the service applies it. The first byte picks the message:
//   0  AnimateRequest   config: output, camera; frame: parameters, camera update
//   1  CreateIdentityRequest  spec
//   2  RenderRequest    output, frame, camera
// Limits are those of the embedded procedural model (FLAME dimensions, 512-d latent).
#include <cstddef>
#include <cstdint>

#include "core/generator/procedural_generator.h"
#include "core/head/face_anchors.h"
#include "core/head/head_model.h"
#include "fuzz/fuzz_check.h"
#include "gaia/v1/avatar.pb.h"
#include "server/proto_convert.h"

namespace gaia {
namespace {

const ServerLimits kLimits{kFlameShapeDim, kFlameExprDim, kProceduralZDim, 2048, {"procedural"}};

FaceAnchors Anchors() {
  FaceAnchors a;
  a.eye = {Vec3f(0.03f, 0.03f, 0.05f), Vec3f(-0.03f, 0.03f, 0.05f)};
  a.mouth = Vec3f(0, -0.04f, 0.06f);
  a.nose_tip = Vec3f(0, 0, 0.09f);
  return a;
}

void CheckCamera(const v1::Camera& camera, const OutputSpec& output, const std::string& field) {
  fuzz::ExpectOkOrExplained(CameraFromProto(camera, output.width, output.height, Anchors(), field));
}

void CheckAnimate(const v1::AnimateRequest& request) {
  if (request.has_config()) {
    const auto output = OutputFromProto(request.config().output(), kLimits, "config.output");
    fuzz::ExpectOkOrExplained(output);
    if (output.ok()) CheckCamera(request.config().camera(), *output, "config.camera");
  }
  if (request.has_frame()) {
    fuzz::ExpectOkOrExplained(ParamsFromFrame(request.frame(), kLimits.expr_dim, "frame"));
    if (request.frame().has_camera()) CheckCamera(request.frame().camera(), OutputSpec{}, "frame.camera");
  }
}

void CheckRender(const v1::RenderRequest& request) {
  const auto output = OutputFromProto(request.output(), kLimits, "output");
  fuzz::ExpectOkOrExplained(output);
  if (!output.ok()) return;
  fuzz::ExpectOkOrExplained(ParamsFromFrame(request.frame(), kLimits.expr_dim, "frame"));
  CheckCamera(request.frame().camera(), *output, "frame.camera");
}

}  // namespace
}  // namespace gaia

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const void* message = data + 1;
  const int length = static_cast<int>(size - 1);
  switch (data[0] % 3) {
    case 0: {
      gaia::v1::AnimateRequest request;
      if (request.ParseFromArray(message, length)) gaia::CheckAnimate(request);
      break;
    }
    case 1: {
      gaia::v1::CreateIdentityRequest request;
      if (request.ParseFromArray(message, length)) {
        gaia::fuzz::ExpectOkOrExplained(gaia::SpecFromProto(request.spec(), gaia::kLimits));
      }
      break;
    }
    default: {
      gaia::v1::RenderRequest request;
      if (request.ParseFromArray(message, length)) gaia::CheckRender(request);
      break;
    }
  }
  return 0;
}
