// File: synthesis_network.h
//
// StyleGAN2's SynthesisNetwork, skip architecture (stylegan2.md §1.3), on HWC maps, or a tail of
// one (blocks from a resolution upward, fed another network's features: the AGORA-style fork):
//
//   b4:    x = conv1(const);                 img = torgb(x)
//   b≥8:   x = conv1(conv0↑2(x));            img = upsample2d(img) + torgb(x)
//
// Channels and the number of blocks are read from the weights (`prefix`.b{R}.conv0.weight etc.).
// Every layer takes the same style input w [w_in] (the mapped w broadcast over num_ws, truncated
// on all layers, as the generators here use it). With condition channels (AGORA), every conv
// layer's input is [x | Ĉ_r] (condition_maps.h); ToRGB layers take x alone. A Workspace holds every buffer and executor of
// one evaluation; Run allocates nothing.
//
//   ASSIGN_OR_RETURN(SynthesisNetwork net, SynthesisNetwork::Load(st, "synthesis", 4, {}));
//   SynthesisNetwork::Workspace ws = net.NewWorkspace(*backend);
//   net.Run(w.data(), nullptr, nullptr, ws, pool);      // ws.img(): [R, R, img_channels]
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/neural/condition_maps.h"
#include "core/generator/neural/synthesis_layer.h"

namespace gaia {

struct SynthesisBlock {
  int res = 0, cin = 0, cout = 0;
  std::vector<float> const_input;       // b4 only: [4, 4, Cout] (HWC)
  std::optional<SynthesisLayer> conv0;  // absent in b4
  SynthesisLayer conv1;
  ToRgbLayer torgb;
};

class SynthesisNetwork {
 public:
  struct Workspace {
    std::vector<ModulatedLayerState> conv0, conv1, torgb;  // [blocks] (conv0 of b4 unused)
    std::vector<float> x[2], deconv, fir_tmp, img[2], concat;
    int x_index = 0, img_index = 0;
    float* x_out() { return x[x_index].data(); }
    float* img_out() { return img[img_index].data(); }
  };

  // first_res: 4 for a whole network; for a tail, the first block's resolution (its input is
  // the feature map at first_res/2, with `first_cin` channels). condition_channels: Cc of every
  // conv layer (0: none).
  static absl::StatusOr<SynthesisNetwork> Load(const Safetensors& st, const std::string& prefix, int first_res,
                                               std::optional<float> conv_clamp, int condition_channels = 0);

  int first_res() const { return blocks_.front().res; }
  int resolution() const { return blocks_.back().res; }
  int img_channels() const { return blocks_.back().torgb.channels(); }
  int w_in() const { return blocks_.front().conv1.w_in(); }
  int first_cin() const { return blocks_.front().cin; }
  int condition_channels() const { return blocks_.front().conv1.condition_channels(); }
  int channels_at(int res) const;  // Cout of block b{res}; 0 if none
  const std::vector<SynthesisBlock>& blocks() const { return blocks_; }
  Workspace NewWorkspace(const ConvBackend& backend) const;

  // Runs blocks [first_res, stop_res] (stop_res 0: all). x_in / img_in: the feature map and skip
  // image at first_res/2 (null for a whole network). Results stay in ws.x_out() [r, r, C] and
  // ws.img_out() [r, r, img_channels] of the last block run. `condition` (required when
  // condition_channels() > 0) holds Ĉ_r at every conv input resolution.
  void Run(const float* w, const float* x_in, const float* img_in, Workspace& ws, ThreadPool* pool,
           int stop_res = 0, const ConditionMaps* condition = nullptr) const;

 private:
  std::vector<SynthesisBlock> blocks_;
};

}  // namespace gaia
