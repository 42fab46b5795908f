// File: generator.h
//
// The two-branch generator interface (GAIA Sec. 3.2.3, Eq. 4–6), shared by the procedural
// generator (the embedded default) and neural ones:
//
//   identity branch    w_s = M(z, π, β),  Ā = B_s(w_s)      once per identity, cached (Eq. 4)
//   expression branch  δA = B_e(w_s, ψ)                      every frame (Eq. 5)
//   composition        A = Ā + M ⊙ δA                        by the avatar, not the generator (Eq. 6;
//                                                             or AGORA's rules, composition.h)
//
// Under GAIA's rules the generator never applies M itself: the avatar reads δA only inside M (and
// position/scale channels only inside the mouth region), so disentanglement outside M is
// structural. A generator asking for AGORA's rules masks δA with its own mask and writes every texel.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/attributes/activation.h"
#include "core/attributes/attribute_maps.h"
#include "core/attributes/composition.h"

namespace gaia {

struct PosedHead;
class ThreadPool;

// EG3D's 25-value camera label: cam2world 4×4 row-major (OpenCV axes) then the normalized
// intrinsics 3×3. The default is GGHead's frontal conditioning camera at distance 2.7.
std::array<float, 25> FrontalCameraLabel();

struct IdentitySpec {
  uint64_t seed = 0;               // used when z is empty
  std::vector<float> z{};          // explicit latent; its length is the generator's z_dim
  std::vector<float> beta{};       // FLAME shape β (≤ the head's n_shape; zero-padded)
  std::array<float, 25> camera = FrontalCameraLabel();  // π, the mapping's camera conditioning
  float truncation = 0.7f;         // ψ_trunc: w = lerp(w_avg, w, truncation)
  // true: β = the seed's drawn shape + the spec's β (a seed identity). false: β is the spec's
  // alone (a photo identity carries its fitted β; photo_identity.h). Not part of the id: only the
  // photo path clears it, and a photo's id hashes the photo.
  bool draw_shape = true;
  // A photo identity's appearance as its photo shows it (photo_appearance.h): where set, the
  // procedural generator paints skin and hair these colours (display RGB) instead of the drawn
  // ones and grows no facial hair (the photo's is in its texture). Not part of the id, like
  // draw_shape: it is a function of the photo, which the id hashes.
  struct PhotoAppearance {
    std::array<float, 3> skin{}, hair{};
    bool hair_seen = false;  // false: the photo shows no hair above the face; keep the drawn colour
  };
  std::optional<PhotoAppearance> photo_appearance{};
};

// Per-identity state an expression branch precomputes once (e.g. the low-rank expression model,
// low_rank_expression.h). Held by the identity, so streams share it and caches count it.
class ExpressionModel {
 public:
  virtual ~ExpressionModel() = default;
  virtual size_t bytes() const = 0;
};

// The identity branch's output: everything per-identity a frame needs.
struct GeneratedIdentity {
  std::vector<float> w_s;          // identity latent (neural: mapped w; procedural: trait vector)
  std::vector<float> beta;         // β, zero-padded to the head's n_shape
  AttributeMaps maps;              // Ā, raw (pre-activation) attributes
  std::shared_ptr<const ExpressionModel> expression_model;  // null: the branch needs none
};

// One frame's input to the expression branch.
struct ExpressionInput {
  std::span<const float> expr;             // ψ (any length ≤ the head's n_expr)
  std::array<float, 3> jaw_pose{};
  std::array<float, 2> eyelids{};
  const PosedHead* posed = nullptr;        // this frame's posed head (β, ψ, θ); may be read
  ThreadPool* pool = nullptr;              // threads the branch may use (null: its own thread)
};

// Per-stream state of the expression branch (buffers reused across frames).
class ExpressionBranch {
 public:
  virtual ~ExpressionBranch() = default;
  // Writes δA (raw, same layout as Ā) for every channel of every texel of the face mask M;
  // texels outside M are never read and may hold anything (Composition::kAgora: every texel).
  virtual void Generate(const ExpressionInput& input, AttributeMaps& delta) = 0;
};

class Generator {
 public:
  virtual ~Generator() = default;
  virtual std::string_view kind() const = 0;                  // "procedural", "neural", ...
  virtual int resolution() const = 0;                         // T of the maps it writes
  virtual const ActivationConstants& activation() const = 0;
  // How the avatar combines Ā and δA (composition.h); GAIA's Eq. 6 unless the generator says so.
  virtual Composition composition() const { return Composition::kGaiaEq6; }
  // INVALID_ARGUMENT naming the field for a malformed spec. Deterministic: the same spec gives
  // bit-identical output on every machine and thread count.
  // `pool` (may be null) lends threads to the work.
  virtual absl::StatusOr<GeneratedIdentity> GenerateIdentity(const IdentitySpec& spec,
                                                             ThreadPool* pool) const = 0;
  virtual std::unique_ptr<ExpressionBranch> NewExpressionBranch(
      std::shared_ptr<const GeneratedIdentity> identity) const = 0;
};

}  // namespace gaia
