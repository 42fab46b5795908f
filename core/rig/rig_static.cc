#include "core/rig/rig_static.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <tuple>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/encode/byte_stream.h"
#include "core/encode/texel_prediction.h"
#include "core/encode/zstd_frames.h"
#include "core/head/lbs.h"
#include "core/uv/skinning_bindings.h"

namespace gaia {
namespace {

constexpr char kRigStaticMagic[8] = {'G', 'A', 'I', 'A', 'R', 'S', '0', '1'};
constexpr uint32_t kStaticVersion = 1;
constexpr uint32_t kEyelidsFlag = 1u << 0;
constexpr uint32_t kAgoraFlag = 1u << 1;
constexpr size_t kHeaderBytes = 220;
// The body is sent once: zstd's default level 3 (28.7 → 8.7 MB at T = 256 on the procedural
// head, 0.14 s).
constexpr int kZstdLevel = 3;
// Limits that keep every count and size in range (the sample grid is at most 2048²).
constexpr uint32_t kMaxGaussians = 2048u * 2048u;
constexpr uint32_t kMaxVertices = 1u << 20;
constexpr uint32_t kMaxExpr = 1000;
constexpr uint32_t kMaxResolution = 65535;
constexpr double kMaxBodyBytes = 1 << 30;

void PutFloats(std::string& out, const float* v, size_t n) { out.append(reinterpret_cast<const char*>(v), 4 * n); }

// The floats and 32-bit integers after the header, for the counts of a static part.
double BodyBytes(double n, double d, double v, double e, bool eyelids) {
  const double floats = 3 * v + e * 3 * v + kNumPoseFeatures * 3 * v + 2 * kNumJoints * v + (eyelids ? 6 * v : 0) +
                        3 * n + (3 + 3 + 4 + 1 + kShDegree1Floats) * n;
  const double ints = kNumJoints + 4 * n + d;
  return 4 * (floats + ints);
}

absl::Status InvalidStatic(const std::string& what) { return absl::InvalidArgumentError("RIG static: " + what); }

bool AllFinite(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// Reads n floats into `v` and checks them finite.
bool GetFinite(ByteReader& r, float* v, size_t n) { return r.GetFloats(v, n) && AllFinite(v, n); }

void GetInts(ByteReader& r, int* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    uint32_t u = 0;
    r.Get(u);
    v[i] = static_cast<int>(std::min<uint32_t>(u, INT32_MAX));
  }
}

bool Increasing(const std::vector<int>& v, int64_t limit) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] >= limit || (i > 0 && v[i] <= v[i - 1])) return false;
  }
  return true;
}

void PutCamera(std::string& out, const Camera& c, const Vec3f& background) {
  Put(out, static_cast<uint32_t>(c.width));
  Put(out, static_cast<uint32_t>(c.height));
  for (double x : {c.fx, c.fy, c.cx, c.cy}) Put(out, x);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) Put(out, c.camera_from_world(i, j));
  }
  for (int i = 0; i < 3; ++i) Put(out, background[i]);
}

absl::Status GetCamera(ByteReader& r, RigStatic& part) {
  Camera& c = part.camera;
  uint32_t width = 0, height = 0;
  r.Get(width);
  r.Get(height);
  c.width = static_cast<int>(std::min<uint32_t>(width, INT32_MAX));
  c.height = static_cast<int>(std::min<uint32_t>(height, INT32_MAX));
  for (double* x : {&c.fx, &c.fy, &c.cx, &c.cy}) r.Get(*x);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) r.Get(c.camera_from_world(i, j));
  }
  float background[3] = {};
  if (!r.GetFloats(background, 3)) return InvalidStatic("truncated header");
  if (!AllFinite(background, 3)) return InvalidStatic("non-finite background");
  part.background = Vec3f(background[0], background[1], background[2]);
  if (absl::Status s = ValidateCamera(c); !s.ok()) return InvalidStatic(std::string(s.message()));  // "camera: …"
  return absl::OkStatus();
}

