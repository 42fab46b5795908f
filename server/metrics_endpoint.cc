#include "server/metrics_endpoint.h"

#include <chrono>
#include <functional>
#include <utility>

#include <boost/asio/ip/address.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <prometheus/text_serializer.h>

namespace gaia {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
using tcp = boost::asio::ip::tcp;

// One connection: read a request, answer it, close (Prometheus opens one per scrape).
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::function<std::string()> scrape)
      : stream_(std::move(socket)), scrape_(std::move(scrape)) {}

  void Run() {
    stream_.expires_after(std::chrono::seconds(10));
    http::async_read(stream_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
  }

 private:
  void OnRead(beast::error_code ec) {
    if (ec) return;
    response_.version(request_.version());
    response_.keep_alive(false);
    const bool metrics = request_.target() == "/metrics" || request_.target().starts_with("/metrics?");
    if (request_.method() != http::verb::get || !metrics) {
      response_.result(request_.method() != http::verb::get && metrics ? http::status::method_not_allowed
                                                                      : http::status::not_found);
      response_.set(http::field::content_type, "text/plain; charset=utf-8");
      response_.body() = "GET /metrics\n";
    } else {
      response_.result(http::status::ok);
      response_.set(http::field::content_type, "text/plain; version=0.0.4; charset=utf-8");
      response_.body() = scrape_();
    }
    response_.prepare_payload();
    http::async_write(stream_, response_, [self = shared_from_this()](beast::error_code, size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
  std::function<std::string()> scrape_;
};

}  // namespace

MetricsEndpoint::MetricsEndpoint(std::vector<std::shared_ptr<prometheus::Collectable>> collectables)
    : collectables_(std::move(collectables)), acceptor_(io_) {}

absl::StatusOr<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::Start(
    const std::string& host, int port, std::vector<std::shared_ptr<prometheus::Collectable>> collectables) {
  std::unique_ptr<MetricsEndpoint> e(new MetricsEndpoint(std::move(collectables)));
  beast::error_code ec;
  const auto address = boost::asio::ip::make_address(host, ec);
  const std::string where = host + ":" + std::to_string(port);
  if (ec) return absl::UnavailableError("metrics: cannot listen on " + where + ": " + ec.message());
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
  e->acceptor_.open(endpoint.protocol(), ec);
  if (!ec) e->acceptor_.set_option(boost::asio::socket_base::reuse_address(true), ec);
  if (!ec) e->acceptor_.bind(endpoint, ec);
  if (!ec) e->acceptor_.listen(boost::asio::socket_base::max_listen_connections, ec);
  if (ec) return absl::UnavailableError("metrics: cannot listen on " + where + ": " + ec.message());
  e->port_ = e->acceptor_.local_endpoint().port();
  e->Accept();
  e->thread_ = std::thread([raw = e.get()] { raw->io_.run(); });
  return e;
}

MetricsEndpoint::~MetricsEndpoint() {
  io_.stop();
  if (thread_.joinable()) thread_.join();
}

void MetricsEndpoint::Accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;
    std::make_shared<Session>(std::move(socket), [this] { return Scrape(); })->Run();
    Accept();
  });
}

std::string MetricsEndpoint::Scrape() const {
  std::vector<prometheus::MetricFamily> families;
  for (const auto& c : collectables_) {
    std::vector<prometheus::MetricFamily> more = c->Collect();
    families.insert(families.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace gaia
