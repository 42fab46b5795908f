#include "core/generator/neural/synthesis_network.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/generator/neural/upfirdn.h"
#include "core/util/status_macros.h"

namespace gaia {
namespace {

absl::Status Mismatch(const std::string& name, const std::string& what, int got, int want) {
  return absl::InvalidArgumentError(absl::StrCat("safetensors: tensor '", name, "': ", what, " ", got, ", expected ", want));
}

}  // namespace

absl::StatusOr<SynthesisNetwork> SynthesisNetwork::Load(const Safetensors& st, const std::string& prefix, int first_res,
                                                        std::optional<float> conv_clamp, int condition_channels) {
  SynthesisNetwork net;
  constexpr int kMaxResolution = 4096;
  for (int res = first_res; res <= kMaxResolution && st.Has(absl::StrCat(prefix, ".b", res, ".conv1.weight")); res *= 2) {
    const std::string b = absl::StrCat(prefix, ".b", res);
    SynthesisBlock block;
    block.res = res;
    if (res == 4) {
      ASSIGN_OR_RETURN(const SafetensorsTensor* c, st.Get(b + ".const"));
      block.cout = c->shape.empty() ? 0 : static_cast<int>(c->shape[0]);
      ASSIGN_OR_RETURN(std::vector<float> chw, st.ReadFloats(b + ".const", {block.cout, 4, 4}));
      block.const_input.resize(chw.size());
      for (int ch = 0; ch < block.cout; ++ch) {
        for (int p = 0; p < 16; ++p) block.const_input[p * block.cout + ch] = chw[ch * 16 + p];
      }
      ASSIGN_OR_RETURN(block.conv1, SynthesisLayer::Load(st, b + ".conv1", block.cout, 4, 1, conv_clamp, condition_channels));
    } else {
      ASSIGN_OR_RETURN(const SafetensorsTensor* w0, st.Get(b + ".conv0.weight"));
      if (w0->shape.size() != 4) return Mismatch(b + ".conv0.weight", "rank", static_cast<int>(w0->shape.size()), 4);
      block.cin = static_cast<int>(w0->shape[1]) - condition_channels;
      if (!net.blocks_.empty() && block.cin != net.blocks_.back().cout) {
        return Mismatch(b + ".conv0.weight", "input channels", block.cin, net.blocks_.back().cout);
      }
      ASSIGN_OR_RETURN(block.conv0, SynthesisLayer::Load(st, b + ".conv0", block.cin, res, 2, conv_clamp, condition_channels));
      ASSIGN_OR_RETURN(block.conv1,
                       SynthesisLayer::Load(st, b + ".conv1", block.conv0->cout(), res, 1, conv_clamp, condition_channels));
    }
    block.cout = block.conv1.cout();
    ASSIGN_OR_RETURN(block.torgb, ToRgbLayer::Load(st, b + ".torgb", block.cout, conv_clamp));
    const int w_in = net.blocks_.empty() ? block.conv1.w_in() : net.blocks_.front().conv1.w_in();
    for (int got : {block.conv0 ? block.conv0->w_in() : w_in, block.conv1.w_in(), block.torgb.w_in()}) {
      if (got != w_in) return Mismatch(b + ".*.affine.weight", "style inputs", got, w_in);
    }
    if (!net.blocks_.empty() && block.torgb.channels() != net.blocks_.front().torgb.channels()) {
      return Mismatch(b + ".torgb.weight", "output channels", block.torgb.channels(), net.blocks_.front().torgb.channels());
    }
    net.blocks_.push_back(std::move(block));
  }
  if (net.blocks_.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("safetensors: no tensor '", prefix, ".b", first_res, ".conv1.weight'"));
  }
  return net;
}

int SynthesisNetwork::channels_at(int res) const {
  for (const SynthesisBlock& b : blocks_) {
    if (b.res == res) return b.cout;
  }
  return 0;
}

SynthesisNetwork::Workspace SynthesisNetwork::NewWorkspace(const ConvBackend& backend) const {
  Workspace ws;
  size_t x_size = 0, deconv_size = 0, fir_size = 0, concat_size = 0;
  for (const SynthesisBlock& b : blocks_) {
    const size_t r = b.res;
    if (b.conv0) {
      ws.conv0.push_back(b.conv0->NewState(backend));
      const size_t h = r / 2;
      deconv_size = std::max(deconv_size, (2 * h + 1) * (2 * h + 1) * b.conv0->cout());
      fir_size = std::max(fir_size, 2 * h * (2 * h + 1) * b.conv0->cout());
      x_size = std::max(x_size, r * r * b.conv0->cout());
      concat_size = std::max(concat_size, h * h * (b.cin + b.conv0->condition_channels()));
    } else {
      ws.conv0.emplace_back();
    }
    ws.conv1.push_back(b.conv1.NewState(backend));
    ws.torgb.push_back(b.torgb.NewState());
    x_size = std::max(x_size, r * r * b.cout);
    concat_size = std::max(concat_size, r * r * (b.conv1.cin() + b.conv1.condition_channels()));
  }
  if (condition_channels() > 0) ws.concat.assign(concat_size, 0.0f);
  for (auto& x : ws.x) x.assign(x_size, 0.0f);
  ws.deconv.assign(deconv_size, 0.0f);
  ws.fir_tmp.assign(fir_size, 0.0f);
  const size_t img_size = static_cast<size_t>(resolution()) * resolution() * img_channels();
  for (auto& img : ws.img) img.assign(img_size, 0.0f);
  return ws;
}

void SynthesisNetwork::Run(const float* w, const float* x_in, const float* img_in, Workspace& ws, ThreadPool* pool,
                           int stop_res, const ConditionMaps* condition) const {
  auto cond = [&](int r) { return condition_channels() > 0 ? condition->at(r) : nullptr; };
  const float* x = x_in;
  const float* img = img_in;
  int xi = 1;  // the buffer x's last write went to (x_in counts as neither)
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const SynthesisBlock& b = blocks_[i];
    if (stop_res > 0 && b.res > stop_res) break;
    if (b.conv0) {
      float* mid = ws.x[1 - xi].data();
      b.conv0->Forward(w, x, ws.conv0[i], ws.deconv.data(), ws.fir_tmp.data(), mid, pool, cond(b.res / 2),
                       ws.concat.data());
      b.conv1.Forward(w, mid, ws.conv1[i], nullptr, nullptr, ws.x[xi].data(), pool, cond(b.res), ws.concat.data());
    } else {
      xi = 0;
      b.conv1.Forward(w, b.const_input.data(), ws.conv1[i], nullptr, nullptr, ws.x[xi].data(), pool, cond(b.res),
                      ws.concat.data());
    }
    x = ws.x[xi].data();
    ws.x_index = xi;
    const int next_img = img == ws.img[0].data() ? 1 : 0;
    float* img_out = ws.img[next_img].data();
    if (img != nullptr) Upsample2d(img, b.res / 2, b.res / 2, img_channels(), img_out, pool);
    b.torgb.Forward(w, x, b.res * b.res, ws.torgb[i], img_out, img != nullptr, pool);
    img = img_out;
    ws.img_index = next_img;
  }
}

}  // namespace gaia
