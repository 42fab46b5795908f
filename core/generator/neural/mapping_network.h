// File: mapping_network.h
//
// StyleGAN2's MappingNetwork (stylegan2.md §1.2): z [z_dim] and a conditioning label c [c_dim]
// to the latent w [w_dim]:
//
//   x = normalize_2nd_moment(z);  if c_dim > 0: x = [x, normalize_2nd_moment(embed(c))]
//   x = fc_{L−1}(… fc_0(x))        lrelu, lr multiplier 0.01; L read from the weights
//   w = w_avg + ψ·(x − w_avg)      truncation of every layer (cutoff None)
//
// Tensors under `prefix`: embed.{weight [w_dim, c_dim], bias} (when c_dim > 0), fc{k}.{weight,
// bias}, w_avg [w_dim].
#pragma once

#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/neural/fully_connected.h"
#include "core/io/safetensors.h"

namespace gaia {

class MappingNetwork {
 public:
  static absl::StatusOr<MappingNetwork> Load(const Safetensors& st, const std::string& prefix, int z_dim);

  int z_dim() const { return z_dim_; }
  int c_dim() const { return c_dim_; }
  int w_dim() const { return w_dim_; }
  int num_layers() const { return static_cast<int>(fcs_.size()); }

  // z [z_dim], c [c_dim], w [w_dim]. Allocates nothing beyond two w_dim-sized scratch rows
  // held in `scratch` (resized on first use).
  void Map(std::span<const float> z, std::span<const float> c, float truncation_psi, std::span<float> w,
           std::vector<float>& scratch) const;

 private:
  int z_dim_ = 0, c_dim_ = 0, w_dim_ = 0;
  FullyConnected embed_;
  std::vector<FullyConnected> fcs_;
  std::vector<float> w_avg_;
};

}  // namespace gaia
