#include "server/avatar_service.h"

#include "absl/strings/str_format.h"
#include "server/frame_producer.h"
#include "server/grpc_status.h"
#include "server/token_auth.h"

namespace gaia {
namespace {

grpc::ServerUnaryReactor* Finished(grpc::CallbackServerContext* ctx, const grpc::Status& status) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

const grpc::Status kDraining(grpc::UNAVAILABLE, "the server is shutting down");

// Unary work waiting for the executor at most (streams queue themselves once each).
constexpr size_t kMaxQueuedJobs = 256;

grpc::Status Busy(size_t queued) {
  return grpc::Status(grpc::RESOURCE_EXHAUSTED,
                      absl::StrFormat("server busy: %d jobs queued, the limit is %d", queued, kMaxQueuedJobs));
}

// A stream refused at admission.
class RejectedStream : public grpc::ServerBidiReactor<v1::AnimateRequest, v1::AnimateResponse> {
 public:
  explicit RejectedStream(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace

AvatarServiceImpl::AvatarServiceImpl(AvatarRuntime& runtime)
    : runtime_(runtime), keepalive_([this] { KeepaliveLoop(); }) {}

AvatarServiceImpl::~AvatarServiceImpl() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  keepalive_.join();
}

void AvatarServiceImpl::ForEachStream(const std::function<void(StreamCore&)>& fn) {
  std::vector<std::shared_ptr<StreamCore>> live;
  {
    std::lock_guard<std::mutex> lock(mu_);
    std::erase_if(streams_, [](const std::weak_ptr<StreamCore>& w) { return w.expired(); });
    for (const auto& weak : streams_) {
      if (auto core = weak.lock()) live.push_back(std::move(core));
    }
  }
  for (const auto& core : live) fn(*core);
}

void AvatarServiceImpl::KeepaliveLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_cv_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) {
    lock.unlock();
    ForEachStream([](StreamCore& core) { core.KeepaliveIfIdle(kKeepaliveIdle); });
    lock.lock();
  }
}

grpc::ServerUnaryReactor* AvatarServiceImpl::CreateIdentity(grpc::CallbackServerContext* ctx,
                                                            const v1::CreateIdentityRequest* request,
                                                            v1::Identity* response) {
  if (draining_) return Finished(ctx, kDraining);
  if (const size_t queued = runtime_.executor().queued(); queued >= kMaxQueuedJobs) return Finished(ctx, Busy(queued));
  auto spec = SpecFromProto(request->spec(), runtime_.limits());
  if (!spec.ok()) return Finished(ctx, ToGrpc(spec.status()));
  const std::string id = IdentityId(runtime_.fingerprint(), *spec);
  const bool from_photo = !spec->photo_sha256.empty();
  // A photo is checked (made into an identity) before anything is stored: a photo without a
  // usable face leaves no trace.
  if (!from_photo) {
    if (auto s = runtime_.registry().Put(id, *spec); !s.ok()) return Finished(ctx, ToGrpc(s));
  }
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  runtime_.executor().Post([this, reactor, response, id, from_photo, spec = *std::move(spec)] {
    auto identity = from_photo ? runtime_.Generate(id, spec) : runtime_.IdentityFor(id);
    absl::Status status = identity.status();
    if (status.ok() && from_photo) {
      status = runtime_.registry().Put(id, spec);
      if (!status.ok()) runtime_.cache().Erase(id);
    }
    if (status.ok()) runtime_.FillIdentity(id, spec, response);
    reactor->Finish(status.ok() ? grpc::Status::OK : ToGrpc(status));
  });
  return reactor;
}

grpc::ServerUnaryReactor* AvatarServiceImpl::GetIdentity(grpc::CallbackServerContext* ctx,
                                                         const v1::GetIdentityRequest* request,
                                                         v1::Identity* response) {
  const auto spec = runtime_.registry().Find(request->id());
  if (!spec) return Finished(ctx, grpc::Status(grpc::NOT_FOUND, "id: no identity '" + request->id() + "'"));
  runtime_.FillIdentity(request->id(), *spec, response);
  return Finished(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* AvatarServiceImpl::ListIdentities(grpc::CallbackServerContext* ctx,
                                                            const v1::ListIdentitiesRequest* request,
                                                            v1::ListIdentitiesResponse* response) {
  const int size = request->page_size() == 0 ? 100 : request->page_size();
  if (size < 1 || size > 1000) {
    return Finished(ctx, grpc::Status(grpc::INVALID_ARGUMENT,
                                      absl::StrFormat("page_size: %d, must be in [1, 1000] (0 = 100)", request->page_size())));
  }
  const auto page = runtime_.registry().Page(request->page_token(), size + 1);
  for (int i = 0; i < std::min<int>(size, static_cast<int>(page.size())); ++i) {
    runtime_.FillIdentity(page[i].first, page[i].second, response->add_identities());
  }
  if (static_cast<int>(page.size()) > size) response->set_next_page_token(page[size - 1].first);
  return Finished(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* AvatarServiceImpl::DeleteIdentity(grpc::CallbackServerContext* ctx,
                                                            const v1::DeleteIdentityRequest* request,
                                                            v1::DeleteIdentityResponse*) {
  if (!runtime_.registry().Remove(request->id())) {
    return Finished(ctx, grpc::Status(grpc::NOT_FOUND, "id: no identity '" + request->id() + "'"));
  }
  runtime_.cache().Erase(request->id());
  return Finished(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* AvatarServiceImpl::GetModelInfo(grpc::CallbackServerContext* ctx,
                                                          const v1::GetModelInfoRequest*, v1::ModelInfo* response) {
  runtime_.FillModelInfo(response);
  return Finished(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* AvatarServiceImpl::Render(grpc::CallbackServerContext* ctx, const v1::RenderRequest* request,
                                                    v1::RenderResponse* response) {
  if (draining_) return Finished(ctx, kDraining);
  if (const size_t queued = runtime_.executor().queued(); queued >= kMaxQueuedJobs) return Finished(ctx, Busy(queued));
  if (!runtime_.registry().Find(request->identity_id())) {
    return Finished(ctx, grpc::Status(grpc::NOT_FOUND, "identity_id: no identity '" + request->identity_id() + "'"));
  }
  auto output = OutputFromProto(request->output(), runtime_.limits(), "output");
  if (!output.ok()) return Finished(ctx, ToGrpc(output.status()));
  const int model_expr = runtime_.limits().expr_dim;
  auto params = ParamsFromFrame(request->frame(), model_expr, "frame");
  if (!params.ok()) return Finished(ctx, ToGrpc(params.status()));
  auto camera = CameraFromProto(request->frame().camera(), output->width, output->height, runtime_.anchors(), "frame.camera");
  if (!camera.ok()) return Finished(ctx, ToGrpc(camera.status()));
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  runtime_.executor().Post([this, reactor, response, request, model_expr, output = *output, params = *params, camera = *camera] {
    auto identity = runtime_.IdentityFor(request->identity_id());
    if (!identity.ok()) return reactor->Finish(ToGrpc(identity.status()));
    StreamSession session;
    session.identity_id = request->identity_id();
    session.avatar = runtime_.NewAvatar(*identity);
    session.avatar->SetExpressionAppearance(!output.neutral_appearance);
    session.output = output;
    session.expr_dim = model_expr;
    session.camera = camera;
    session.encoding = runtime_.Encoding(session.identity_id, output);
    v1::Frame* frame = response->mutable_frame();
    frame->set_sequence(request->frame().sequence());
    frame->set_time_code(request->frame().time_code());
    const absl::Status s = ProduceFrame(runtime_.executor(), session, params, *frame);
    if (s.ok() && output.gaussians()) response->mutable_gaussian_static()->set_payload(StaticGaussianPayload(session));
    const size_t size = response->ByteSizeLong();
    if (s.ok() && size > static_cast<size_t>(runtime_.options().max_message_bytes)) {
      reactor->Finish(grpc::Status(grpc::RESOURCE_EXHAUSTED,
                                   absl::StrFormat("output: a %d-byte response exceeds max_message_bytes = %d; use "
                                                   "Animate (chunked) for large Gaussian outputs",
                                                   size, runtime_.options().max_message_bytes)));
      return;
    }
    reactor->Finish(s.ok() ? grpc::Status::OK : ToGrpc(s));
  });
  return reactor;
}

namespace {

// Who a stream belongs to: the authenticated client, else the peer's address without its port.
std::string ClientOf(grpc::CallbackServerContext* ctx) {
  if (auto auth = ctx->auth_context()) {
    const auto values = auth->FindPropertyValues(kClientProperty);
    if (!values.empty()) return std::string(values.front().data(), values.front().size());
  }
  const std::string peer = ctx->peer();
  return "peer:" + peer.substr(0, peer.rfind(':'));
}

}  // namespace

grpc::ServerBidiReactor<v1::AnimateRequest, v1::AnimateResponse>* AvatarServiceImpl::Animate(
    grpc::CallbackServerContext* ctx) {
  ServerMetrics& metrics = runtime_.metrics();
  if (draining_) {
    metrics.StreamRejected("draining");
    return new RejectedStream(kDraining);
  }
  if (active_streams_.fetch_add(1) >= runtime_.options().max_streams) {
    active_streams_.fetch_sub(1);
    metrics.StreamRejected("resource_exhausted");
    return new RejectedStream(grpc::Status(
        grpc::RESOURCE_EXHAUSTED, absl::StrFormat("streams: %d open, the limit is %d (--max-streams)",
                                                  runtime_.options().max_streams, runtime_.options().max_streams)));
  }
  const std::string client = ClientOf(ctx);
  const int per_client = runtime_.options().max_streams_per_client;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (per_client > 0 && streams_per_client_[client] >= per_client) {
      active_streams_.fetch_sub(1);
      metrics.StreamRejected("client_limit");
      return new RejectedStream(grpc::Status(
          grpc::RESOURCE_EXHAUSTED,
          absl::StrFormat("streams: this client has %d open, the limit is %d (--max-streams-per-client)", per_client,
                          per_client)));
    }
    ++streams_per_client_[client];
  }
  metrics.streams_total.Increment();
  metrics.streams_active.Increment();
  auto core = std::make_shared<StreamCore>(runtime_, [this, &metrics, client] {
    active_streams_.fetch_sub(1);
    metrics.streams_active.Decrement();
    std::lock_guard<std::mutex> lock(mu_);
    if (--streams_per_client_[client] == 0) streams_per_client_.erase(client);
  });
  {
    std::lock_guard<std::mutex> lock(mu_);
    streams_.push_back(core);
  }
  return new AnimateReactor(std::move(core));
}

int AvatarServiceImpl::BeginDrain() {
  draining_ = true;
  int told = 0;
  ForEachStream([&](StreamCore& core) {
    core.Drain("server shutting down: finishing the frames already received");
    ++told;
  });
  return told;
}

}  // namespace gaia
