// File: viewer_socket.h
//
// ViewerSocket: one viewer page's WebSocket (docs/viewer.md). Text messages from the page are
// ViewerRequests in JSON (viewer.proto), parsed into the gaia.v1 messages themselves:
//
//   config           (re)starts the page's Animate stream (AnimateBridge) with this StreamConfig;
//                    its errors (unknown identity, resolution over --max-resolution, --max-streams)
//                    come back from the service as `error` events.
//   frame            FlameFrame, validated here with the service's own ParamsFromFrame /
//                    CameraFromProto (a bad one is an `error` event naming the field, and the
//                    stream goes on), then forwarded latest-wins.
//   create_identity  CreateIdentity on the service (content-addressed id) → `identity` event;
//                    with `photo` (base64, the proto3 JSON of bytes) the service fits a photo
//                    identity, exactly as over gRPC.
//
// The server sends ViewerEvents as text and, after each `frame` event, the image (or GAUSSIANS_*
// payload) as one binary message; a Gaussian stream's static part goes once, before its frames,
// as a `gaussian_static` event and one binary message. Frames waiting to be sent are replaced by
// newer ones (latest-wins on the way out too); a new config drops what the old stream queued.
// Malformed JSON, binary messages, text over kMaxViewerRequestBytes (other than a create_identity
// with a photo) and text over kMaxViewerPhotoRequestBytes are `error` events and the socket stays
// open: messages are read in pieces, and one over the limit is read to its end and dropped.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "server/http/animate_bridge.h"
#include "server/http/viewer_context.h"
#include "server/proto_convert.h"
#include "viewer.pb.h"

namespace gaia {

// Largest create_identity with a photo: a kMaxPhotoBytes photo in base64, plus a request's worth
// of JSON around it (14,046,552 bytes).
inline constexpr size_t kMaxViewerPhotoRequestBytes = (kMaxPhotoBytes + 2) / 3 * 4 + kMaxViewerRequestBytes;

class ViewerSocket : public std::enable_shared_from_this<ViewerSocket> {
 public:
  ViewerSocket(boost::beast::tcp_stream stream, ViewerContext& context);
  ~ViewerSocket();

  // Completes the WebSocket handshake of `upgrade`, then serves the page.
  void Accept(const boost::beast::http::request<boost::beast::http::string_body>& upgrade);

 private:
  using Clock = std::chrono::steady_clock;
  struct Outgoing {
    std::string text;
    std::string binary;  // frames and static parts: the binary message after `text`
    bool frame = false;  // a frame (replaced by a newer one while it waits)
  };

  void Read();
  void OnRead(boost::beast::error_code ec, size_t bytes);
  void OnMessage(size_t size);
  void Handle(std::string_view text, size_t size);
  void StartStream(const v1::StreamConfig& config);
  void ForwardFrame(const v1::FlameFrame& frame);
  void CreateIdentity(v1::IdentitySpec spec);

  // A function, callable from gRPC's threads after the socket is gone, that runs `fn` on the io
  // thread if the socket still exists.
  std::function<void(std::function<void(ViewerSocket&)>)> Poster();
  void OnStreamDone(uint64_t generation, const grpc::Status& status);
  void SendEvent(const viewer::ViewerEvent& event);
  void SendError(int code, const std::string& message, bool stream_ended = false);
  void SendFrame(const v1::Frame& frame);
  void SendStatic(const std::string& payload);
  void Write();
  void OnWrite(boost::beast::error_code ec);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  ViewerContext& context_;
  boost::beast::flat_buffer buffer_;  // the message being read (emptied once it is over the limit)
  size_t message_bytes_ = 0;           // of the message being read, so far
  std::deque<Outgoing> outbox_;
  Outgoing writing_;
  bool write_in_flight_ = false, writing_binary_ = false, closed_ = false;
  std::shared_ptr<AnimateBridge> bridge_;
  uint64_t generation_ = 0;  // of bridge_; events of older streams are ignored
  int expr_dim_ = 0, width_ = 0, height_ = 0;
  v1::OutputFormat format_ = v1::JPEG;  // of the stream
  std::map<uint64_t, Clock::time_point> received_;  // frame sequence → its receipt
};

}  // namespace gaia
