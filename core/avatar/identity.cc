#include "core/avatar/identity.h"

#include <algorithm>

#include "absl/strings/str_format.h"
#include "core/util/status_macros.h"

namespace gaia {

size_t Identity::bytes() const {
  const GeneratedIdentity& g = *generated;
  return sizeof(Identity) + sizeof(float) * (g.w_s.size() + g.beta.size() + g.maps.values.size() +
                                             lifted.offsets.size() + lifted.scales.size() +
                                             lifted.rotations.size() + lifted.opacities.size() +
                                             lifted.sh.size()) +
         (g.expression_model ? g.expression_model->bytes() : 0);
}

std::shared_ptr<const Identity> LiftIdentity(const AvatarRig& rig, const ActivationConstants& k,
                                             std::shared_ptr<const GeneratedIdentity> generated,
                                             ThreadPool* pool) {
  auto identity = std::make_shared<Identity>();
  identity->lifted.Resize(rig.size());
  ForChunks(pool, rig.size(), 4096, [&](int begin, int end) {
    float a[kAttrChannels];
    for (int g = begin; g < end; ++g) {
      SampleTaps(generated->maps, rig.taps[g], a);
      ActivateGaussian(a, k, g, identity->lifted);
    }
  });
  identity->generated = std::move(generated);
  return identity;
}

absl::StatusOr<std::shared_ptr<const Identity>> CreateIdentity(const AvatarRig& rig,
                                                               const Generator& generator,
                                                               const IdentitySpec& spec,
                                                               ThreadPool* pool) {
  if (generator.resolution() != rig.map_resolution()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "generator: writes %d² maps, the rig samples %d² maps", generator.resolution(),
        rig.map_resolution()));
  }
  ASSIGN_OR_RETURN(GeneratedIdentity generated, generator.GenerateIdentity(spec, pool));
  return LiftIdentity(rig, generator.activation(),
                      std::make_shared<const GeneratedIdentity>(std::move(generated)), pool);
}

}  // namespace gaia
