// File: viewer_context.h — what every viewer connection shares: the runtime (limits, executor,
// registry), the in-process AvatarService stub, and the io_context its handlers run on (one
// thread, so a connection's handlers never run concurrently).
#pragma once

#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>

#include "gaia/v1/avatar.grpc.pb.h"
#include "server/avatar_runtime.h"
#include "server/http/web_modules.h"
#include "viewer.pb.h"

namespace gaia {

// Largest text message a page may send (a ViewerRequest; a create_identity with a photo may be
// larger: kMaxViewerPhotoRequestBytes, viewer_socket.h), and largest HTTP request body.
inline constexpr size_t kMaxViewerRequestBytes = 64 << 10;

struct ViewerContext {
  AvatarRuntime& runtime;
  std::unique_ptr<v1::AvatarService::Stub> stub;  // over the server's in-process channel
  std::shared_ptr<boost::asio::io_context> io;   // shared: gRPC callbacks may post after it stopped
  viewer::ViewerModel model;                      // sent to each page on connect
  std::string demo_track_json;                    // GET /api/demo_track
  WebModules modules;                             // GET /modules/NAME (--web-modules)
};

}  // namespace gaia
