// File: avatar_service.h
//
// AvatarServiceImpl: gaia.v1.AvatarService on the callback API. Light RPCs answer on gRPC's
// threads; anything that generates or renders runs on the executor and finishes its reactor from
// there. Animate streams are StreamCores (animate_stream.h). Admission: at most --max-streams
// open streams (RESOURCE_EXHAUSTED beyond), nothing new while draining (UNAVAILABLE).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <memory>
#include <mutex>
#include <vector>

#include "gaia/v1/avatar.grpc.pb.h"
#include "server/animate_stream.h"
#include "server/avatar_runtime.h"

namespace gaia {

class AvatarServiceImpl final : public v1::AvatarService::CallbackService {
 public:
  explicit AvatarServiceImpl(AvatarRuntime& runtime);
  ~AvatarServiceImpl() override;

  grpc::ServerUnaryReactor* CreateIdentity(grpc::CallbackServerContext* ctx, const v1::CreateIdentityRequest* request,
                                           v1::Identity* response) override;
  grpc::ServerUnaryReactor* GetIdentity(grpc::CallbackServerContext* ctx, const v1::GetIdentityRequest* request,
                                        v1::Identity* response) override;
  grpc::ServerUnaryReactor* ListIdentities(grpc::CallbackServerContext* ctx, const v1::ListIdentitiesRequest* request,
                                           v1::ListIdentitiesResponse* response) override;
  grpc::ServerUnaryReactor* DeleteIdentity(grpc::CallbackServerContext* ctx, const v1::DeleteIdentityRequest* request,
                                           v1::DeleteIdentityResponse* response) override;
  grpc::ServerUnaryReactor* GetModelInfo(grpc::CallbackServerContext* ctx, const v1::GetModelInfoRequest* request,
                                         v1::ModelInfo* response) override;
  grpc::ServerUnaryReactor* Render(grpc::CallbackServerContext* ctx, const v1::RenderRequest* request,
                                   v1::RenderResponse* response) override;
  grpc::ServerBidiReactor<v1::AnimateRequest, v1::AnimateResponse>* Animate(grpc::CallbackServerContext* ctx) override;

  // SIGTERM: refuse new work, let open streams finish their accepted frames with an in-band
  // status. Returns the number of streams told.
  int BeginDrain();
  int active_streams() const { return active_streams_.load(); }

  static constexpr std::chrono::seconds kKeepaliveIdle{10};

 private:
  void ForEachStream(const std::function<void(StreamCore&)>& fn);
  void KeepaliveLoop();

  AvatarRuntime& runtime_;
  std::atomic<bool> draining_{false};
  std::atomic<int> active_streams_{0};
  std::mutex mu_;
  std::vector<std::weak_ptr<StreamCore>> streams_;
  std::map<std::string, int> streams_per_client_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread keepalive_;
};

}  // namespace gaia
