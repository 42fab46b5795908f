#include "server/http/http_session.h"

#include <chrono>

#include "absl/strings/str_format.h"
#include "server/http/ply_export.h"
#include "server/http/viewer_socket.h"
#include "server/http/web_assets.h"

namespace gaia {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;

constexpr std::chrono::seconds kIdleTimeout{30};
constexpr std::string_view kText = "text/plain; charset=utf-8";

// Browsers send Origin with WebSocket handshakes: only the server's own page may open one (other
// clients send none).
bool SameOrigin(const http::request<http::string_body>& request) {
  const auto origin = request.find(http::field::origin);
  if (origin == request.end()) return true;
  const std::string host(request[http::field::host]);
  return origin->value() == "http://" + host || origin->value() == "https://" + host;
}

}  // namespace

HttpSession::HttpSession(boost::asio::ip::tcp::socket socket, ViewerContext& context)
    : stream_(std::move(socket)), context_(context) {}

void HttpSession::Read() {
  parser_.emplace();
  parser_->body_limit(kMaxViewerRequestBytes);
  stream_.expires_after(kIdleTimeout);
  http::async_read(stream_, buffer_, *parser_,
                   [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
}

void HttpSession::OnRead(beast::error_code ec) {
  if (ec == http::error::body_limit) {
    keep_alive_ = false;
    return Respond(http::status::payload_too_large, kText,
                   absl::StrFormat("body: over %d bytes, the limit\n", kMaxViewerRequestBytes));
  }
  if (ec) return;  // closed, timed out or not HTTP
  Route();
}

void HttpSession::Route() {
  http::request<http::string_body>& request = parser_->get();
  keep_alive_ = request.keep_alive();
  const std::string target(request.target());
  const std::string path = target.substr(0, target.find('?'));
  if (path == "/ws" && beast::websocket::is_upgrade(request)) {
    if (!SameOrigin(request)) return Respond(http::status::forbidden, kText, "origin: not this server's page\n");
    std::make_shared<ViewerSocket>(std::move(stream_), context_)->Accept(parser_->release());
    return;
  }
  const bool get = request.method() == http::verb::get;
  if (const WebAsset* asset = FindWebAsset(path)) {
    if (!get) return Respond(http::status::method_not_allowed, kText, path + ": GET only\n");
    return Respond(http::status::ok, asset->content_type, std::string(asset->bytes));
  }
  if (path.starts_with("/modules/")) {
    if (!get) return Respond(http::status::method_not_allowed, kText, path + ": GET only\n");
    if (const std::string* js = context_.modules.Find(path)) return Respond(http::status::ok, "text/javascript; charset=utf-8", *js);
    return Respond(http::status::not_found, kText,
                   path + ": not found (gaia-server --web-modules: deploy/fetch-web-modules.sh installs the page's npm modules)\n");
  }
  if (path == "/api/demo_track") {
    if (!get) return Respond(http::status::method_not_allowed, kText, path + ": GET only\n");
    return Respond(http::status::ok, "application/json", context_.demo_track_json);
  }
  if (path == "/api/avatar.ply") {
    if (request.method() != http::verb::post) return Respond(http::status::method_not_allowed, kText, path + ": POST only\n");
    ExportPly(context_.runtime, request.body(), [self = shared_from_this()](PlyReply reply) {
      boost::asio::post(*self->context_.io, [self, reply = std::move(reply)]() mutable {
        self->Respond(static_cast<http::status>(reply.http_status), reply.content_type, std::move(reply.body));
      });
    });
    return;
  }
  Respond(http::status::not_found, kText, path + ": not found\n");
}

void HttpSession::Respond(http::status status, std::string_view content_type, std::string body) {
  auto response = std::make_shared<http::response<http::string_body>>(status, 11);
  response->set(http::field::content_type, std::string(content_type));
  response->set(http::field::cache_control, "no-cache");
  response->keep_alive(keep_alive_);
  response->body() = std::move(body);
  response->prepare_payload();
  http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code ec, size_t) {
    if (ec || !response->keep_alive()) {
      self->stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
      return;
    }
    self->Read();
  });
}

}  // namespace gaia
