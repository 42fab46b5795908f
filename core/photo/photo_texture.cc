#include "core/photo/photo_texture.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/head/lbs.h"
#include "core/photo/depth_buffer.h"
#include "core/render/sh.h"
#include "core/uv/uv_masks.h"

namespace gaia {
namespace {

// The skin tone gain's range: beyond it the procedural texel is no skin the photo could match.
constexpr double kMinSkinGain = 0.2, kMaxSkinGain = 5.0;

struct CameraMesh {
  std::vector<Vec3d> points, normals;  // [V] in the photo's camera space
};

// The head posed with the fit's parameters, in camera space, with area-weighted vertex normals
// (outward: the winding's (b − a)×(c − a)).
CameraMesh PoseInCamera(const HeadModel& head, const LandmarkFit& fit) {
  LbsEngine lbs(head);
  PosedHead posed;
  lbs.Pose(fit.params, posed);
  CameraMesh m;
  m.points.resize(head.num_vertices());
  m.normals.assign(head.num_vertices(), Vec3d::Zero());
  for (int v = 0; v < head.num_vertices(); ++v) {
    m.points[v] = fit.camera.rotation() * posed.vertices.row(v).transpose().cast<double>() + fit.camera.translation();
  }
  for (int t = 0; t < head.num_faces(); ++t) {
    const int a = head.faces(t, 0), b = head.faces(t, 1), c = head.faces(t, 2);
    const Vec3d n = (m.points[b] - m.points[a]).cross(m.points[c] - m.points[a]);
    for (int v : {a, b, c}) m.normals[v] += n;
  }
  for (Vec3d& n : m.normals) n.normalize();
  return m;
}

// The triangles that hide what is behind them: all but the hair shell's (the "hair" region: a
// surface hair Gaussians are bound to, transparent until hair is placed on it), which would
// otherwise cover the forehead, temples and cheeks it lies over.
Faces3i OccludingFaces(const HeadModel& head) {
  const auto hair = head.masks.find("hair");
  if (hair == head.masks.end() || hair->second.empty()) return head.faces;
  std::vector<bool> in_hair(head.num_vertices(), false);
  for (int v : hair->second) in_hair[v] = true;
  std::vector<int> kept;
  for (int t = 0; t < head.num_faces(); ++t) {
    if (!(in_hair[head.faces(t, 0)] && in_hair[head.faces(t, 1)] && in_hair[head.faces(t, 2)])) kept.push_back(t);
  }
  Faces3i out(static_cast<int>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k) out.row(static_cast<int>(k)) = head.faces.row(kept[k]);
  return out;
}

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// The photo at continuous pixel coordinates (pixel centres at +0.5), bilinear, in [0, 1].
Vec3d SamplePhoto(const Rgb8Image& photo, double u, double v) {
  const double x = std::clamp(u - 0.5, 0.0, photo.width - 1.0), y = std::clamp(v - 0.5, 0.0, photo.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), photo.width - 1), y0 = std::min(static_cast<int>(y), photo.height - 1);
  const int x1 = std::min(x0 + 1, photo.width - 1), y1 = std::min(y0 + 1, photo.height - 1);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int px, int py) -> Vec3d {
    const uint8_t* p = photo.Pixel(px, py);
    return Vec3d(p[0], p[1], p[2]) / 255.0;
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

struct TexelSample {
  double weight = 0;     // w
  Vec3d normal = Vec3d::Zero();
  Vec3d colour = Vec3d::Zero();  // photo, before the shading division
};

// w, n and the photo's colour of every map texel (binding index) in `region`.
std::vector<TexelSample> SampleTexels(const UvBindings& b, const TexelMask& region, const CameraMesh& mesh,
                                      const DepthBuffer& depth, const Rgb8Image& photo, const Camera& cam,
                                      const PhotoTextureOptions& o) {
  std::vector<TexelSample> out(b.size());
  for (int g = 0; g < b.size(); ++g) {
    if (!region[b.texel[g]]) continue;
    Vec3d p = Vec3d::Zero(), n = Vec3d::Zero();
    for (int k = 0; k < 3; ++k) {
      p += b.bary[g][k] * mesh.points[b.vertices[g][k]];
      n += b.bary[g][k] * mesh.normals[b.vertices[g][k]];
    }
    n.normalize();
    TexelSample& s = out[g];
    s.normal = n;
    if (p.z() <= cam.znear) continue;
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    if (u < 0 || v < 0 || u >= photo.width || v >= photo.height) continue;
    if (p.z() > depth.At(u, v) + o.depth_tolerance) continue;
    s.weight = SmoothStep(o.min_cos, o.full_cos, n.dot(-p.normalized()));
    if (s.weight > 0) s.colour = SamplePhoto(photo, u, v);
  }
  return out;
}

double Luminance(const Vec3d& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

// s(n) = a₀ + a·n fitted to the luminance of well-seen skin texels (weighted least squares).
Eigen::Vector4d FitShading(const UvBindings& b, const TexelMask& skin, const std::vector<TexelSample>& s) {
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (int g = 0; g < b.size(); ++g) {
    if (!skin[b.texel[g]] || s[g].weight < 0.5) continue;
    const Eigen::Vector4d row(1, s[g].normal.x(), s[g].normal.y(), s[g].normal.z());
    ata += s[g].weight * row * row.transpose();
    atb += s[g].weight * row * Luminance(s[g].colour);
  }
  ata.diagonal().tail<3>().array() += 1e-3 * ata(0, 0);  // ridge: a near-frontal view sees little of ±n
  return ata.ldlt().solve(atb);
}

// The binding index of the region texel nearest to each texel's mirror image (−x, y, z) on the
// rest head (−1 outside the region), through a 4 mm hash grid.
std::vector<int> MirrorTexels(const HeadModel& head, const UvBindings& b, const TexelMask& region) {
  constexpr double kCell = 0.004;
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<int64_t>(c.x()) * 73856093) ^ (static_cast<int64_t>(c.y()) * 19349663) ^
           (static_cast<int64_t>(c.z()) * 83492791);
  };
  auto cell = [&](const Vec3d& p) { return Eigen::Vector3i((p / kCell).array().floor().cast<int>()); };
  std::vector<Vec3d> rest(b.size());
  std::unordered_map<int64_t, std::vector<int>> grid;
  for (int g = 0; g < b.size(); ++g) {
    if (!region[b.texel[g]]) continue;
    rest[g] = InterpolateVertices(b, g, head.v_template).cast<double>();
    grid[key(cell(rest[g]))].push_back(g);
  }
  std::vector<int> mirror(b.size(), -1);
  for (int g = 0; g < b.size(); ++g) {
    if (!region[b.texel[g]]) continue;
    const Vec3d m(-rest[g].x(), rest[g].y(), rest[g].z());
    const Eigen::Vector3i c = cell(m);
    double best = kCell * kCell;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (int h : it->second) {
            const double d2 = (rest[h] - m).squaredNorm();
            if (d2 < best) {
              best = d2;
              mirror[g] = h;
            }
          }
        }
      }
    }
  }
  return mirror;
}

