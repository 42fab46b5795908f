// File: viewer_server.h
//
// ViewerServer: gaia-server's browser viewer (--http-port; docs/viewer.md). Listens on
// host:port (0 = any free port) and serves HttpSessions on one io thread; the pages' frames come
// from the AvatarService over `channel`, the server's in-process channel.
//
//   auto viewer = ViewerServer::Start(runtime, server->InProcessChannel(args), "127.0.0.1", 0, modules);
//   std::printf("viewer on http://127.0.0.1:%d\n", (*viewer)->port());
#pragma once

#include <memory>
#include <string>
#include <thread>

#include <boost/asio/ip/tcp.hpp>
#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "server/http/viewer_context.h"

namespace gaia {

class ViewerServer {
 public:
  // UNAVAILABLE naming the address when it cannot listen.
  static absl::StatusOr<std::unique_ptr<ViewerServer>> Start(AvatarRuntime& runtime,
                                                             std::shared_ptr<grpc::Channel> channel,
                                                             const std::string& host, int port,
                                                             WebModules modules);
  ~ViewerServer();  // closes the listener and every connection (their streams are cancelled)

  int port() const { return port_; }

 private:
  explicit ViewerServer(ViewerContext context);
  void Accept();

  ViewerContext context_;
  boost::asio::ip::tcp::acceptor acceptor_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace gaia
