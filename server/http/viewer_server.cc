#include "server/http/viewer_server.h"

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_format.h"
#include "common/demo_track.h"
#include "common/flame_frame.h"
#include "core/head/face_anchors.h"
#include "core/head/procedural_head.h"
#include "server/http/http_session.h"

namespace gaia {
namespace {

using boost::asio::ip::tcp;

// The demo track's length and rate (as `gaia-client make-demo-track`'s defaults).
constexpr double kDemoSeconds = 6, kDemoFps = 25;

viewer::ViewerModel ModelOf(const AvatarRuntime& runtime) {
  viewer::ViewerModel model;
  runtime.FillModelInfo(model.mutable_info());
  const OrbitParams framing = FramingOrbit(runtime.anchors(), 0, 0, 1.0);
  for (int i = 0; i < 3; ++i) model.mutable_framing()->add_target(framing.target[i]);
  model.mutable_framing()->set_radius(framing.radius);
  model.mutable_framing()->set_normalized_focal(framing.normalized_focal);
  if (runtime.options().head_model == "procedural") {  // a FLAME npz's components have no names
    for (int i = 0; i < kProceduralNumSemanticExpr; ++i) model.add_expr_names(std::string(ProceduralExprName(i)));
    for (int i = 0; i < kProceduralNumSemanticShape; ++i) model.add_shape_names(std::string(ProceduralShapeName(i)));
  }
  return model;
}

std::string DemoTrackJson() {
  const FlameTrack track = MakeDemoTrack(kDemoSeconds, kDemoFps);
  viewer::DemoTrack demo;
  demo.set_fps(kDemoFps);
  for (int i = 0; i < track.num_frames(); ++i) {
    *demo.add_frames() = ToFlameFrame(track.frames[i], i, i / kDemoFps, track.has_eyelids);
  }
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  google::protobuf::util::MessageToJsonString(demo, &json, options);
  return json;
}

}  // namespace

ViewerServer::ViewerServer(ViewerContext context) : context_(std::move(context)), acceptor_(*context_.io) {}

absl::StatusOr<std::unique_ptr<ViewerServer>> ViewerServer::Start(AvatarRuntime& runtime,
                                                                  std::shared_ptr<grpc::Channel> channel,
                                                                  const std::string& host, int port,
                                                                  WebModules modules) {
  ViewerContext context{runtime, v1::AvatarService::NewStub(channel), std::make_shared<boost::asio::io_context>(),
                        ModelOf(runtime), DemoTrackJson(), std::move(modules)};
  std::unique_ptr<ViewerServer> server(new ViewerServer(std::move(context)));
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(host, ec);
  if (ec) return absl::InvalidArgumentError(absl::StrFormat("--host: '%s' is not an IP address (%s)", host, ec.message()));
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
  tcp::acceptor& acceptor = server->acceptor_;
  if (acceptor.open(endpoint.protocol(), ec); !ec) acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(boost::asio::socket_base::max_listen_connections, ec);
  if (ec) return absl::UnavailableError(absl::StrFormat("--http-port: cannot listen on %s:%d (%s)", host, port, ec.message()));
  server->port_ = acceptor.local_endpoint().port();
  server->Accept();
  server->thread_ = std::thread([io = server->context_.io] { io->run(); });
  return server;
}

ViewerServer::~ViewerServer() {
  context_.io->stop();
  thread_.join();
}

void ViewerServer::Accept() {
  acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<HttpSession>(std::move(socket), context_)->Run();
    Accept();
  });
}

}  // namespace gaia
