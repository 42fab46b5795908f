#include "core/face/onednn_conv.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "core/face/nn_reference.h"
#include "core/util/onednn_engine.h"
#include "dnnl.hpp"

namespace gaia {
namespace {

using dnnl::memory;
using tag = dnnl::memory::format_tag;
using dt = dnnl::memory::data_type;

dnnl::primitive_attr Attributes(Activation activation) {
  dnnl::post_ops ops;
  if (activation == Activation::kRelu) ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
  if (activation == Activation::kRelu6) ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_clip, 0.0f, 6.0f);
  dnnl::primitive_attr attr;
  attr.set_post_ops(ops);
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  return attr;
}

// The user's weights: HWIO as {O, I, H, W} with tag hwio, or depthwise [k][k][c][1] as the
// grouped {G, 1, 1, H, W} with tag hwigo.
memory::desc UserWeightsDesc(const ConvGeometry& g) {
  if (g.depthwise) return memory::desc({g.in_channels, 1, 1, g.kernel, g.kernel}, dt::f32, tag::hwigo);
  return memory::desc({g.out_channels, g.in_channels, g.kernel, g.kernel}, dt::f32, tag::hwio);
}

memory::desc AnyWeightsDesc(const ConvGeometry& g) {
  if (g.depthwise) return memory::desc({g.in_channels, 1, 1, g.kernel, g.kernel}, dt::f32, tag::any);
  return memory::desc({g.out_channels, g.in_channels, g.kernel, g.kernel}, dt::f32, tag::any);
}

}  // namespace

struct OneDnnConv::Impl {
  dnnl::convolution_forward conv;
  memory::desc src_md, dst_md, scratch_md;
  memory weights, bias;
  bool has_bias = false;
};

OneDnnConv::OneDnnConv(const ConvGeometry& g, std::span<const float> filters, std::span<const float> bias,
                       Activation activation)
    : geometry_(g), impl_(std::make_unique<Impl>()) {
  const dnnl::engine& eng = OneDnnCpuEngine();
  const SamePadding py = SamePaddingFor(g.in_height, g.kernel, g.stride);
  const SamePadding px = SamePaddingFor(g.in_width, g.kernel, g.stride);
  impl_->src_md = memory::desc({1, g.in_channels, g.in_height, g.in_width}, dt::f32, tag::nhwc);
  impl_->dst_md = memory::desc({1, g.out_channels, py.out, px.out}, dt::f32, tag::nhwc);
  impl_->has_bias = !bias.empty();
  const memory::desc bias_md = impl_->has_bias ? memory::desc({g.out_channels}, dt::f32, tag::x) : memory::desc();
  const dnnl::convolution_forward::desc desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct,
                                             impl_->src_md, AnyWeightsDesc(g), bias_md, impl_->dst_md,
                                             {g.stride, g.stride}, {py.before, px.before}, {py.after, px.after});
  const dnnl::convolution_forward::primitive_desc pd(desc, Attributes(activation), eng);
  impl_->conv = dnnl::convolution_forward(pd);
  impl_->scratch_md = pd.scratchpad_desc();

  std::vector<float> user(filters.begin(), filters.end());
  memory user_weights(UserWeightsDesc(g), eng, user.data());
  impl_->weights = memory(pd.weights_desc(), eng);
  dnnl::stream stream(eng);
  dnnl::reorder(user_weights, impl_->weights).execute(stream, user_weights, impl_->weights);
  stream.wait();
  if (impl_->has_bias) {
    impl_->bias = memory(bias_md, eng);
    std::copy(bias.begin(), bias.end(), static_cast<float*>(impl_->bias.get_data_handle()));
  }
}

OneDnnConv::~OneDnnConv() = default;

int OneDnnConv::out_height() const { return SamePaddingFor(geometry_.in_height, geometry_.kernel, geometry_.stride).out; }
int OneDnnConv::out_width() const { return SamePaddingFor(geometry_.in_width, geometry_.kernel, geometry_.stride).out; }

void OneDnnConv::Run(const float* x, float* y) const {
  const dnnl::engine& eng = OneDnnCpuEngine();
  const std::unique_ptr<uint8_t[]> scratch(new uint8_t[std::max<size_t>(impl_->scratch_md.get_size(), 1)]);
  memory src(impl_->src_md, eng, const_cast<float*>(x));
  memory dst(impl_->dst_md, eng, y);
  memory scratchpad(impl_->scratch_md, eng, scratch.get());
  std::unordered_map<int, memory> args = {{DNNL_ARG_SRC, src},
                                          {DNNL_ARG_WEIGHTS, impl_->weights},
                                          {DNNL_ARG_DST, dst},
                                          {DNNL_ARG_SCRATCHPAD, scratchpad}};
  if (impl_->has_bias) args.emplace(DNNL_ARG_BIAS, impl_->bias);
  dnnl::stream stream(eng);
  impl_->conv.execute(stream, args);
  stream.wait();
}

}  // namespace gaia
