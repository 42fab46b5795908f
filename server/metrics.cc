#include "server/metrics.h"

#include <cstdio>
#include <cstdlib>

#include <grpcpp/grpcpp.h>
#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

namespace gaia {
namespace {

using prometheus::BuildCounter;
using prometheus::BuildGauge;
using prometheus::BuildHistogram;

// 1 ms … 2 s.
prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {0.001, 0.002, 0.005, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.2, 0.5, 1, 2};
}

// The identity cache's own counters, read at scrape time.
class CacheCollector : public prometheus::Collectable {
 public:
  explicit CacheCollector(const IdentityCache& cache) : cache_(cache) {}
  std::vector<prometheus::MetricFamily> Collect() const override {
    const IdentityCacheStats s = cache_.stats();
    return {Family("gaia_identity_cache_hits_total", "Identity cache hits", prometheus::MetricType::Counter, s.hits),
            Family("gaia_identity_cache_misses_total", "Identity cache misses (regenerations)",
                   prometheus::MetricType::Counter, s.misses),
            Family("gaia_identity_cache_evictions_total", "Identities evicted under the budget",
                   prometheus::MetricType::Counter, s.evictions),
            Family("gaia_identity_cache_bytes", "Bytes held by cached identities", prometheus::MetricType::Gauge,
                   static_cast<double>(s.bytes)),
            Family("gaia_identity_cache_entries", "Cached identities", prometheus::MetricType::Gauge,
                   static_cast<double>(s.entries))};
  }

 private:
  static prometheus::MetricFamily Family(const std::string& name, const std::string& help,
                                         prometheus::MetricType type, double value) {
    prometheus::MetricFamily f;
    f.name = name;
    f.help = help;
    f.type = type;
    prometheus::ClientMetric m;
    if (type == prometheus::MetricType::Counter) {
      m.counter.value = value;
    } else {
      m.gauge.value = value;
    }
    f.metric.push_back(m);
    return f;
  }
  const IdentityCache& cache_;
};

}  // namespace

ServerMetrics::ServerMetrics(const IdentityCache& cache)
    : registry_(std::make_shared<prometheus::Registry>()),
      streams_active(BuildGauge().Name("gaia_streams_active").Help("Open Animate streams").Register(*registry_).Add({})),
      streams_total(BuildCounter().Name("gaia_streams_total").Help("Animate streams accepted").Register(*registry_).Add({})),
      frames_in(BuildCounter().Name("gaia_frames_in_total").Help("FLAME frames received").Register(*registry_).Add({})),
      frames_rendered(BuildCounter().Name("gaia_frames_rendered_total").Help("Frames produced (rendered or packed)").Register(*registry_).Add({})),
      frames_dropped_stale(BuildCounter().Name("gaia_frames_dropped_total").Help("Frames dropped").Register(*registry_).Add({{"reason", "stale"}})),
      frame_latency(BuildHistogram().Name("gaia_frame_latency_seconds").Help("Receipt of a frame to its response queued").Register(*registry_).Add({}, LatencyBuckets())),
      identity_generate(BuildHistogram().Name("gaia_identity_generate_seconds").Help("Identity generation (cache misses)").Register(*registry_).Add({}, prometheus::Histogram::BucketBoundaries{0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5})),
      rejected_(BuildCounter().Name("gaia_streams_rejected_total").Help("Animate streams refused").Register(*registry_)),
      stages_(BuildHistogram().Name("gaia_frame_stage_seconds").Help("Time per frame stage").Register(*registry_)),
      bytes_out_(BuildCounter().Name("gaia_out_bytes_total").Help("Payload bytes sent").Register(*registry_)),
      lbs_(stages_.Add({{"stage", "lbs"}}, LatencyBuckets())),
      expression_(stages_.Add({{"stage", "expression"}}, LatencyBuckets())),
      lift_(stages_.Add({{"stage", "lift"}}, LatencyBuckets())),
      skin_(stages_.Add({{"stage", "skin"}}, LatencyBuckets())),
      render_(stages_.Add({{"stage", "render"}}, LatencyBuckets())),
      encode_(stages_.Add({{"stage", "encode"}}, LatencyBuckets())),
      queue_(stages_.Add({{"stage", "queue"}}, LatencyBuckets())),
      jpeg_bytes_(bytes_out_.Add({{"output", "jpeg"}})),
      png_bytes_(bytes_out_.Add({{"output", "png"}})),
      gaussian_bytes_(bytes_out_.Add({{"output", "gaussians"}})),
      cache_collector_(std::make_shared<CacheCollector>(cache)) {
  BuildGauge()
      .Name("gaia_build_info")
      .Help("Build information")
      .Register(*registry_)
      .Add({{"version", "0.1.0"}, {"grpc_version", grpc::Version()}})
      .Set(1);
}

int ServerMetrics::Serve(const std::string& address) {
  const size_t colon = address.rfind(':');
  const std::string host = colon == std::string::npos ? address : address.substr(0, colon);
  const int port = colon == std::string::npos ? 0 : std::atoi(address.c_str() + colon + 1);
  auto endpoint = MetricsEndpoint::Start(host, port, {registry_, cache_collector_});
  if (!endpoint.ok()) {
    std::fprintf(stderr, "gaia-server: %s\n", std::string(endpoint.status().message()).c_str());
    return 0;
  }
  endpoint_ = *std::move(endpoint);
  return endpoint_->port();
}

void ServerMetrics::StreamRejected(const std::string& reason) { rejected_.Add({{"reason", reason}}).Increment(); }

void ServerMetrics::ObserveStages(const v1::StageTimings& t) {
  lbs_.Observe(t.lbs_ms() / 1000.0);
  expression_.Observe(t.expression_ms() / 1000.0);
  lift_.Observe(t.lift_ms() / 1000.0);
  skin_.Observe(t.skin_ms() / 1000.0);
  render_.Observe(t.render_ms() / 1000.0);
  encode_.Observe(t.encode_ms() / 1000.0);
  queue_.Observe(t.queue_ms() / 1000.0);
}

void ServerMetrics::BytesOut(v1::OutputFormat format, size_t bytes) {
  prometheus::Counter& counter = format == v1::PNG ? png_bytes_ : (format == v1::JPEG ? jpeg_bytes_ : gaussian_bytes_);
  counter.Increment(static_cast<double>(bytes));
}

}  // namespace gaia
