// File: metrics_endpoint.h
//
// MetricsEndpoint: serves GET /metrics (Prometheus text format 0.0.4, prometheus-cpp's
// TextSerializer over the given collectables) on host:port from one io thread (Boost.Beast).
// It replaces prometheus-cpp's civetweb Exposer, whose worker threads run on ~100 KiB stacks:
// with Ceres in the server (core/photo) glog's and METIS's static TLS (~60 KiB) live in every
// thread's stack, and a scrape overflowed what was left (SIGSEGV in mg_printf). Threads started
// here have the default stack.
//
//   auto endpoint = MetricsEndpoint::Start("127.0.0.1", 0, {registry, collector});
//   (*endpoint)->port();
#pragma once

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <prometheus/collectable.h>

#include "absl/status/statusor.h"

namespace gaia {

class MetricsEndpoint {
 public:
  // UNAVAILABLE naming the address when it cannot listen.
  static absl::StatusOr<std::unique_ptr<MetricsEndpoint>> Start(
      const std::string& host, int port, std::vector<std::shared_ptr<prometheus::Collectable>> collectables);
  ~MetricsEndpoint();  // stops the io thread; open connections are closed

  int port() const { return port_; }

 private:
  explicit MetricsEndpoint(std::vector<std::shared_ptr<prometheus::Collectable>> collectables);
  void Accept();
  std::string Scrape() const;

  std::vector<std::shared_ptr<prometheus::Collectable>> collectables_;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace gaia
