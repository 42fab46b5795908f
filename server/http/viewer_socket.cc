#include "server/http/viewer_socket.h"

#include <utility>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_format.h"
#include "core/util/timing.h"

namespace gaia {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;

// Messages are read in pieces of at most this size, so one over the limit is never held whole.
constexpr size_t kReadPieceBytes = 256 << 10;
// Receipt times kept for frames not rendered yet (LATEST drops most of them).
constexpr size_t kMaxTrackedFrames = 256;

std::string ToString(google::protobuf::StringPiece s) { return std::string(s.data(), s.size()); }

// Field names as in viewer.proto, defaults printed (the page reads `stream_ended: false`).
std::string EventJson(const viewer::ViewerEvent& event) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string json;
  google::protobuf::util::MessageToJsonString(event, &json, options);
  return json;
}

}  // namespace

ViewerSocket::ViewerSocket(beast::tcp_stream stream, ViewerContext& context)
    : ws_(std::move(stream)), context_(context) {}

ViewerSocket::~ViewerSocket() {
  if (bridge_) bridge_->Cancel();
}

void ViewerSocket::Accept(const beast::http::request<beast::http::string_body>& upgrade) {
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.read_message_max(0);  // no cap in Beast (it would close the socket): OnRead drops and answers
  ws_.async_accept(upgrade, [self = shared_from_this()](beast::error_code ec) {
    if (ec) return;
    viewer::ViewerEvent event;
    *event.mutable_model() = self->context_.model;
    self->SendEvent(event);
    self->Read();
  });
}

void ViewerSocket::Read() {
  ws_.async_read_some(buffer_, kReadPieceBytes,
                      [self = shared_from_this()](beast::error_code ec, size_t bytes) { self->OnRead(ec, bytes); });
}

void ViewerSocket::OnRead(beast::error_code ec, size_t bytes) {
  if (ec) {  // closed by the page, or not WebSocket
    closed_ = true;
    if (bridge_) bridge_->Cancel();
    return;
  }
  message_bytes_ += bytes;
  // Kept only while it can still be handled: text within the larger (photo) limit.
  if (!ws_.got_text() || message_bytes_ > kMaxViewerPhotoRequestBytes) buffer_.consume(buffer_.size());
  if (ws_.is_message_done()) OnMessage(std::exchange(message_bytes_, 0));
  Read();
}

void ViewerSocket::OnMessage(size_t size) {
  if (!ws_.got_text()) {
    SendError(grpc::INVALID_ARGUMENT, "message: binary messages are not accepted (send ViewerRequest JSON as text)");
  } else if (size > kMaxViewerPhotoRequestBytes) {
    SendError(grpc::INVALID_ARGUMENT, absl::StrFormat("message: %d bytes, the limit is %d (a create_identity with a %d-byte photo)",
                                                      size, kMaxViewerPhotoRequestBytes, kMaxPhotoBytes));
  } else {
    Handle(std::string_view(static_cast<const char*>(buffer_.data().data()), buffer_.size()), size);
  }
  buffer_.consume(buffer_.size());
  if (size > kMaxViewerRequestBytes) buffer_.shrink_to_fit();  // a photo's megabytes are not kept
}

void ViewerSocket::Handle(std::string_view text, size_t size) {
  viewer::ViewerRequest request;
  const auto parsed = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(text.data(), text.size()), &request);
  if (!parsed.ok()) {
    return SendError(grpc::INVALID_ARGUMENT, "message: not a ViewerRequest: " + ToString(parsed.message()));
  }
  const bool photo = request.has_create_identity() && !request.create_identity().photo().empty();
  if (size > kMaxViewerRequestBytes && !photo) {
    return SendError(grpc::INVALID_ARGUMENT,
                     absl::StrFormat("message: %d bytes, the limit is %d", size, kMaxViewerRequestBytes));
  }
  switch (request.request_case()) {
    case viewer::ViewerRequest::kConfig:
      return StartStream(request.config());
    case viewer::ViewerRequest::kFrame:
      return ForwardFrame(request.frame());
    case viewer::ViewerRequest::kCreateIdentity:
      return CreateIdentity(std::move(*request.mutable_create_identity()));
    default:
      return SendError(grpc::INVALID_ARGUMENT, "message: empty request (set config, frame or create_identity)");
  }
}

void ViewerSocket::StartStream(const v1::StreamConfig& config) {
  if (bridge_) bridge_->Cancel();
  const ServerLimits& limits = context_.runtime.limits();
  auto output = OutputFromProto(config.output(), limits, "config.output");
  width_ = output.ok() ? output->width : 512;  // the service reports a bad output itself
  height_ = output.ok() ? output->height : 512;
  expr_dim_ = config.expr_dim() == 0 ? limits.expr_dim : config.expr_dim();
  format_ = config.output().format();
  received_.clear();
  std::erase_if(outbox_, [](const Outgoing& o) { return !o.binary.empty(); });  // the old stream's
  const uint64_t generation = ++generation_;
  AnimateBridge::Callbacks callbacks;
  callbacks.on_config = [post = Poster(), generation](const v1::StreamConfig& accepted) {
    viewer::ViewerEvent event;
    *event.mutable_config() = accepted;
    post([event, generation](ViewerSocket& s) {
      if (generation == s.generation_) s.SendEvent(event);
    });
  };
  callbacks.on_frame = [post = Poster(), generation](const v1::Frame& frame) {
    post([frame, generation](ViewerSocket& s) {
      if (generation == s.generation_) s.SendFrame(frame);
    });
  };
  callbacks.on_static = [post = Poster(), generation](const std::string& payload) {
    post([payload, generation](ViewerSocket& s) {
      if (generation == s.generation_) s.SendStatic(payload);
    });
  };
  callbacks.on_done = [post = Poster(), generation](const grpc::Status& status) {
    post([status, generation](ViewerSocket& s) { s.OnStreamDone(generation, status); });
  };
  bridge_ = AnimateBridge::Start(*context_.stub, config, std::move(callbacks));
}

