#include "core/generator/neural/conv_onednn.h"

#include <unordered_map>

#include "core/util/onednn_engine.h"
#include "dnnl.hpp"

namespace gaia {
namespace {

using dnnl::memory;
using tag = dnnl::memory::format_tag;
using dt = dnnl::memory::data_type;

class OneDnnConv : public ConvExecutor {
 public:
  explicit OneDnnConv(const ConvShape& s) : stream_(OneDnnCpuEngine()) {
    const dnnl::engine& eng = OneDnnCpuEngine();
    const memory::desc src_md({1, s.cin, s.h, s.w}, dt::f32, tag::nhwc);
    const memory::desc dst_md({1, s.cout, s.out_h(), s.out_w()}, dt::f32, tag::nhwc);
    const memory::desc any_weights({s.cout, s.cin, 3, 3}, dt::f32, tag::any);
    dnnl::primitive_attr attr;
    attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    memory::desc weights_md, scratch_md;
    if (s.kind == ConvKind::kConv3x3) {
      const dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct,
                                              src_md, any_weights, dst_md, {1, 1}, {1, 1}, {1, 1});
      const dnnl::convolution_forward::primitive_desc pd(d, attr, eng);
      weights_md = pd.weights_desc();
      scratch_md = pd.scratchpad_desc();
      conv_ = dnnl::convolution_forward(pd);
    } else {
      const dnnl::deconvolution_forward::desc d(dnnl::prop_kind::forward_inference,
                                                dnnl::algorithm::deconvolution_direct, src_md, any_weights, dst_md,
                                                {2, 2}, {0, 0}, {0, 0});
      const dnnl::deconvolution_forward::primitive_desc pd(d, attr, eng);
      weights_md = pd.weights_desc();
      scratch_md = pd.scratchpad_desc();
      conv_ = dnnl::deconvolution_forward(pd);
    }
    src_ = memory(src_md, eng, DNNL_MEMORY_NONE);
    dst_ = memory(dst_md, eng, DNNL_MEMORY_NONE);
    user_weights_ = memory({{s.cout, s.cin, 3, 3}, dt::f32, tag::oihw}, eng, DNNL_MEMORY_NONE);
    weights_ = memory(weights_md, eng);
    scratch_ = memory(scratch_md, eng);
    reorder_ = dnnl::reorder(user_weights_, weights_);
    reorder_args_ = {{DNNL_ARG_FROM, user_weights_}, {DNNL_ARG_TO, weights_}};
    conv_args_ = {{DNNL_ARG_SRC, src_}, {DNNL_ARG_WEIGHTS, weights_}, {DNNL_ARG_DST, dst_},
                  {DNNL_ARG_SCRATCHPAD, scratch_}};
  }

  void Run(const float* x, const float* weight, float* y, ThreadPool*) override {
    user_weights_.set_data_handle(const_cast<float*>(weight));
    src_.set_data_handle(const_cast<float*>(x));
    dst_.set_data_handle(y);
    reorder_.execute(stream_, reorder_args_);
    conv_.execute(stream_, conv_args_);
    stream_.wait();
  }

 private:
  dnnl::stream stream_;
  dnnl::primitive conv_, reorder_;
  memory src_, dst_, user_weights_, weights_, scratch_;
  std::unordered_map<int, memory> reorder_args_, conv_args_;
};

class OneDnnBackend : public ConvBackend {
 public:
  std::string_view name() const override { return "onednn"; }
  std::unique_ptr<ConvExecutor> NewExecutor(const ConvShape& shape) const override {
    return std::make_unique<OneDnnConv>(shape);
  }
};

}  // namespace

std::unique_ptr<ConvBackend> NewOneDnnConvBackend() { return std::make_unique<OneDnnBackend>(); }

}  // namespace gaia
