#include "server/animate_stream.h"

#include <utility>

#include "absl/strings/str_format.h"
#include "server/grpc_status.h"

namespace gaia {
namespace {

using Clock = std::chrono::steady_clock;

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

void StreamCore::Start(StreamTransport* transport) {
  std::lock_guard<std::mutex> lock(mu_);
  transport_ = transport;
  read_in_flight_ = true;
  transport_->ReadNext();
}

void StreamCore::ReadDone(bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  read_in_flight_ = false;
  if (state_ == StreamState::kFinished || input_ended_) return;
  if (!ok) {  // the client half-closed without an end marker
    input_ended_ = true;
    MaybeFinish();
    return;
  }
  const v1::AnimateRequest& request = transport_->request;
  switch (request.message_case()) {
    case v1::AnimateRequest::kConfig:
      if (state_ != StreamState::kAwaitingConfig) return Fail(grpc::Status(grpc::FAILED_PRECONDITION, "config: sent twice"));
      AcceptConfig(request.config());
      break;
    case v1::AnimateRequest::kFrame:
      if (state_ == StreamState::kAwaitingConfig) {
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
  state_ = StreamState::kSettingUp;
  lossless_ = IsLossless(config.policy());
  expr_dim_ = config.expr_dim() == 0 ? limits.expr_dim : config.expr_dim();
  identity_id_ = config.identity_id();
  session_.identity_id = identity_id_;
  session_.output = *output;
  session_.expr_dim = expr_dim_;
  session_.camera = *camera;
  session_.encoding = runtime_.Encoding(identity_id_, *output);
  accepted_ = config;
  OutputToProto(*output, accepted_.mutable_output());
  accepted_.set_policy(lossless_ ? v1::LOSSLESS : v1::LATEST);
  accepted_.set_expr_dim(expr_dim_);
  scheduled_ = true;
  Schedule(setup_job_);
}

void StreamCore::AcceptFrame(const v1::FlameFrame& frame) {
  // LATEST keeps one pending frame: a newer one takes its place (and its camera, unless it has one).
  const bool replace = !lossless_ && !pending_.empty();
  Pending& p = replace ? pending_.Back() : pending_.Push();
  if (auto s = ParamsFromFrame(frame, expr_dim_, "frame", p.params); !s.ok()) return Fail(ToGrpc(s));
  if (frame.has_camera()) {
    auto camera = CameraFromProto(frame.camera(), session_.output.width, session_.output.height, runtime_.anchors(),
                                  "frame.camera");
    if (!camera.ok()) return Fail(ToGrpc(camera.status()));
    p.camera = *camera;
  } else if (!replace) {
    p.camera.reset();
  }
  p.sequence = frame.sequence();
  p.time_code = frame.time_code();
  p.received = Clock::now();
  stats_.set_frames_received(stats_.frames_received() + 1);
  runtime_.metrics().frames_in.Increment();
  if (replace) {
    stats_.set_frames_dropped_stale(stats_.frames_dropped_stale() + 1);
    runtime_.metrics().frames_dropped_stale.Increment();
  }
  ScheduleIfReady();
}

void StreamCore::ContinueReading() {
  if (input_ended_ || read_in_flight_ || state_ == StreamState::kFinished || transport_ == nullptr) return;
  if (lossless_ && pending_.size() >= kLosslessQueue) return;  // paused: flow control holds the client
  read_in_flight_ = true;
  transport_->ReadNext();
}

bool StreamCore::ReadyForWork() const {
  return state_ == StreamState::kStreaming && !pending_.empty() && (!lossless_ || frames_queued_out_ < kLosslessOutputs);
}

void StreamCore::Schedule(Executor::Job& job) {
  runtime_.executor().Post(std::shared_ptr<Executor::Job>(shared_from_this(), &job));
}

void StreamCore::ScheduleIfReady() {
  if (scheduled_ || !ReadyForWork()) return;
  scheduled_ = true;
  Schedule(frame_job_);
}

Executor::Next StreamCore::Setup() {
  auto identity = runtime_.IdentityFor(identity_id_);
  std::string static_payload;
  if (identity.ok()) {
    session_.avatar = runtime_.NewAvatar(*identity);
    session_.avatar->SetExpressionAppearance(!session_.output.neutral_appearance);
    if (session_.output.gaussians()) static_payload = StaticGaussianPayload(session_);
  }
  std::lock_guard<std::mutex> lock(mu_);
  scheduled_ = false;
  if (!identity.ok()) {
    Fail(ToGrpc(identity.status()));
    return Executor::Next::kDone;
  }
  if (state_ == StreamState::kFinished) return Executor::Next::kDone;
  state_ = StreamState::kStreaming;
  *outbound_.Push({}).mutable_config() = accepted_;
  if (session_.output.gaussians()) {
    outbound_.PushStatic(static_payload, runtime_.options().max_message_bytes - kChunkHeadroom);
  }
  TryWrite();
  ScheduleIfReady();
  MaybeFinish();
  return Executor::Next::kDone;
}

Executor::Next StreamCore::Turn() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!ReadyForWork()) {
      scheduled_ = false;
      MaybeFinish();
      return Executor::Next::kDone;
    }
    std::swap(current_, pending_.Front());
    pending_.PopFront();
    ContinueReading();
  }
  if (current_.camera) session_.camera = *current_.camera;
  v1::Frame& frame = session_.frame;
  frame.set_sequence(current_.sequence);
  frame.set_time_code(current_.time_code);
  frame.mutable_timings()->set_queue_ms(std::chrono::duration<double, std::milli>(Clock::now() - current_.received).count());
  const absl::Status produced = ProduceFrame(runtime_.executor(), session_, current_.params, frame);
  if (produced.ok()) {
    ServerMetrics& metrics = runtime_.metrics();
    metrics.frames_rendered.Increment();
    metrics.ObserveStages(frame.timings());
    metrics.frame_latency.Observe(std::chrono::duration<double>(Clock::now() - current_.received).count());
    metrics.BytesOut(frame.format(), frame.payload().size());
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!produced.ok()) {
    scheduled_ = false;
    Fail(ToGrpc(produced));
    return Executor::Next::kDone;
  }
  if (state_ != StreamState::kFinished) {
    DropStaleFrames();
    outbound_.PushFrame(frame, ++next_frame_id_, runtime_.options().max_message_bytes - kChunkHeadroom);
    ++frames_queued_out_;
    TryWrite();
  }
  const bool more = ReadyForWork();
  if (!more) scheduled_ = false;
  MaybeFinish();
  return more ? Executor::Next::kRunAgain : Executor::Next::kDone;
}

void StreamCore::DropStaleFrames() {
  if (lossless_) return;
  // LATEST: a produced frame still waiting to be written is stale now.
  const int dropped = outbound_.DropFrames();
  stats_.set_frames_dropped_stale(stats_.frames_dropped_stale() + dropped);
  runtime_.metrics().frames_dropped_stale.Increment(dropped);
  frames_queued_out_ -= dropped;
}

void StreamCore::TryWrite() {
  if (write_in_flight_ || outbound_.empty() || transport_ == nullptr) return;
  const OutboundQueue::Tag tag = outbound_.PopInto(transport_->response);
  if (tag.frame_start) {
    --frames_queued_out_;
    stats_.set_frames_sent(stats_.frames_sent() + 1);
  }
  // Later chunks of a frame that started writing are no longer droppable.
  if (tag.frame_id != 0) outbound_.MarkStarted(tag.frame_id);
  write_in_flight_ = true;
  last_write_ = Clock::now();
  transport_->Write();
}

void StreamCore::WriteDone(bool ok) {
  std::lock_guard<std::mutex> lock(mu_);
  write_in_flight_ = false;
  if (transport_ == nullptr) return;
  if (final_status_) {  // finishing: the last write is done
    transport_->End(*final_status_);
    final_status_.reset();
    return;
  }
  if (!ok) return Fail(grpc::Status(grpc::CANCELLED, "the client stopped reading"));
  TryWrite();
  ScheduleIfReady();
  MaybeFinish();
}

void StreamCore::Fail(const grpc::Status& status) {
  if (state_ == StreamState::kFinished) return;
  state_ = StreamState::kFinished;
  pending_.Clear();
  outbound_.Clear();
  if (transport_ == nullptr) return;
  if (write_in_flight_) {
    final_status_ = status;  // Finish once the write completes
  } else {
    transport_->End(status);
  }
}

void StreamCore::MaybeFinish() {
  if (state_ == StreamState::kFinished || !input_ended_ || scheduled_ || !pending_.empty()) return;
  if (state_ != StreamState::kClosing) {
    state_ = StreamState::kClosing;
    v1::StreamStats& stats = *outbound_.Push({}).mutable_stats();
    stats = stats_;
    stats.set_frames_sent(stats_.frames_sent() + frames_queued_out_);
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
    transport_ = nullptr;
    state_ = StreamState::kFinished;
    pending_.Clear();
  }
  on_done_();
}

void StreamCore::KeepaliveIfIdle(std::chrono::steady_clock::duration idle) {
  std::lock_guard<std::mutex> lock(mu_);
  const bool serving = state_ == StreamState::kStreaming || state_ == StreamState::kClosing;
  if (!serving || write_in_flight_ || !outbound_.empty() || Clock::now() - last_write_ < idle) return;
  outbound_.Push({}).mutable_keepalive();
  TryWrite();
}

void StreamCore::Drain(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mu_);
  if (state_ == StreamState::kFinished || input_ended_) return;
  v1::InBandStatus& status = *outbound_.Push({}).mutable_status();
  status.set_level(v1::InBandStatus::WARNING);
  status.set_code(grpc::UNAVAILABLE);
  status.set_message(reason);
  input_ended_ = true;
  TryWrite();
  MaybeFinish();
}

}  // namespace gaia
