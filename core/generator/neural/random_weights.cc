#include "core/generator/neural/random_weights.h"

#include <algorithm>
#include <map>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/attributes/attribute_maps.h"
#include "core/io/safetensors.h"
#include "core/util/rng.h"

namespace gaia {
namespace {

using Tensors = std::map<std::string, std::pair<std::vector<int64_t>, std::vector<float>>>;

int64_t Numel(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

class Builder {
 public:
  explicit Builder(uint64_t seed) : rng_(seed) {}
  void Normal(const std::string& name, std::vector<int64_t> shape) {
    std::vector<float> v(Numel(shape));
    for (float& x : v) x = static_cast<float>(rng_.Normal());
    tensors_[name] = {std::move(shape), std::move(v)};
  }
  void Fill(const std::string& name, std::vector<int64_t> shape, float value) {
    tensors_[name] = {shape, std::vector<float>(Numel(shape), value)};
  }
  void Fc(const std::string& p, int in, int out, float bias = 0.0f) {
    Normal(p + ".weight", {out, in});
    Fill(p + ".bias", {out}, bias);
  }
  void Mapping(const std::string& p, int z_dim, int c_dim, int w_dim, int layers) {
    if (c_dim > 0) Fc(p + ".embed", c_dim, w_dim);
    for (int k = 0; k < layers; ++k) Fc(absl::StrCat(p, ".fc", k), k == 0 ? z_dim + (c_dim > 0 ? w_dim : 0) : w_dim, w_dim);
    Fill(p + ".w_avg", {w_dim}, 0.0f);
  }
  void Layer(const std::string& p, int cin, int cout, int w_in, int res) {
    Fc(p + ".affine", w_in, cin, 1.0f);
    Normal(p + ".weight", {cout, cin, 3, 3});
    Fill(p + ".bias", {cout}, 0.0f);
    Fill(p + ".noise_strength", {}, 0.0f);
    Normal(p + ".noise_const", {res, res});
  }
  void Synthesis(const std::string& p, const RandomNeuralConfig& c, int w_in, int first_res) {
    auto ch = [&](int res) { return std::min(c.channel_base / res, c.channel_max); };
    for (int res = first_res; res <= c.resolution; res *= 2) {
      const std::string b = absl::StrCat(p, ".b", res);
      if (res == 4) {
        Normal(b + ".const", {ch(4), 4, 4});
      } else {
        Layer(b + ".conv0", ch(res / 2), ch(res), w_in, res);
      }
      Layer(b + ".conv1", ch(res), ch(res), w_in, res);
      Fc(b + ".torgb.affine", w_in, ch(res), 1.0f);
      Normal(b + ".torgb.weight", {kAttrChannels, ch(res), 1, 1});
      Fill(b + ".torgb.bias", {kAttrChannels}, 0.0f);
    }
  }
  Tensors& tensors() { return tensors_; }

 private:
  SplitMix64 rng_;
  Tensors tensors_;
};

}  // namespace

std::string RandomNeuralWeights(const RandomNeuralConfig& c) {
  Builder b(c.seed);
  b.Mapping("mapping", c.z_dim, c.camera_dim + c.beta_dim, c.w_dim, c.map_layers);
  b.Synthesis("synthesis", c, c.w_dim, 4);
  b.Fill("zero_conv_position.weight", {3, 3, 1, 1}, 0.0f);
  b.Fill("zero_conv_position.bias", {3}, 0.0f);
  const int cond = c.expr_dim + 5;
  if (c.expression == "full") {
    b.Mapping("expression.mapping", c.w_dim, cond, c.w_dim, c.map_layers);
    b.Synthesis("expression.synthesis", c, c.w_dim, 4);
  } else if (c.expression == "fork") {
    b.Fc("expression.flame_mlp.0", cond, c.w_dim);
    b.Fc("expression.flame_mlp.2", c.w_dim, c.w_dim);
    b.Synthesis("expression.synthesis", c, 2 * c.w_dim, 2 * c.fork_resolution);
  }
  if (c.expression != "none") {
    b.Fill("expression.zero_conv.weight", {kAttrChannels, kAttrChannels, 1, 1}, 0.0f);
    b.Fill("expression.zero_conv.bias", {kAttrChannels}, 0.0f);
  }
  const std::map<std::string, std::string> metadata = {
      {"gaia.format", "gaia-neural-1"}, {"architecture", "skip"}, {"noise_mode", "const"},
      {"img_resolution", absl::StrCat(c.resolution)}, {"img_channels", absl::StrCat(kAttrChannels)},
      {"camera_dim", absl::StrCat(c.camera_dim)}, {"beta_dim", absl::StrCat(c.beta_dim)}, {"conv_clamp", "none"},
      {"expression", c.expression}, {"expression_fork_resolution", absl::StrCat(c.fork_resolution)},
      {"expression_expr_dim", absl::StrCat(c.expr_dim)}, {"source", "random (RandomNeuralWeights)"}};
  return SerializeSafetensors(b.tensors(), metadata);
}

}  // namespace gaia