// Texel steps (4-neighbour) from each region texel to the nearest texel outside it, capped at cap.
std::vector<int> BorderDistance(const TexelMask& region, int t, int cap) {
  std::vector<int> d(region.size(), cap);
  std::deque<int> queue;
  for (int i = 0; i < t; ++i) {
    for (int j = 0; j < t; ++j) {
      const int k = i * t + j;
      if (!region[k]) {
        d[k] = 0;
        continue;
      }
      const bool border = i == 0 || j == 0 || i == t - 1 || j == t - 1 || !region[k - 1] || !region[k + 1] ||
                          !region[k - t] || !region[k + t];
      if (border) {
        d[k] = 1;
        queue.push_back(k);
      }
    }
  }
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    const int i = k / t, j = k % t;
    for (auto [di, dj] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      const int ni = i + di, nj = j + dj;
      if (ni < 0 || nj < 0 || ni >= t || nj >= t) continue;
      const int n = ni * t + nj;
      if (d[n] > d[k] + 1) {
        d[n] = d[k] + 1;
        queue.push_back(n);
      }
    }
  }
  return d;
}

TexelMask Minus(TexelMask a, const TexelMask& b) {
  for (size_t k = 0; k < a.size(); ++k) a[k] = a[k] && !b[k];
  return a;
}

Vec3d ProceduralRgb(const float* texel, const ActivationConstants& k) {
  float sh[kAttrColorChannels];
  ActivateColor(texel + kAttrColor, sh, k);
  return Vec3d(kShC0 * sh[0] + 0.5, kShC0 * sh[1] + 0.5, kShC0 * sh[2] + 0.5);
}

}  // namespace

