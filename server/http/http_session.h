// File: http_session.h
//
// HttpSession: one HTTP/1.1 connection to the viewer port (Boost.Beast), keep-alive:
//
//   GET  /, /index.html, /viewer.js, /viewer.css   the embedded page (web_assets.h)
//   GET  /api/demo_track                           the demo FLAME track (viewer.proto DemoTrack)
//   POST /api/avatar.ply                           the current avatar as a .ply (ply_export.h)
//   GET  /ws (WebSocket upgrade)                   the page's socket (viewer_socket.h)
//
// Anything else is 404 (405 for another method); bodies over kMaxViewerRequestBytes are 413.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "server/http/viewer_context.h"

namespace gaia {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, ViewerContext& context);
  void Run() { Read(); }

 private:
  void Read();
  void OnRead(boost::beast::error_code ec);
  void Route();
  void Respond(boost::beast::http::status status, std::string_view content_type, std::string body);

  boost::beast::tcp_stream stream_;
  ViewerContext& context_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  bool keep_alive_ = false;
};

}  // namespace gaia
