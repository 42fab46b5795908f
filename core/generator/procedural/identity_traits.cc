#include "core/generator/procedural/identity_traits.h"

#include <algorithm>
#include <array>

#include "core/util/rng.h"

namespace gaia {
namespace {


template <size_t N>
Vec3f Pick(SplitMix64& rng, const std::array<Vec3f, N>& palette) {
  return palette[static_cast<size_t>(rng.Uniform() * N) % N];
}

float U(SplitMix64& rng, float lo, float hi) { return static_cast<float>(rng.Uniform(lo, hi)); }

}  // namespace

IdentityTraits DrawIdentityTraits(uint64_t seed) {
  SplitMix64 rng(seed ^ 0x5EED0F1DE7717ull);
  IdentityTraits t;
  t.noise_seed = rng.NextU64();
  // Skin: a melanin axis through the six Fitzpatrick types (I … VI), drawn uniformly along it
  // so that light, medium and deep skin are equally common, with a warm/olive/rosy undertone.
  const float melanin = static_cast<float>(rng.Uniform());
  const std::array<Vec3f, 6> fitzpatrick = {Vec3f(0.98f, 0.84f, 0.76f), Vec3f(0.93f, 0.75f, 0.63f),
                                            Vec3f(0.84f, 0.63f, 0.49f), Vec3f(0.70f, 0.49f, 0.35f),
                                            Vec3f(0.50f, 0.33f, 0.22f), Vec3f(0.30f, 0.19f, 0.13f)};
  const float type = melanin * 5.0f;
  const int lower = std::min(4, static_cast<int>(type));
  Vec3f skin = Lerp(fitzpatrick[lower], fitzpatrick[lower + 1], type - static_cast<float>(lower));
  const std::array<Vec3f, 3> undertones = {Vec3f(1.02f, 0.99f, 0.96f), Vec3f(0.99f, 1.01f, 0.96f),
                                           Vec3f(1.03f, 0.97f, 0.99f)};
  t.skin = skin.cwiseProduct(Pick(rng, undertones));
  t.redness = U(rng, 0.15f, 0.6f) * (1.0f - 0.6f * melanin);
  t.freckles = rng.Uniform() < 0.3 ? U(rng, 0.3f, 1.0f) * (1.0f - melanin) : 0.0f;
  t.pores = U(rng, 0.3f, 1.0f);
  t.age = U(rng, 0.0f, 1.0f);
  t.sex = rng.Uniform() < 0.5 ? U(rng, 0.0f, 0.35f) : U(rng, 0.65f, 1.0f);
  t.stubble = t.sex > 0.5f && rng.Uniform() < 0.6 ? U(rng, 0.3f, 1.0f) : 0.0f;
  if (t.sex > 0.5f) {
    // Of male-typical faces: about a third clean-shaven, a quarter with beard shadow only, the
    // rest a moustache, a goatee or a full beard (each over a beard shadow).
    const double style = rng.Uniform();
    t.beard = style < 0.35 ? BeardStyle::kNone
              : style < 0.6 ? BeardStyle::kStubble
              : style < 0.72 ? BeardStyle::kMoustache
              : style < 0.84 ? BeardStyle::kGoatee
                             : BeardStyle::kFull;
    if (t.beard != BeardStyle::kNone) t.stubble = std::max(t.stubble, U(rng, 0.4f, 1.0f));
    if (t.beard == BeardStyle::kNone) t.stubble = 0.0f;
    t.beard_length = U(rng, 0.002f, 0.007f);
  }
  // Hair: natural colours, black and dark brown for deeper skin (blond and red only below
  // type IV); greying from middle age, white at the oldest.
  const std::array<Vec3f, 7> hair = {Vec3f(0.05f, 0.04f, 0.035f), Vec3f(0.12f, 0.08f, 0.05f),
                                     Vec3f(0.25f, 0.16f, 0.09f),  Vec3f(0.42f, 0.27f, 0.14f),
                                     Vec3f(0.72f, 0.58f, 0.36f),  Vec3f(0.55f, 0.22f, 0.09f),
                                     Vec3f(0.33f, 0.2f, 0.12f)};
  t.hair = melanin > 0.55f ? hair[static_cast<size_t>(rng.Uniform() * 2) % 2] : Pick(rng, hair);
  if (t.age > 0.55f) t.hair = Lerp(t.hair, Vec3f(0.74f, 0.72f, 0.7f), Square((t.age - 0.55f) / 0.45f));
  t.hair_style = static_cast<HairStyle>(rng.NextU64() % static_cast<uint64_t>(HairStyle::kCount));
  const bool thinning = t.hair_style == HairStyle::kReceding || t.hair_style == HairStyle::kBald;
  if (thinning && t.sex < 0.5f) t.hair_style = HairStyle::kVolume;
  t.hairline = U(rng, 0.62f, 0.85f) + (t.hair_style == HairStyle::kReceding ? kRecedingHairlineRise : 0.0f);
  t.hair_volume = t.hair_style == HairStyle::kBuzz ? U(rng, 0.001f, 0.003f)
                  : t.hair_style == HairStyle::kVolume ? U(rng, 0.016f, 0.026f)
                                                       : U(rng, 0.006f, 0.014f);
  t.part_side = rng.Uniform() < 0.5 ? 1.0f : -1.0f;
  t.nape = t.hair_style == HairStyle::kVolume ? U(rng, -2.1f, -1.6f) : U(rng, -1.6f, -1.1f);
  t.brow = Lerp(t.hair, Vec3f(0.06f, 0.045f, 0.035f), 0.4f);
  t.brow_thickness = U(rng, 0.04f, 0.16f) * (t.sex > 0.5f ? 1.1f : 0.85f);
  t.brow_arch = U(rng, 0.2f, 1.0f);
  t.brow_tilt = U(rng, -0.05f, 0.05f);
  t.brow_length = U(rng, 0.8f, 1.0f);
  const std::array<Vec3f, 6> iris = {Vec3f(0.22f, 0.12f, 0.05f), Vec3f(0.38f, 0.22f, 0.08f),
                                     Vec3f(0.42f, 0.38f, 0.18f), Vec3f(0.25f, 0.4f, 0.25f),
                                     Vec3f(0.3f, 0.45f, 0.62f),  Vec3f(0.45f, 0.5f, 0.55f)};
  t.iris = melanin > 0.6f ? iris[static_cast<size_t>(rng.Uniform() * 2) % 2] : Pick(rng, iris);
  // Lips: from barely tinted to rosy or darker than the skin (pigmented lips of deeper skin).
  const Vec3f tint = Lerp(Vec3f(0.95f, 0.66f, 0.7f), Vec3f(0.8f, 0.5f, 0.55f), U(rng, 0.0f, 1.0f) * melanin);
  t.lips = Lerp(skin, skin.cwiseProduct(tint) + Vec3f(0.03f, 0.01f, 0.02f), U(rng, 0.35f, 1.0f));
  return t;
}

std::vector<float> IdentityTraits::ToLatent() const {
  std::vector<float> w;
  auto put3 = [&w](const Vec3f& v) { w.insert(w.end(), {v.x(), v.y(), v.z()}); };
  for (int k = 0; k < 4; ++k) w.push_back(static_cast<float>((noise_seed >> (16 * k)) & 0xFFFF));  // exact
  put3(skin);
  w.insert(w.end(), {redness, freckles, pores, stubble, age});
  put3(hair);
  w.insert(w.end(), {static_cast<float>(hair_style), hairline, hair_volume, part_side, nape});
  put3(brow);
  w.insert(w.end(), {brow_thickness, brow_arch});
  put3(iris);
  put3(lips);
  w.insert(w.end(), {sex, brow_tilt, brow_length, static_cast<float>(beard), beard_length});
  return w;
}

IdentityTraits IdentityTraits::FromLatent(const std::vector<float>& w) {
  IdentityTraits t;
  size_t i = 0;
  auto get3 = [&]() { Vec3f v(w[i], w[i + 1], w[i + 2]); i += 3; return v; };
  for (int k = 0; k < 4; ++k) t.noise_seed |= static_cast<uint64_t>(w[i++]) << (16 * k);
  t.skin = get3();
  t.redness = w[i++]; t.freckles = w[i++]; t.pores = w[i++]; t.stubble = w[i++]; t.age = w[i++];
  t.hair = get3();
  t.hair_style = static_cast<HairStyle>(static_cast<int>(w[i++]));
  t.hairline = w[i++]; t.hair_volume = w[i++]; t.part_side = w[i++]; t.nape = w[i++];
  t.brow = get3();
  t.brow_thickness = w[i++]; t.brow_arch = w[i++];
  t.iris = get3();
  t.lips = get3();
  t.sex = w[i++]; t.brow_tilt = w[i++]; t.brow_length = w[i++];
  t.beard = static_cast<BeardStyle>(static_cast<int>(w[i++]));
  t.beard_length = w[i++];
  return t;
}

}  // namespace gaia
