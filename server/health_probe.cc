#include "server/health_probe.h"

#include "common/channel_credentials.h"

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <vector>

namespace gaia {
namespace {

constexpr int kServingStatusServing = 1;

std::string EncodeRequest(const std::string& service) {
  std::string bytes;
  bytes.push_back('\x0a');  // field 1, length-delimited
  for (size_t n = service.size(); ; n >>= 7) {  // varint length
    bytes.push_back(static_cast<char>((n & 0x7F) | (n >= 0x80 ? 0x80 : 0)));
    if (n < 0x80) break;
  }
  bytes.append(service);
  return bytes;
}

// The status field (1, varint) of a HealthCheckResponse; 0 (UNKNOWN) when absent.
int DecodeStatus(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 0x08 ? static_cast<unsigned char>(bytes[1]) : 0;
}

}  // namespace

HealthResult ProbeHealth(const std::string& address, const std::string& service, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::system_clock::now() + timeout;
  auto credentials = ChannelCredentialsFromEnvironment();
  if (!credentials.ok()) return {HealthOutcome::kConnectFailure, std::string(credentials.status().message())};
  auto channel = grpc::CreateChannel(address, *credentials);
  if (!channel->WaitForConnected(deadline)) {
    return {HealthOutcome::kConnectFailure, "no connection to " + address};
  }
  grpc::GenericStub stub(channel);
  grpc::Slice slice(EncodeRequest(service));
  grpc::ByteBuffer request(&slice, 1), response;
  grpc::ClientContext ctx;
  ctx.set_deadline(deadline);
  grpc::CompletionQueue cq;
  auto call = stub.PrepareUnaryCall(&ctx, "/grpc.health.v1.Health/Check", request, &cq);
  call->StartCall();
  grpc::Status status;
  call->Finish(&response, &status, reinterpret_cast<void*>(1));
  void* tag;
  bool ok;
  cq.Next(&tag, &ok);
  if (!status.ok()) return {HealthOutcome::kRpcFailure, "Check: " + status.error_message()};
  std::vector<grpc::Slice> slices;
  response.Dump(&slices);
  std::string bytes;
  for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  const int serving = DecodeStatus(bytes);
  if (serving != kServingStatusServing) {
    return {HealthOutcome::kNotServing, "status " + std::to_string(serving) + " (1 = SERVING)"};
  }
  return {HealthOutcome::kServing, "SERVING"};
}

}  // namespace gaia
