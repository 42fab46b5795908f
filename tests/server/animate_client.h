// File: animate_client.h — one Animate stream or Render call driven from a test over gaia.v1:
// the config, the frames and the end marker go out on a writer thread while every response is
// read; chunked frames and the chunked static Gaussian part are joined.
#pragma once

#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gaia/v1/avatar.grpc.pb.h"
#include "gtest/gtest.h"

namespace gaia {

struct AnimateResult {
  grpc::Status status;
  v1::StreamConfig accepted;       // the config echo
  std::vector<v1::Frame> frames;   // whole (chunks joined)
  std::string gaussian_static;     // whole (chunks joined)
  v1::StreamStats stats;
};

inline AnimateResult Animate(v1::AvatarService::Stub& stub, const v1::StreamConfig& config,
                             const std::vector<v1::FlameFrame>& frames) {
  grpc::ClientContext ctx;
  auto stream = stub.Animate(&ctx);
  std::thread writer([&] {
    v1::AnimateRequest request;
    *request.mutable_config() = config;
    if (!stream->Write(request)) return;
    for (const v1::FlameFrame& f : frames) {
      *request.mutable_frame() = f;
      if (!stream->Write(request)) return;
    }
    request.mutable_end();
    stream->Write(request);
    stream->WritesDone();
  });
  AnimateResult result;
  v1::AnimateResponse response;
  std::string pending;
  while (stream->Read(&response)) {
    if (response.has_config()) result.accepted = response.config();
    if (response.has_gaussian_static()) result.gaussian_static += response.gaussian_static().payload();
    if (response.has_stats()) result.stats = response.stats();
    if (!response.has_frame()) continue;
    pending += response.frame().payload();
    if (response.frame().chunk_index() + 1 == response.frame().chunk_count()) {
      v1::Frame& whole = result.frames.emplace_back(response.frame());
      whole.set_payload(pending);
      pending.clear();
    }
  }
  writer.join();
  result.status = stream->Finish();
  return result;
}

// The unary Render of one frame; an empty response (with a test failure) if it fails.
inline v1::RenderResponse Render(v1::AvatarService::Stub& stub, const v1::RenderRequest& request) {
  grpc::ClientContext ctx;
  v1::RenderResponse response;
  const grpc::Status status = stub.Render(&ctx, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return status.ok() ? response : v1::RenderResponse();
}

inline std::string CreateIdentityId(v1::AvatarService::Stub& stub, const v1::IdentitySpec& spec) {
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest request;
  *request.mutable_spec() = spec;
  v1::Identity identity;
  const grpc::Status status = stub.CreateIdentity(&ctx, request, &identity);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return identity.id();
}

}  // namespace gaia
