#include "server/http/ply_export.h"

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_format.h"
#include "core/io/ply.h"

namespace gaia {
namespace {

// Like the service's unary limit: work waiting for the executor at most.
constexpr size_t kMaxQueuedJobs = 256;

PlyReply Error(int http_status, const std::string& message) {
  return {http_status, "text/plain; charset=utf-8", message + "\n"};
}

}  // namespace

void ExportPly(AvatarRuntime& runtime, const std::string& request_json, std::function<void(PlyReply)> done) {
  v1::RenderRequest request;
  if (const auto parsed = google::protobuf::util::JsonStringToMessage(request_json, &request); !parsed.ok()) {
    return done(Error(400, "body: not a RenderRequest: " + std::string(parsed.message().data(), parsed.message().size())));
  }
  if (!runtime.registry().Find(request.identity_id())) {
    return done(Error(404, "identity_id: no identity '" + request.identity_id() + "'"));
  }
  auto params = ParamsFromFrame(request.frame(), runtime.limits().expr_dim, "frame");
  if (!params.ok()) return done(Error(400, std::string(params.status().message())));
  if (const size_t queued = runtime.executor().queued(); queued >= kMaxQueuedJobs) {
    return done(Error(503, absl::StrFormat("server busy: %d jobs queued, the limit is %d", queued, kMaxQueuedJobs)));
  }
  runtime.executor().Post([&runtime, id = request.identity_id(), params = *std::move(params), done = std::move(done)] {
    auto identity = runtime.IdentityFor(id);
    if (!identity.ok()) return done(Error(404, std::string(identity.status().message())));
    std::unique_ptr<Avatar> avatar = runtime.NewAvatar(*identity, /*gaussian_output=*/false);
    auto ply = SerializeGaussianPly(avatar->Animate(params));
    done(ply.ok() ? PlyReply{200, "application/octet-stream", *std::move(ply)}
                  : Error(500, std::string(ply.status().message())));
  });
}

}  // namespace gaia
