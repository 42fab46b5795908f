#include "core/generator/neural/mapping_network.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace gaia {

inline constexpr float kMappingLr = 0.01f;

absl::StatusOr<MappingNetwork> MappingNetwork::Load(const Safetensors& st, const std::string& prefix, int z_dim) {
  MappingNetwork m;
  m.z_dim_ = z_dim;
  int in = z_dim;
  if (st.Has(prefix + ".embed.weight")) {
    ASSIGN_OR_RETURN(m.embed_, LoadFullyConnected(st, prefix + ".embed", -1, -1, 1.0f, false));
    m.c_dim_ = m.embed_.in;
    in += m.embed_.out;
  }
  for (int k = 0; st.Has(absl::StrCat(prefix, ".fc", k, ".weight")); ++k) {
    ASSIGN_OR_RETURN(FullyConnected fc, LoadFullyConnected(st, absl::StrCat(prefix, ".fc", k), in, -1, kMappingLr, true));
    in = fc.out;
    m.fcs_.push_back(std::move(fc));
  }
  if (m.fcs_.empty()) return absl::InvalidArgumentError(absl::StrCat("safetensors: no tensor '", prefix, ".fc0.weight'"));
  m.w_dim_ = in;
  if (m.c_dim_ > 0 && m.embed_.out != m.w_dim_) {
    return absl::InvalidArgumentError(
        absl::StrCat("safetensors: tensor '", prefix, ".embed.weight' has ", m.embed_.out, " outputs, w_dim is ", m.w_dim_));
  }
  ASSIGN_OR_RETURN(m.w_avg_, st.ReadFloats(prefix + ".w_avg", {m.w_dim_}));
  return m;
}

void MappingNetwork::Map(std::span<const float> z, std::span<const float> c, float truncation_psi, std::span<float> w,
                         std::vector<float>& scratch) const {
  const int width = std::max({z_dim_ + (c_dim_ > 0 ? w_dim_ : 0), w_dim_});
  scratch.resize(2 * static_cast<size_t>(width));
  float* x = scratch.data();
  float* y = scratch.data() + width;
  std::copy(z.begin(), z.end(), x);
  Normalize2ndMoment({x, static_cast<size_t>(z_dim_)});
  if (c_dim_ > 0) {
    embed_.Apply(c.data(), x + z_dim_);
    Normalize2ndMoment({x + z_dim_, static_cast<size_t>(w_dim_)});
  }
  for (const FullyConnected& fc : fcs_) {
    fc.Apply(x, y);
    std::swap(x, y);
  }
  for (int i = 0; i < w_dim_; ++i) {
    w[i] = truncation_psi == 1.0f ? x[i] : w_avg_[i] + truncation_psi * (x[i] - w_avg_[i]);
  }
}

}  // namespace gaia
