// File: viewer_client.h — a Boost.Beast client of the viewer port for tests (loopback only):
// plain HTTP requests, and the page's WebSocket with its JSON events (viewer.proto) and images.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace gaia {

struct HttpReply {
  int status = 0;
  std::string content_type;
  std::string body;
};

using HttpHeaders = std::vector<std::pair<boost::beast::http::field, std::string>>;

inline HttpReply HttpRequest(int port, boost::beast::http::verb verb, const std::string& target,
                             const std::string& body = "", const HttpHeaders& headers = {}) {
  namespace http = boost::beast::http;
  boost::asio::io_context io;
  boost::beast::tcp_stream stream(io);
  stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> request(verb, target, 11);
  request.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  for (const auto& [field, value] : headers) request.set(field, value);
  request.body() = body;
  request.prepare_payload();
  http::write(stream, request);
  boost::beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(256 << 20);
  http::read(stream, buffer, parser);
  const auto& response = parser.get();
  return {static_cast<int>(response.result_int()), std::string(response[http::field::content_type]), response.body()};
}

class ViewerSocketClient {
 public:
  explicit ViewerSocketClient(int port) : ws_(io_) {
    ws_.next_layer().connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1", "/ws");
  }

  void Send(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }
  void Send(const nlohmann::json& request) { Send(request.dump()); }
  void SendBinary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(boost::asio::buffer(bytes));
  }

  // The next text message, parsed (images before it are skipped).
  nlohmann::json ReadEvent() {
    for (;;) {
      boost::beast::flat_buffer buffer;
      ws_.read(buffer);
      if (ws_.got_text()) return nlohmann::json::parse(boost::beast::buffers_to_string(buffer.data()));
    }
  }
  // The next event that has `key` ("frame", "error", ...), skipping others.
  nlohmann::json ReadEvent(const std::string& key) {
    for (;;) {
      nlohmann::json event = ReadEvent();
      if (event.contains(key)) return event[key];
    }
  }
  // The image after a `frame` event.
  std::string ReadImage() {
    boost::beast::flat_buffer buffer;
    ws_.read(buffer);
    return boost::beast::buffers_to_string(buffer.data());
  }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
};

}  // namespace gaia
