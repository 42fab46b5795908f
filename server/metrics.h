// File: metrics.h
//
// ServerMetrics: the Prometheus metrics of gaia-server (prometheus-cpp), served by a MetricsEndpoint
// (metrics_endpoint.h) on --metrics-port. Base units, counters end in _total, no identity or stream ids in labels:
//
//   gaia_streams_active                       gauge
//   gaia_streams_total / gaia_streams_rejected_total{reason}     counters
//   gaia_frames_in_total / gaia_frames_rendered_total            counters
//   gaia_frames_dropped_total{reason="stale"}                    counter
//   gaia_frame_stage_seconds{stage=lbs|expression|lift|skin|render|encode|queue}  histogram
//   gaia_frame_latency_seconds                receipt of a frame → its response queued, histogram
//   gaia_identity_generate_seconds            histogram
//   gaia_identity_cache_{hits,misses,evictions}_total, gaia_identity_cache_{bytes,entries}
//   gaia_out_bytes_total{output=jpeg|png|gaussians}               counter
//   gaia_build_info{version,grpc_version}     gauge = 1
#pragma once

#include <memory>
#include <string>

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include "gaia/v1/avatar.pb.h"
#include "server/identity_cache.h"
#include "server/metrics_endpoint.h"

namespace gaia {

class ServerMetrics {
  std::shared_ptr<prometheus::Registry> registry_;  // first: the members below register in it

 public:
  explicit ServerMetrics(const IdentityCache& cache);

  // Serves /metrics on `address` ("127.0.0.1:0" picks a port); returns the bound port.
  int Serve(const std::string& address);

  prometheus::Gauge& streams_active;
  prometheus::Counter& streams_total;
  prometheus::Counter& frames_in;
  prometheus::Counter& frames_rendered;
  prometheus::Counter& frames_dropped_stale;
  prometheus::Histogram& frame_latency;
  prometheus::Histogram& identity_generate;

  void StreamRejected(const std::string& reason);
  // Per frame; the series are resolved once, so these take no lookup and allocate nothing.
  void ObserveStages(const v1::StageTimings& timings);
  void BytesOut(v1::OutputFormat format, size_t bytes);

 private:
  prometheus::Family<prometheus::Counter>& rejected_;
  prometheus::Family<prometheus::Histogram>& stages_;
  prometheus::Family<prometheus::Counter>& bytes_out_;
  prometheus::Histogram &lbs_, &expression_, &lift_, &skin_, &render_, &encode_, &queue_;  // of stages_
  prometheus::Counter &jpeg_bytes_, &png_bytes_, &gaussian_bytes_;                       // of bytes_out_
  std::shared_ptr<prometheus::Collectable> cache_collector_;
  std::unique_ptr<MetricsEndpoint> endpoint_;
};

}  // namespace gaia
