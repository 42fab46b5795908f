#include "client/gaussian_stream_decoder.h"

#include "absl/strings/str_format.h"

namespace gaia::client {

absl::Status GaussianStreamDecoder::SetStatic(const std::string& payload) {
  absl::Status status;
  if (format_ == gaia::v1::RIG) {
    absl::StatusOr<std::shared_ptr<const RigStatic>> part = DecodeRigStatic(payload);
    if (part.ok()) rig_.emplace(std::move(*part), &pool_);
    status = part.status();
  } else if (format_ == gaia::v1::GAUSSIANS_Q) {
    absl::StatusOr<GaussianQuantizedStatic> part = DecodeGaussianQuantizedStatic(payload);
    if (part.ok()) quantized_ = std::move(*part);
    status = part.status();
  } else {
    absl::StatusOr<GaussianStaticPart> part = DecodeGaussianStatic(payload);
    if (part.ok()) raw_ = std::move(*part);
    status = part.status();
  }
  if (status.ok()) return status;
  return absl::InvalidArgumentError(absl::StrFormat("gaussian_static: %s", status.message()));
}

absl::StatusOr<uint64_t> GaussianStreamDecoder::Apply(const std::string& payload) {
  if (rig_) return rig_->Apply(payload);
  if (quantized_) return ApplyGaussianQuantized(payload, *quantized_, cloud_);
  if (raw_) return ApplyGaussianDynamic(payload, raw_->dynamic_index, raw_->cloud);
  return absl::FailedPreconditionError("a Gaussian frame before the gaussian_static part");
}

}  // namespace gaia::client
