#include "server/identity_id.h"

#include <openssl/evp.h>

#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gaia {
namespace {

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new()) { EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr); }
  ~Sha256() { EVP_MD_CTX_free(ctx_); }
  void Add(const void* data, size_t n) { EVP_DigestUpdate(ctx_, data, n); }
  void Add(const std::string& s) {
    const uint64_t n = s.size();
    Add(&n, sizeof(n));
    Add(s.data(), s.size());
  }
  template <typename M>
  void AddArray(const M& m) {
    const int64_t shape[2] = {static_cast<int64_t>(m.rows()), static_cast<int64_t>(m.cols())};
    Add(shape, sizeof(shape));
    Add(m.data(), sizeof(*m.data()) * static_cast<size_t>(m.size()));
  }
  std::string Hex() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    EVP_DigestFinal_ex(ctx_, digest, &n);
    std::string hex;
    for (unsigned int i = 0; i < n; ++i) absl::StrAppendFormat(&hex, "%02x", digest[i]);
    return hex;
  }

 private:
  EVP_MD_CTX* ctx_;
};

std::string FloatBits(float v) {
  if (v == 0.0f) v = 0.0f;  // −0 → 0
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  return absl::StrFormat("%08x", bits);
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  Sha256 h;
  h.Add(bytes.data(), bytes.size());
  return h.Hex();
}

std::string ModelFingerprint(const HeadModel& head, const std::string& generator_kind, int generator_version,
                             int uv_resolution) {
  Sha256 h;
  h.Add(std::string("gaia-model-v1"));
  h.AddArray(head.v_template);
  h.AddArray(head.shapedirs);
  h.AddArray(head.posedirs);
  h.AddArray(head.j_regressor);
  h.AddArray(head.weights);
  h.AddArray(head.faces);
  h.AddArray(head.uv);
  h.AddArray(head.uv_faces);
  h.AddArray(head.l_eyelid);
  h.AddArray(head.r_eyelid);
  // The landmark embedding: photo identities are fitted to it (core/photo).
  h.Add(head.landmarks.face.data(), sizeof(head.landmarks.face));
  for (const auto* points : {&head.landmarks.bary, &head.landmarks.offset}) {
    for (const Eigen::Vector3f& p : *points) h.Add(p.data(), 3 * sizeof(float));
  }
  const int32_t dims[3] = {head.n_shape, head.n_expr, uv_resolution};
  h.Add(dims, sizeof(dims));
  h.Add(head.parents.data(), sizeof(head.parents));
  for (const auto& [name, vertices] : head.masks) {
    h.Add(name);
    h.Add(vertices.data(), vertices.size() * sizeof(int));
  }
  h.Add(absl::StrCat(generator_kind, "/", generator_version));
  return h.Hex();
}

std::string CanonicalSpec(const ServerIdentitySpec& s) {
  std::string out = absl::StrCat("generator=", s.generator, "\n");
  if (s.spec.z.empty()) {
    absl::StrAppend(&out, "seed=", s.spec.seed, "\n");
  } else {
    absl::StrAppend(&out, "z=");
    for (float v : s.spec.z) absl::StrAppend(&out, FloatBits(v), ",");
    absl::StrAppend(&out, "\n");
  }
  size_t n = s.spec.beta.size();
  while (n > 0 && s.spec.beta[n - 1] == 0.0f) --n;
  absl::StrAppend(&out, "shape=");
  for (size_t i = 0; i < n; ++i) absl::StrAppend(&out, FloatBits(s.spec.beta[i]), ",");
  absl::StrAppend(&out, "\ntruncation=", FloatBits(s.spec.truncation), "\n");
  if (!s.photo_sha256.empty()) absl::StrAppend(&out, "photo=", s.photo_sha256, "\n");
  return out;
}

std::string IdentityId(const std::string& model_fingerprint, const ServerIdentitySpec& spec) {
  return Sha256Hex(absl::StrCat(model_fingerprint, "\n", CanonicalSpec(spec)));
}

}  // namespace gaia