absl::StatusOr<PhotoTextureReport> ApplyPhotoTexture(const AvatarRig& rig, const ActivationConstants& k,
                                                     const Rgb8Image& photo, const LandmarkFit& fit,
                                                     AttributeMaps& maps, const PhotoTextureOptions& o) {
  const HeadModel& head = *rig.head;
  const UvBindings& b = *rig.map_bindings;
  const int t = rig.map_resolution();
  if (maps.resolution != t || maps.values.size() != static_cast<size_t>(t) * t * kAttrChannels) {
    return absl::InvalidArgumentError(absl::StrFormat("photo texture: maps of %d², the rig's are %d²", maps.resolution, t));
  }
  if (photo.width != fit.camera.width || photo.height != fit.camera.height) {
    return absl::InvalidArgumentError("photo texture: the photo is not the fitted camera's size");
  }
  const TexelMask cavity = RegionTexelMask(head, b, {"mouth_interior", "teeth"});
  const TexelMask region = Minus(RegionTexelMask(head, b, {"face", "left_eyeball", "right_eyeball"}), cavity);
  const TexelMask skin_all = Minus(RegionTexelMask(head, b, {"face", "neck", "left_ear", "right_ear"}), cavity);
  const TexelMask skin = Minus(Minus(skin_all, RegionTexelMask(head, b, {"lips", "left_eyeball", "right_eyeball"})),
                               RegionTexelMask(head, b, {"scalp"}));

  const CameraMesh mesh = PoseInCamera(head, fit);
  const double depth_scale = std::min(1.0, double(o.max_depth_side) / std::max(photo.width, photo.height));
  const DepthBuffer depth = RasterizeDepth(mesh.points, OccludingFaces(head), fit.camera, depth_scale);
  std::vector<TexelSample> s = SampleTexels(b, region, mesh, depth, photo, fit.camera, o);

  PhotoTextureReport report;
  if (o.shading_division) {
    report.shading = FitShading(b, skin, s);
  } else {
    report.shading << 1, 0, 0, 0;
  }
  // ŝ = s(n)/mean(s) over the seen texels; the division keeps the photo's mean brightness.
  double mean_s = 0, sum_w = 0;
  auto shade = [&](const Vec3d& n) { return report.shading.dot(Eigen::Vector4d(1, n.x(), n.y(), n.z())); };
  for (int g = 0; g < b.size(); ++g) {
    if (s[g].weight <= 0) continue;
    mean_s += s[g].weight * shade(s[g].normal);
    sum_w += s[g].weight;
    ++report.seen_texels;
  }
  if (sum_w <= 0 || !(mean_s > 0)) return absl::InvalidArgumentError("photo texture: the photo sees no skin of the head");
  mean_s /= sum_w;
  for (TexelSample& x : s) {
    if (x.weight > 0) x.colour /= std::clamp(shade(x.normal) / mean_s, 0.4, 2.5);
  }

  // Skin tone: mean photo colour / mean procedural colour over well-seen skin.
  Vec3d photo_sum = Vec3d::Zero(), proc_sum = Vec3d::Zero();
  for (int g = 0; g < b.size(); ++g) {
    if (!skin[b.texel[g]] || s[g].weight < 0.8) continue;
    photo_sum += s[g].colour;
    proc_sum += ProceduralRgb(maps.texel(b.texel[g]), k);
  }
  for (int c = 0; c < 3; ++c) {
    if (proc_sum[c] > 0) report.skin_gain[c] = std::clamp(photo_sum[c] / proc_sum[c], kMinSkinGain, kMaxSkinGain);
  }

  const std::vector<int> mirror = MirrorTexels(head, b, region);
  const std::vector<int> border = BorderDistance(region, t, o.feather_texels);
  for (int g = 0; g < b.size(); ++g) {
    const int texel_index = b.texel[g];
    const bool in_region = region[texel_index];
    if (!in_region && !skin_all[texel_index]) continue;
    float* texel = maps.texel(texel_index);
    Vec3d base = ProceduralRgb(texel, k);
    if (skin_all[texel_index]) base = base.cwiseProduct(report.skin_gain);
    double alpha = 0;
    Vec3d colour = Vec3d::Zero();
    if (in_region) {
      ++report.region_texels;
      const double w = s[g].weight;
      const double wm = mirror[g] >= 0 ? s[mirror[g]].weight : 0.0;
      alpha = w + (1 - w) * wm;
      if (alpha > 0) {
        colour = (w * s[g].colour + (1 - w) * wm * (mirror[g] >= 0 ? s[mirror[g]].colour : Vec3d::Zero())) / alpha;
      }
      if ((1 - w) * wm > w) ++report.mirrored_texels;
      alpha *= SmoothStep(0, o.feather_texels, border[texel_index]);
    }
    const Vec3d rgb = ((1 - alpha) * base + alpha * colour).cwiseMax(0.0).cwiseMin(1.0);
    float sh[kAttrColorChannels];
    ActivateColor(texel + kAttrColor, sh, k);
    for (int c = 0; c < 3; ++c) texel[kAttrColor + c] = InverseColorDc(static_cast<float>(rgb[c]), k);
    for (int c = 3; c < kAttrColorChannels; ++c) {
      texel[kAttrColor + c] = InverseColorCoefficient(static_cast<float>((1 - alpha) * sh[c]), k);
    }
  }
  return report;
}

}  // namespace gaia