void ViewerSocket::OnStreamDone(uint64_t generation, const grpc::Status& status) {
  if (generation != generation_) return;  // replaced by a newer config
  bridge_.reset();
  if (!status.ok()) SendError(status.error_code(), status.error_message(), /*stream_ended=*/true);
}

void ViewerSocket::ForwardFrame(const v1::FlameFrame& frame) {
  if (!bridge_) return SendError(grpc::FAILED_PRECONDITION, "frame: no stream (send a config first)");
  if (auto params = ParamsFromFrame(frame, expr_dim_, "frame"); !params.ok()) {
    return SendError(grpc::INVALID_ARGUMENT, std::string(params.status().message()));
  }
  if (frame.has_camera()) {
    auto camera = CameraFromProto(frame.camera(), width_, height_, context_.runtime.anchors(), "frame.camera");
    if (!camera.ok()) return SendError(grpc::INVALID_ARGUMENT, std::string(camera.status().message()));
  }
  if (received_.size() >= kMaxTrackedFrames) received_.erase(received_.begin());
  received_[frame.sequence()] = Clock::now();
  bridge_->Send(frame);
}

void ViewerSocket::CreateIdentity(v1::IdentitySpec spec) {
  struct Call {
    grpc::ClientContext context;
    v1::CreateIdentityRequest request;
    v1::Identity response;
  };
  auto call = std::make_shared<Call>();
  *call->request.mutable_spec() = std::move(spec);
  context_.stub->async()->CreateIdentity(&call->context, &call->request, &call->response,
                                         [post = Poster(), call](grpc::Status status) {
                                           post([call, status](ViewerSocket& s) {
                                             if (!status.ok()) return s.SendError(status.error_code(), status.error_message());
                                             viewer::ViewerEvent event;
                                             *event.mutable_identity() = call->response;
                                             s.SendEvent(event);
                                           });
                                         });
}

std::function<void(std::function<void(ViewerSocket&)>)> ViewerSocket::Poster() {
  return [weak = weak_from_this(), io = context_.io](std::function<void(ViewerSocket&)> fn) {
    boost::asio::post(*io, [weak, fn = std::move(fn)] {
      if (auto self = weak.lock()) fn(*self);
    });
  };
}

void ViewerSocket::SendEvent(const viewer::ViewerEvent& event) {
  outbox_.push_back({EventJson(event), "", false});
  Write();
}

void ViewerSocket::SendError(int code, const std::string& message, bool stream_ended) {
  viewer::ViewerEvent event;
  event.mutable_error()->set_code(code);
  event.mutable_error()->set_message(message);
  event.mutable_error()->set_stream_ended(stream_ended);
  SendEvent(event);
}

void ViewerSocket::SendFrame(const v1::Frame& frame) {
  std::erase_if(outbox_, [](const Outgoing& o) { return o.frame; });  // stale now
  viewer::ViewerEvent event;
  viewer::FrameInfo* info = event.mutable_frame();
  info->set_sequence(frame.sequence());
  info->set_format(frame.format());
  info->set_width(frame.width());
  info->set_height(frame.height());
  *info->mutable_timings() = frame.timings();
  info->set_bytes(static_cast<int64_t>(frame.payload().size()));
  if (auto it = received_.find(frame.sequence()); it != received_.end()) info->set_server_ms(MsSince(it->second));
  received_.erase(received_.begin(), received_.upper_bound(frame.sequence()));
  outbox_.push_back({EventJson(event), frame.payload(), true});
  Write();
}

void ViewerSocket::SendStatic(const std::string& payload) {
  viewer::ViewerEvent event;
  event.mutable_gaussian_static()->set_format(format_);
  event.mutable_gaussian_static()->set_bytes(static_cast<int64_t>(payload.size()));
  outbox_.push_back({EventJson(event), payload, false});
  Write();
}

void ViewerSocket::Write() {
  if (write_in_flight_ || closed_ || outbox_.empty()) return;
  writing_ = std::move(outbox_.front());
  outbox_.pop_front();
  write_in_flight_ = true;
  writing_binary_ = false;
  ws_.text(true);
  ws_.async_write(boost::asio::buffer(writing_.text),
                  [self = shared_from_this()](beast::error_code ec, size_t) { self->OnWrite(ec); });
}

void ViewerSocket::OnWrite(beast::error_code ec) {
  if (ec) {
    closed_ = true;
    return;
  }
  if (!writing_binary_ && !writing_.binary.empty()) {
    writing_binary_ = true;
    ws_.binary(true);
    ws_.async_write(boost::asio::buffer(writing_.binary),
                    [self = shared_from_this()](beast::error_code ec, size_t) { self->OnWrite(ec); });
    return;
  }
  write_in_flight_ = false;
  Write();
}

}  // namespace gaia
