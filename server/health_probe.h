// File: health_probe.h
//
// A grpc.health.v1.Health/Check client with grpc_health_probe's outcome codes, for the
// gaia-healthcheck binary (Docker HEALTHCHECK, compose) and tests. The two messages have one
// field each (HealthCheckRequest{string service = 1}, HealthCheckResponse{ServingStatus status =
// 1}, grpc/grpc:doc/health-checking.md), so they are encoded here rather than generated.
#pragma once

#include <chrono>
#include <string>

namespace gaia {

enum class HealthOutcome : int {
  kServing = 0,         // exit 0
  kConnectFailure = 2,  // no connection within the timeout
  kRpcFailure = 3,      // the Check RPC returned an error (e.g. NOT_FOUND for an unknown service)
  kNotServing = 4,      // answered, but not SERVING
};

struct HealthResult {
  HealthOutcome outcome;
  std::string detail;   // what happened, for the log
};

HealthResult ProbeHealth(const std::string& address, const std::string& service, std::chrono::milliseconds timeout);

}  // namespace gaia
