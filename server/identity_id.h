// File: identity_id.h
//
// Content addresses of identities: id = SHA-256(model fingerprint, canonical spec), 64 hex
// digits, so the same model and spec always give the same id (and the same Gaussians). The
// model fingerprint hashes every array of the head model plus the generator kind, its version
// and the UV resolution; the canonical spec is a fixed text form: generator, seed (or z as exact
// float bits), β without trailing zeros (−0 as 0), truncation, and for a photo identity the
// photo's SHA-256 (a spec without a photo has the same text, and id, as before photos existed).
#pragma once

#include <string>

#include "core/generator/generator.h"
#include "core/head/head_model.h"

namespace gaia {

struct ServerIdentitySpec {
  std::string generator = "procedural";
  IdentitySpec spec;
  std::string photo;         // JPEG/PNG bytes of a photo identity (not part of the canonical text)
  std::string photo_sha256;  // Sha256Hex(photo), or empty: no photo
};

std::string Sha256Hex(const std::string& bytes);

std::string ModelFingerprint(const HeadModel& head, const std::string& generator_kind, int generator_version,
                             int uv_resolution);

// The canonical text form (also what the registry stores).
std::string CanonicalSpec(const ServerIdentitySpec& spec);

std::string IdentityId(const std::string& model_fingerprint, const ServerIdentitySpec& spec);

}  // namespace gaia
