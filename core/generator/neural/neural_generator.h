// File: neural_generator.h
//
// NeuralGenerator: GAIA's two-branch StyleGAN2 generator (GAIA Sec. 3.2.3, Eq. 4–5) run from a
// weight file in GAIA's safetensors layout (docs/neural.md), behind the generator.h interface:
//
//   identity    c = [π (camera_dim = 25 or 0) | β[0:beta_dim]],  w_s = M(z, c) truncated by ψ_trunc
//               Ā = B_s(w_s) at T×T×22, then GGHead's zero_conv_position (1×1, 3→3) on
//               channels 0–2 when present                                           (Eq. 4)
//   expression  ψ55 = [expr[0:expr_dim] | jaw 3 | eyelids 2]                          (Eq. 5)
//     full:     w_e = M_e(w_s, ψ55) (a second mapping, no truncation), δA = Z(B_e(w_e))
//     fork:     AGORA-style: B_e is the tail of blocks above `fork_resolution`, fed the identity
//               branch's feature map and skip image at fork_resolution, every layer styled by
//               [w_s | mlp(ψ55)], mlp = Linear → LeakyReLU(0.2) → Linear;  δA = Z(B_e(…))
//     none:     δA = 0
//   Z is the 1×1 output convolution (with bias) that training zero-initialises (Sec. 3.5.2).
//
// AGORA's DGGHEAD (flame-and-uv-gaussians.md §3) is the fork configuration plus, by metadata:
//   identity_condition = uv_displacement   D(β) (uv_displacement.h) concatenated, resized and
//                                          normalised (condition_maps.h), to every conv input
//   identity_style_padding = 55            backbone styles [w_s | 0₅₅]
//   camera_label = agora_frontal           c = [R(0) = I₃ row-major | 0, 0, 0] (12)
//   expression_output = agora_masked       δA = Z_p(m ⊙ d) with d's colour channels zeroed, m the
//                                          facial UV mask (0/1), Z_p the 3→3 position zero conv
//                                          (so texels outside m keep Z_p's bias); every texel written
//   composition = agora                    the avatar composes Ā and δA by AGORA's rules (composition.h),
//                                          with activation.rotation_range π
//
// Convolutions run on a ConvBackend (oneDNN by default, the reference for tests). Identities
// are bit-identical for the same spec on a given backend and CPU ISA, for any ThreadPool size
// (oneDNN's forward convs do not split their reductions over threads).
//
//   ASSIGN_OR_RETURN(Safetensors st, LoadSafetensors(path));
//   ASSIGN_OR_RETURN(auto gen, NeuralGenerator::Load(st, {.n_shape = head.n_shape}));
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/generator/generator.h"
#include "core/generator/neural/condition_maps.h"
#include "core/generator/neural/conv_kernels.h"
#include "core/generator/neural/mapping_network.h"
#include "core/generator/neural/synthesis_network.h"
#include "core/generator/neural/uv_displacement.h"
#include "core/io/safetensors.h"

namespace gaia {

enum class ExpressionMode { kNone, kFull, kFork };

struct NeuralGeneratorOptions {
  int n_shape = 0;                            // the head's β count (0: keep the spec's length)
  std::shared_ptr<const ConvBackend> backend;  // null: oneDNN
  // D(β) on the head's UV bindings at T, for weights with identity_condition = uv_displacement;
  // when null it is built from `head` (its UV layout rasterized at T).
  std::shared_ptr<const UvDisplacement> uv_displacement;
  const HeadModel* head = nullptr;
};

class NeuralGenerator : public Generator {
 public:
  static absl::StatusOr<std::unique_ptr<NeuralGenerator>> Load(const Safetensors& st, NeuralGeneratorOptions options);

  std::string_view kind() const override { return "neural"; }
  int resolution() const override { return synthesis_.resolution(); }
  const ActivationConstants& activation() const override { return activation_; }
  Composition composition() const override { return composition_; }
  absl::StatusOr<GeneratedIdentity> GenerateIdentity(const IdentitySpec& spec, ThreadPool* pool) const override;
  std::unique_ptr<ExpressionBranch> NewExpressionBranch(std::shared_ptr<const GeneratedIdentity> identity) const override;

  ExpressionMode expression_mode() const { return mode_; }
  int z_dim() const { return mapping_.z_dim(); }
  int expr_dim() const { return expr_dim_; }
  size_t weight_bytes() const { return weight_bytes_; }
  bool agora_masked_expression() const { return !expression_.facial_mask.empty(); }
  // The styles the identity synthesis takes: [w_s | 0 × identity_style_padding].
  std::vector<float> IdentityStyles(std::span<const float> w_s) const;
  // Ĉ_r of D(β) (empty ConditionMaps when the weights have no identity condition).
  ConditionMaps IdentityCondition(std::span<const float> beta) const;

  // The pieces, for the expression branch and tests.
  struct Expression {
    MappingNetwork mapping;         // full
    FullyConnected mlp0, mlp2;      // fork (plain Linear layers: gains 1)
    SynthesisNetwork synthesis;
    std::vector<float> zero_conv;   // [C, C]; agora_masked: [3, 3] on the position channels
    std::vector<float> zero_bias;   // [C]; agora_masked: [3]
    std::vector<float> facial_mask; // agora_masked: [T, T] of 0/1; else empty
    int fork_resolution = 0;
  };
  const MappingNetwork& mapping() const { return mapping_; }
  const SynthesisNetwork& synthesis() const { return synthesis_; }
  const Expression& expression() const { return expression_; }
  const ConvBackend& backend() const { return *backend_; }

 private:
  NeuralGenerator() = default;
  absl::Status LoadExpression(const Safetensors& st);
  absl::Status LoadIdentityCondition(const Safetensors& st);

  NeuralGeneratorOptions options_;
  std::shared_ptr<const ConvBackend> backend_;
  ActivationConstants activation_;
  Composition composition_ = Composition::kGaiaEq6;
  std::optional<float> conv_clamp_;
  int camera_dim_ = 0, beta_dim_ = 0, expr_dim_ = 0, style_padding_ = 0;
  bool agora_camera_ = false;
  size_t weight_bytes_ = 0;
  MappingNetwork mapping_;
  SynthesisNetwork synthesis_;
  std::vector<float> position_conv_, position_bias_;  // [3, 3], [3]; empty: none
  ExpressionMode mode_ = ExpressionMode::kNone;
  Expression expression_;
  mutable std::mutex identity_mu_;  // guards the identity workspace
  mutable std::optional<SynthesisNetwork::Workspace> identity_ws_;
};

// Reads the weight file and loads it.
absl::StatusOr<std::unique_ptr<NeuralGenerator>> LoadNeuralGenerator(const std::string& path,
                                                                      NeuralGeneratorOptions options);

}  // namespace gaia