// The head a frame poses: T + B_S(β) as its template, the E streamed ψ bases, no β.
absl::Status GetHead(ByteReader& r, uint32_t v, uint32_t e, bool eyelids, HeadModel& head) {
  head.name = "rig";
  head.n_shape = 0;
  head.n_expr = static_cast<int>(e);
  head.v_template.resize(v, 3);
  head.shapedirs.resize(e, 3 * v);
  head.posedirs.resize(kNumPoseFeatures, 3 * v);
  head.j_regressor.resize(kNumJoints, v);
  head.weights.resize(v, kNumJoints);
  for (auto [data, count, name] : {std::tuple{head.v_template.data(), head.v_template.size(), "template"},
                                   {head.shapedirs.data(), head.shapedirs.size(), "expr_dirs"},
                                   {head.posedirs.data(), head.posedirs.size(), "posedirs"},
                                   {head.j_regressor.data(), head.j_regressor.size(), "j_regressor"},
                                   {head.weights.data(), head.weights.size(), "weights"}}) {
    if (!GetFinite(r, data, static_cast<size_t>(count))) return InvalidStatic(absl::StrFormat("non-finite %s", name));
  }
  for (int j = 0; j < kNumJoints; ++j) {
    int32_t parent = 0;
    r.Get(parent);
    if (j == 0 ? parent != -1 : (parent < 0 || parent >= j)) {
      return InvalidStatic(absl::StrFormat("parents[%d] = %d: joint 0 has parent -1, joint j one below j", j, parent));
    }
    head.parents[j] = parent;
  }
  if (eyelids) {
    head.l_eyelid.resize(v, 3);
    head.r_eyelid.resize(v, 3);
    if (!GetFinite(r, head.l_eyelid.data(), 3 * v) || !GetFinite(r, head.r_eyelid.data(), 3 * v)) {
      return InvalidStatic("non-finite eyelid blendshape");
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const UvBindings>> GetBindings(ByteReader& r, uint32_t n, uint32_t t, uint32_t v) {
  auto b = std::make_shared<UvBindings>();
  b->resolution = static_cast<int>(t);
  b->texel.resize(n);
  b->vertices.resize(n);
  b->bary.resize(n);
  GetInts(r, b->texel.data(), n);
  GetInts(r, b->vertices.data()->data(), 3 * static_cast<size_t>(n));
  if (!GetFinite(r, b->bary.data()->data(), 3 * static_cast<size_t>(n))) return InvalidStatic("non-finite bary");
  if (!Increasing(b->texel, static_cast<int64_t>(t) * t)) {
    return InvalidStatic(absl::StrFormat("texel is not increasing below T² (T = %d)", t));
  }
  for (uint32_t g = 0; g < n; ++g) {
    if (b->vertices[g].maxCoeff() >= static_cast<int>(v)) {
      return InvalidStatic(absl::StrFormat("vertices[%d] names a vertex ≥ V = %d", g, v));
    }
  }
  return b;
}

absl::Status GetLift(ByteReader& r, uint32_t n, LiftedAttributes& lifted) {
  lifted.Resize(static_cast<int>(n));
  for (auto [v, name] : {std::pair{&lifted.offsets, "offsets"}, {&lifted.scales, "scales"},
                         {&lifted.rotations, "rotations"}, {&lifted.opacities, "opacities"}, {&lifted.sh, "sh"}}) {
    if (!GetFinite(r, v->data(), v->size())) return InvalidStatic(absl::StrFormat("non-finite %s", name));
  }
  for (uint32_t g = 0; g < n; ++g) {
    const float* q = lifted.rotations.data() + 4 * g;
    if (std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0f) > 1e-3f) {
      return InvalidStatic(absl::StrFormat("rotations[%d] is not a unit quaternion", g));
    }
  }
  return absl::OkStatus();
}

}  // namespace

std::string EncodeRigStatic(const RigSource& s) {
  const HeadModel& head = *s.head;
  const UvBindings& b = *s.rig->bindings;
  const LiftedAttributes& lifted = *s.lifted;
  const size_t v = static_cast<size_t>(head.num_vertices()), e = static_cast<size_t>(s.expr_dim);
  std::string out(kRigStaticMagic, 8);
  Put(out, kStaticVersion);
  for (size_t x : {static_cast<size_t>(b.size()), s.dynamic_index.size(), static_cast<size_t>(b.resolution), v, e}) {
    Put(out, static_cast<uint32_t>(x));
  }
  Put(out, (head.has_eyelids() ? kEyelidsFlag : 0u) | (s.composition == Composition::kAgora ? kAgoraFlag : 0u));
  Put(out, uint32_t{1});  // SH degree
  PutCamera(out, s.camera, s.background);
  const std::string header = std::move(out);
  out.clear();
  LbsEngine lbs(head);
  const Eigen::VectorXf& identity = lbs.IdentityVertices(std::vector<float>(s.beta.begin(), s.beta.end()));
  PutFloats(out, identity.data(), 3 * v);
  PutFloats(out, head.shapedirs.data() + static_cast<size_t>(head.n_shape) * 3 * v, e * 3 * v);
  PutFloats(out, head.posedirs.data(), head.posedirs.size());
  PutFloats(out, head.j_regressor.data(), head.j_regressor.size());
  PutFloats(out, head.weights.data(), head.weights.size());
  for (int p : head.parents) Put(out, static_cast<int32_t>(p));
  if (head.has_eyelids()) {
    PutFloats(out, head.l_eyelid.data(), 3 * v);
    PutFloats(out, head.r_eyelid.data(), 3 * v);
  }
  for (int t : b.texel) Put(out, static_cast<uint32_t>(t));
  for (const Eigen::Vector3i& f : b.vertices) {
    for (int k = 0; k < 3; ++k) Put(out, static_cast<uint32_t>(f[k]));
  }
  for (const Vec3f& w : b.bary) PutFloats(out, w.data(), 3);
  for (const std::vector<float>* a :
       {&lifted.offsets, &lifted.scales, &lifted.rotations, &lifted.opacities, &lifted.sh}) {
    PutFloats(out, a->data(), a->size());
  }
  for (int g : s.dynamic_index) Put(out, static_cast<uint32_t>(g));
  std::string packed = header;
  AppendCompressedAtLevel(reinterpret_cast<const uint8_t*>(out.data()), out.size(), kZstdLevel, packed);
  return packed;
}

absl::StatusOr<std::shared_ptr<const RigStatic>> DecodeRigStatic(std::string_view bytes) {
  ByteReader r(bytes);
  uint32_t version, n, d, t, v, e, flags, degree;
  if (!r.Magic(kRigStaticMagic)) return InvalidStatic("magic is not GAIARS01");
  if (!r.Get(version)) return InvalidStatic("truncated header");
  if (version != kStaticVersion) return InvalidStatic(absl::StrFormat("version %d, expected %d", version, kStaticVersion));
  if (!r.Get(n) || !r.Get(d) || !r.Get(t) || !r.Get(v) || !r.Get(e) || !r.Get(flags) || !r.Get(degree) ||
      bytes.size() < kHeaderBytes) {
    return InvalidStatic("truncated header");
  }
  if (degree != 1) return InvalidStatic(absl::StrFormat("sh_degree %d, expected 1", degree));
  if (n < 1 || n > kMaxGaussians || d > n) {
    return InvalidStatic(absl::StrFormat("N = %d, D = %d: expected 1 ≤ N ≤ %d, D ≤ N", n, d, kMaxGaussians));
  }
  if (v < 3 || v > kMaxVertices) return InvalidStatic(absl::StrFormat("V = %d, expected 3 to %d", v, kMaxVertices));
  if (e > kMaxExpr) return InvalidStatic(absl::StrFormat("E = %d, expected at most %d", e, kMaxExpr));
  if (t < 1 || t > kMaxResolution) return InvalidStatic(absl::StrFormat("T = %d, expected 1 to %d", t, kMaxResolution));
  if (flags & ~(kEyelidsFlag | kAgoraFlag)) return InvalidStatic(absl::StrFormat("unknown flags 0x%x", flags));
  const bool eyelids = (flags & kEyelidsFlag) != 0;
  auto part = std::make_shared<RigStatic>();
  part->composition = (flags & kAgoraFlag) ? Composition::kAgora : Composition::kGaiaEq6;
  if (absl::Status s = GetCamera(r, *part); !s.ok()) return s;
  const double need_bytes = BodyBytes(n, d, v, e, eyelids);
  if (need_bytes > kMaxBodyBytes) {
    return InvalidStatic(absl::StrFormat("N = %d, D = %d, V = %d, E = %d need %.0f bytes, more than %.0f", n, d, v, e,
                                   need_bytes, kMaxBodyBytes));
  }
  const size_t need = static_cast<size_t>(need_bytes);
  std::vector<uint8_t> body;
  if (absl::Status s = DecompressFrames(r.Rest(), need, body); !s.ok()) {
    return InvalidStatic(absl::StrFormat("body of %d bytes (N = %d, D = %d, V = %d, E = %d): %s", need, n, d, v, e,
                                   s.message()));
  }
  r = ByteReader(std::string_view(reinterpret_cast<const char*>(body.data()), body.size()));
  auto head = std::make_shared<HeadModel>();
  if (absl::Status s = GetHead(r, v, e, eyelids, *head); !s.ok()) return s;
  absl::StatusOr<std::shared_ptr<const UvBindings>> bindings = GetBindings(r, n, t, v);
  if (!bindings.ok()) return bindings.status();
  if (absl::Status s = GetLift(r, n, part->identity); !s.ok()) return s;
  part->dynamic_index.resize(d);
  GetInts(r, part->dynamic_index.data(), d);
  if (!Increasing(part->dynamic_index, n)) {
    return InvalidStatic(absl::StrFormat("dynamic_index is not increasing below N = %d", n));
  }
  part->dynamic_above = SubsetItemsAbove((*bindings)->texel, part->dynamic_index, static_cast<int>(t));
  auto rig = std::make_shared<AvatarRig>();
  rig->head = head;
  rig->bindings = *bindings;
  rig->map_bindings = *bindings;
  BindSkinning(*head, *rig);
  part->head = std::move(head);
  part->rig = std::move(rig);
  return std::shared_ptr<const RigStatic>(std::move(part));
}

}  // namespace gaia
