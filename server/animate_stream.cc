#include "server/animate_stream.h"

#include "absl/strings/str_format.h"

namespace gaia {
namespace {

using Clock = std::chrono::steady_clock;

grpc::Status ToGrpc(const absl::Status& s) {
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

}  // namespace

AnimateReactor::AnimateReactor(std::shared_ptr<StreamCore> core) : core_(std::move(core)) { core_->Start(this); }
void AnimateReactor::OnReadDone(bool ok) { core_->ReadDone(ok); }
void AnimateReactor::OnWriteDone(bool ok) { core_->WriteDone(ok); }
void AnimateReactor::OnCancel() { core_->Cancelled(); }
void AnimateReactor::OnDone() {
  core_->Done();
  delete this;
}

StreamCore::StreamCore(AvatarRuntime& runtime, std::function<void()> on_done)
    : runtime_(runtime), on_done_(std::move(on_done)) {}

void StreamCore::Start(AnimateReactor* reactor) {
  std::lock_guard<std::mutex> lock(mu_);
  reactor_ = reactor;
  read_in_flight_ = true;
  reactor_->StartRead(&reactor_->request);
}

void StreamCore::ReadDone(bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  read_in_flight_ = false;
  if (finished_ || input_ended_) return;
  if (!ok) {  // the client half-closed without an end marker
    input_ended_ = true;
    MaybeFinish();
    return;
  }
  const v1::AnimateRequest& request = reactor_->request;
  switch (request.message_case()) {
    case v1::AnimateRequest::kConfig:
      if (configured_) return Fail(grpc::Status(grpc::FAILED_PRECONDITION, "config: sent twice"));
      AcceptConfig(request.config());
      break;
    case v1::AnimateRequest::kFrame:
      if (!configured_) {
        return Fail(grpc::Status(grpc::FAILED_PRECONDITION, "frame: the first message must be a StreamConfig"));
      }
      AcceptFrame(request.frame());
      break;
    case v1::AnimateRequest::kEnd:
      input_ended_ = true;
      MaybeFinish();
      return;
    default:
      return Fail(grpc::Status(grpc::INVALID_ARGUMENT, "request: empty message (set config, frame or end)"));
  }
  ContinueReading();
}

void StreamCore::AcceptConfig(const v1::StreamConfig& config) {
  const ServerLimits& limits = runtime_.limits();
  if (!runtime_.registry().Find(config.identity_id())) {
    return Fail(grpc::Status(grpc::NOT_FOUND, "config.identity_id: no identity '" + config.identity_id() + "'"));
  }
  auto output = OutputFromProto(config.output(), limits, "config.output");
  if (!output.ok()) return Fail(ToGrpc(output.status()));
  if (!v1::DeliveryPolicy_IsValid(config.policy())) {
    return Fail(grpc::Status(grpc::INVALID_ARGUMENT, absl::StrFormat("config.policy: unknown value %d", config.policy())));
  }
  if (config.expr_dim() < 0 || config.expr_dim() > limits.expr_dim) {
    return Fail(grpc::Status(grpc::INVALID_ARGUMENT, absl::StrFormat("config.expr_dim: %d, must be in [0, %d]",
                                                                     config.expr_dim(), limits.expr_dim)));
  }
  auto camera = CameraFromProto(config.camera(), output->width, output->height, runtime_.anchors(), "config.camera");
  if (!camera.ok()) return Fail(ToGrpc(camera.status()));
  configured_ = true;
  lossless_ = IsLossless(config.policy());
  expr_dim_ = config.expr_dim() == 0 ? limits.expr_dim : config.expr_dim();
  identity_id_ = config.identity_id();
  session_.identity_id = identity_id_;
  session_.output = *output;
  session_.camera = *camera;
  session_.encoding = runtime_.Encoding(identity_id_, *output);
  accepted_ = config;
  OutputToProto(*output, accepted_.mutable_output());
  accepted_.set_policy(lossless_ ? v1::LOSSLESS : v1::LATEST);
  accepted_.set_expr_dim(expr_dim_);
  scheduled_ = true;
  runtime_.executor().Post([self = shared_from_this()] { return self->Setup(); });
}

void StreamCore::AcceptFrame(const v1::FlameFrame& frame) {
  auto params = ParamsFromFrame(frame, expr_dim_, "frame");
  if (!params.ok()) return Fail(ToGrpc(params.status()));
  Pending p;
  p.params = *std::move(params);
  if (frame.has_camera()) {
    auto camera = CameraFromProto(frame.camera(), session_.output.width, session_.output.height, runtime_.anchors(),
                                  "frame.camera");
    if (!camera.ok()) return Fail(ToGrpc(camera.status()));
    p.camera = *camera;
  }
  p.sequence = frame.sequence();
  p.time_code = frame.time_code();
  p.received = Clock::now();
  stats_.set_frames_received(stats_.frames_received() + 1);
  runtime_.metrics().frames_in.Increment();
  if (!lossless_ && !pending_.empty()) {
    if (pending_.back().camera && !p.camera) p.camera = pending_.back().camera;  // keep the camera update
    pending_.back() = std::move(p);
    stats_.set_frames_dropped_stale(stats_.frames_dropped_stale() + 1);
    runtime_.metrics().frames_dropped_stale.Increment();
  } else {
    pending_.push_back(std::move(p));
  }
  ScheduleIfReady();
}

void StreamCore::ContinueReading() {
  if (input_ended_ || read_in_flight_ || finished_ || reactor_ == nullptr) return;
  read_paused_ = lossless_ && pending_.size() >= kLosslessQueue;
  if (read_paused_) return;
  read_in_flight_ = true;
  reactor_->StartRead(&reactor_->request);
}

bool StreamCore::ReadyForWork() const {
  return ready_ && !finished_ && !pending_.empty() && (!lossless_ || frames_queued_out_ < kLosslessOutputs);
}

void StreamCore::ScheduleIfReady() {
  if (scheduled_ || !ReadyForWork()) return;
  scheduled_ = true;
  runtime_.executor().Post([self = shared_from_this()] { return self->Turn(); });
}

bool StreamCore::Setup() {
  auto identity = runtime_.IdentityFor(identity_id_);
  std::vector<v1::AnimateResponse> responses;
  if (identity.ok()) {
    session_.avatar = runtime_.NewAvatar(*identity, session_.output.gaussians());
    *responses.emplace_back().mutable_config() = accepted_;
    if (session_.output.gaussians()) {
      ChunkStatic(StaticGaussianPayload(session_), runtime_.options().max_message_bytes, responses);
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  scheduled_ = false;
  if (!identity.ok()) {
    Fail(ToGrpc(identity.status()));
    return false;
  }
  ready_ = true;
  Push(std::move(responses), false);
  ScheduleIfReady();
  MaybeFinish();
  return false;
}

bool StreamCore::Turn() {
  Pending p;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!ReadyForWork()) {
      scheduled_ = false;
      MaybeFinish();
      return false;
    }
    p = std::move(pending_.front());
    pending_.pop_front();
    ContinueReading();
  }
  if (p.camera) session_.camera = *p.camera;
  v1::Frame frame;
  frame.set_sequence(p.sequence);
  frame.set_time_code(p.time_code);
  frame.mutable_timings()->set_queue_ms(std::chrono::duration<double, std::milli>(Clock::now() - p.received).count());
  const absl::Status produced = ProduceFrame(runtime_.executor(), session_, p.params, p.sequence, &frame);
  std::vector<v1::AnimateResponse> responses;
  if (produced.ok()) {
    ServerMetrics& metrics = runtime_.metrics();
    metrics.frames_rendered.Increment();
    metrics.ObserveStages(frame.timings());
    metrics.frame_latency.Observe(std::chrono::duration<double>(Clock::now() - p.received).count());
    metrics.BytesOut(frame.format(), frame.payload().size());
    ChunkFrame(frame, runtime_.options().max_message_bytes, responses);
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!produced.ok()) {
    scheduled_ = false;
    Fail(ToGrpc(produced));
    return false;
  }
  Push(std::move(responses), true);
  const bool more = ReadyForWork();
  if (!more) scheduled_ = false;
  MaybeFinish();
  return more;
}

void StreamCore::Push(std::vector<v1::AnimateResponse> responses, bool is_frame) {
  if (finished_) return;
  if (is_frame && !lossless_) {
    // LATEST: a produced frame still waiting to be written is stale now.
    std::deque<Outbound> kept;
    for (Outbound& o : outbound_) {
      if (o.frame_id != 0) {
        if (o.frame_start) {
          stats_.set_frames_dropped_stale(stats_.frames_dropped_stale() + 1);
          runtime_.metrics().frames_dropped_stale.Increment();
          --frames_queued_out_;
        }
        continue;
      }
      kept.push_back(std::move(o));
    }
    outbound_.swap(kept);
  }
  const uint64_t id = is_frame ? ++next_frame_id_ : 0;
  for (size_t i = 0; i < responses.size(); ++i) outbound_.push_back({std::move(responses[i]), is_frame && i == 0, id});
  if (is_frame) ++frames_queued_out_;
  TryWrite();
}

void StreamCore::TryWrite() {
  if (write_in_flight_ || outbound_.empty() || reactor_ == nullptr) return;
  Outbound o = std::move(outbound_.front());
  outbound_.pop_front();
  if (o.frame_start) {
    --frames_queued_out_;
    stats_.set_frames_sent(stats_.frames_sent() + 1);
  }
  // Later chunks of a frame that started writing are no longer replaceable.
  for (Outbound& rest : outbound_) {
    if (rest.frame_id == o.frame_id) rest.frame_id = 0;
  }
  reactor_->response = std::move(o.response);
  write_in_flight_ = true;
  last_write_ = Clock::now();
  reactor_->StartWrite(&reactor_->response);
}

void StreamCore::WriteDone(bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  write_in_flight_ = false;
  if (reactor_ == nullptr) return;
  if (final_status_) {  // finishing: the last write is done
    reactor_->Finish(*final_status_);
    final_status_.reset();
    return;
  }
  if (!ok) return Fail(grpc::Status(grpc::CANCELLED, "the client stopped reading"));
  TryWrite();
  ScheduleIfReady();
  MaybeFinish();
}

void StreamCore::Fail(const grpc::Status& status) {
  if (finished_) return;
  finished_ = true;
  pending_.clear();
  outbound_.clear();
  if (reactor_ == nullptr) return;
  if (write_in_flight_) {
    final_status_ = status;  // Finish once the write completes
  } else {
    reactor_->Finish(status);
  }
}

void StreamCore::MaybeFinish() {
  if (finished_ || !input_ended_ || scheduled_ || !pending_.empty()) return;
  if (!stats_queued_) {
    stats_queued_ = true;
    v1::AnimateResponse stats;
    *stats.mutable_stats() = stats_;
    stats.mutable_stats()->set_frames_sent(stats_.frames_sent() + frames_queued_out_);
    outbound_.push_back({std::move(stats), false, 0});
    TryWrite();
    return;
  }
  if (outbound_.empty() && !write_in_flight_) Fail(grpc::Status::OK);
}

void StreamCore::Cancelled() {
  std::lock_guard<std::mutex> lock(mu_);
  Fail(grpc::Status(grpc::CANCELLED, "cancelled by the client"));
}

void StreamCore::Done() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    reactor_ = nullptr;
    finished_ = true;
    pending_.clear();
  }
  on_done_();
}

void StreamCore::KeepaliveIfIdle(std::chrono::steady_clock::duration idle) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_ || !ready_ || write_in_flight_ || !outbound_.empty() || Clock::now() - last_write_ < idle) return;
  v1::AnimateResponse keepalive;
  keepalive.mutable_keepalive();
  outbound_.push_back({std::move(keepalive), false, 0});
  TryWrite();
}

void StreamCore::Drain(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_ || input_ended_) return;
  v1::AnimateResponse status;
  status.mutable_status()->set_level(v1::InBandStatus::WARNING);
  status.mutable_status()->set_code(grpc::UNAVAILABLE);
  status.mutable_status()->set_message(reason);
  outbound_.push_back({std::move(status), false, 0});
  input_ended_ = true;
  TryWrite();
  MaybeFinish();
}

}  // namespace gaia
