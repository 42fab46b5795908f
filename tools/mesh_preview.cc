// File: mesh_preview.cc
//
// CPU preview rasterizer: triangles are transformed to camera space, clipped against the near
// plane and a guard band, snapped to a 1/256-pixel fixed-point grid and rasterized with integer
// edge functions (exact top-left fill rule, watertight across shared edges) into a visibility
// buffer per band of rows; visible samples are then shaded and box-filtered down.
//
//   RgbImage tile = RenderMeshPreview(head.v_template, head.faces, albedo, PreviewCamera{},
//                                     Vec3f(1, 1, 1));
#include "tools/mesh_preview.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

namespace gaia {
namespace {

constexpr float kNearZ = 1e-3f;
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixelOne = int64_t{1} << kSubpixelBits;
constexpr int64_t kSubpixelHalf = kSubpixelOne / 2;
constexpr int kMaxClipVertices = 16;
constexpr int kBandRows = 8;  // output rows per work item

// Camera-space attributes carried through clipping.
struct ClipVertex {
  Vec3f pos;     // camera space: x right, y up, z forward (into the scene)
  Vec3f normal;  // camera space, unnormalised, already flipped toward the viewer
  Vec3f albedo;
};

// A clipped triangle ready for rasterization at the supersampled resolution.
struct RasterTriangle {
  ClipVertex v[3];
  int64_t sx[3], sy[3];  // fixed-point screen positions (y down)
  float inv_z[3];
  float inv_area;                  // 1 / (twice the signed fixed-point area), area > 0
  Vec3f face_normal;               // camera space, unit, facing the viewer
  int min_x, max_x, min_y, max_y;  // inclusive sample-index bounding box, inside the image
};

struct CameraFrame {
  Vec3f eye, right, up, forward;
  float focal = 0;  // pixels at the supersampled resolution
  float cx = 0, cy = 0;
  int width = 0, height = 0;  // supersampled
};

struct ClipPlane {
  float a, b, c, d;  // inside where a*x + b*y + c*z + d >= 0
  float Eval(const Vec3f& p) const { return a * p.x() + b * p.y() + c * p.z() + d; }
};

int64_t FloorDiv(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
int64_t CeilDiv(int64_t a, int64_t b) { return -FloorDiv(-a, b); }

ClipVertex Lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  return {a.pos + t * (b.pos - a.pos), a.normal + t * (b.normal - a.normal),
          a.albedo + t * (b.albedo - a.albedo)};
}

// Sutherland-Hodgman against one plane. Intersections are always interpolated from the inside
// endpoint, so two triangles sharing an edge get bit-identical clip points (no cracks).
int ClipPolygon(const ClipVertex* in, int n, const ClipPlane& plane, ClipVertex* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const float da = plane.Eval(a.pos);
    const float db = plane.Eval(b.pos);
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      if (da >= 0) {
        out[m++] = Lerp(a, b, da / (da - db));
      } else {
        out[m++] = Lerp(b, a, db / (db - da));
      }
    }
  }
  return m;
}

// Edge function of edge a→b at p (twice the signed area of a, b, p), y down.
inline int64_t Edge(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// For triangles with positive Edge(v0, v1, v2): top edges are horizontal going right, left
// edges go up. Samples exactly on other edges belong to the neighbour.
inline bool IsTopLeft(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  const int64_t dy = by - ay;
  return dy < 0 || (dy == 0 && bx - ax > 0);
}

// Appends the triangle (a, b, c) after clipping to `tris` if it covers any sample.
void SetupTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                   const Vec3f& face_normal, const CameraFrame& cam,
                   std::vector<RasterTriangle>& tris) {
  RasterTriangle t;
  t.v[0] = a;
  t.v[1] = b;
  t.v[2] = c;
  for (int k = 0; k < 3; ++k) {
    const Vec3f& p = t.v[k].pos;
    const double inv_z = 1.0 / static_cast<double>(p.z());
    const double px = cam.cx + cam.focal * p.x() * inv_z;
    const double py = cam.cy - cam.focal * p.y() * inv_z;
    t.sx[k] = std::llround(px * static_cast<double>(kSubpixelOne));
    t.sy[k] = std::llround(py * static_cast<double>(kSubpixelOne));
    t.inv_z[k] = static_cast<float>(inv_z);
  }
  int64_t area = Edge(t.sx[0], t.sy[0], t.sx[1], t.sy[1], t.sx[2], t.sy[2]);
  if (area == 0) return;
  if (area < 0) {  // two-sided: reorder to the positive winding
    std::swap(t.v[1], t.v[2]);
    std::swap(t.sx[1], t.sx[2]);
    std::swap(t.sy[1], t.sy[2]);
    std::swap(t.inv_z[1], t.inv_z[2]);
    area = -area;
  }
  const int64_t min_sx = std::min({t.sx[0], t.sx[1], t.sx[2]});
  const int64_t max_sx = std::max({t.sx[0], t.sx[1], t.sx[2]});
  const int64_t min_sy = std::min({t.sy[0], t.sy[1], t.sy[2]});
  const int64_t max_sy = std::max({t.sy[0], t.sy[1], t.sy[2]});
  // Sample i has its centre at i * one + half.
  const int64_t x0 = std::max<int64_t>(0, CeilDiv(min_sx - kSubpixelHalf, kSubpixelOne));
  const int64_t x1 =
      std::min<int64_t>(cam.width - 1, FloorDiv(max_sx - kSubpixelHalf, kSubpixelOne));
  const int64_t y0 = std::max<int64_t>(0, CeilDiv(min_sy - kSubpixelHalf, kSubpixelOne));
  const int64_t y1 =
      std::min<int64_t>(cam.height - 1, FloorDiv(max_sy - kSubpixelHalf, kSubpixelOne));
  if (x0 > x1 || y0 > y1) return;
  t.min_x = static_cast<int>(x0);
  t.max_x = static_cast<int>(x1);
  t.min_y = static_cast<int>(y0);
  t.max_y = static_cast<int>(y1);
  t.inv_area = static_cast<float>(1.0 / static_cast<double>(area));
  t.face_normal = face_normal;
  tris.push_back(t);
}

// Per-band visibility buffer.
struct BandBuffers {
  std::vector<float> depth;
  std::vector<int> tri;
  std::vector<float> b1, b2;  // perspective-correct barycentrics of vertices 1 and 2
};

void RasterizeBand(const std::vector<RasterTriangle>& tris, int s0, int s1, int width,
                   BandBuffers& buf) {
  const size_t n = static_cast<size_t>(s1 - s0) * width;
  buf.depth.assign(n, std::numeric_limits<float>::infinity());
  buf.tri.assign(n, -1);
  buf.b1.resize(n);
  buf.b2.resize(n);
  for (size_t ti = 0; ti < tris.size(); ++ti) {
    const RasterTriangle& t = tris[ti];
    const int y_begin = std::max(t.min_y, s0);
    const int y_end = std::min(t.max_y, s1 - 1);
    if (y_begin > y_end) continue;
    // Edge k is opposite vertex k: e0 = edge(1→2), e1 = edge(2→0), e2 = edge(0→1).
    const int64_t ax[3] = {t.sx[1], t.sx[2], t.sx[0]};
    const int64_t ay[3] = {t.sy[1], t.sy[2], t.sy[0]};
    const int64_t bx[3] = {t.sx[2], t.sx[0], t.sx[1]};
    const int64_t by[3] = {t.sy[2], t.sy[0], t.sy[1]};
    int64_t bias[3], step_x[3], step_y[3], row_start[3];
    const int64_t px0 = t.min_x * kSubpixelOne + kSubpixelHalf;
    const int64_t py0 = y_begin * kSubpixelOne + kSubpixelHalf;
    for (int k = 0; k < 3; ++k) {
      bias[k] = IsTopLeft(ax[k], ay[k], bx[k], by[k]) ? 0 : -1;
      step_x[k] = -(by[k] - ay[k]) * kSubpixelOne;
      step_y[k] = (bx[k] - ax[k]) * kSubpixelOne;
      row_start[k] = Edge(ax[k], ay[k], bx[k], by[k], px0, py0);
    }
    for (int y = y_begin; y <= y_end; ++y) {
      int64_t e0 = row_start[0], e1 = row_start[1], e2 = row_start[2];
      const size_t row_offset = static_cast<size_t>(y - s0) * width;
      for (int x = t.min_x; x <= t.max_x; ++x) {
        if (((e0 + bias[0]) | (e1 + bias[1]) | (e2 + bias[2])) >= 0) {
          const float w0 = static_cast<float>(e0) * t.inv_area * t.inv_z[0];
          const float w1 = static_cast<float>(e1) * t.inv_area * t.inv_z[1];
          const float w2 = static_cast<float>(e2) * t.inv_area * t.inv_z[2];
          const float sum = w0 + w1 + w2;
          if (sum > 0) {
            const float z = 1.0f / sum;
            const size_t idx = row_offset + x;
            if (z < buf.depth[idx]) {
              buf.depth[idx] = z;
              buf.tri[idx] = static_cast<int>(ti);
              buf.b1[idx] = w1 * z;
              buf.b2[idx] = w2 * z;
            }
          }
        }
        e0 += step_x[0];
        e1 += step_x[1];
        e2 += step_x[2];
      }
      row_start[0] += step_y[0];
      row_start[1] += step_y[1];
      row_start[2] += step_y[2];
    }
  }
}

// The light rig, in camera space (x right, y up, z into the scene; -z points at the camera).
struct LightRig {
  Vec3f key_dir = Vec3f(-0.50f, 0.60f, -0.65f).normalized();  // upper left front
  Vec3f key_color = Vec3f(1.00f, 0.96f, 0.90f);
  float key_wrap = 0.35f;  // wrapped diffuse: a soft terminator, like a large soft box
  Vec3f fill_dir = Vec3f(0.70f, -0.05f, -0.70f).normalized();  // right front, slightly low
  Vec3f fill_color = Vec3f(0.22f, 0.25f, 0.30f);
  Vec3f rim_dir = Vec3f(0.40f, 0.45f, 0.80f).normalized();  // behind, upper right
  Vec3f rim_color = Vec3f(0.30f, 0.30f, 0.32f);
  Vec3f sky_color = Vec3f(0.19f, 0.20f, 0.23f);  // hemisphere ambient from above
  Vec3f ground_color = Vec3f(0.09f, 0.08f, 0.07f);
  float specular = 0.14f;
  float shininess = 48.0f;
};

// Linear below `knee`, then an exponential shoulder approaching 1 (C1-continuous).
inline float Shoulder(float x) {
  constexpr float kKnee = 0.85f;
  if (x <= kKnee) return std::max(x, 0.0f);
  return kKnee + (1.0f - kKnee) * (1.0f - std::exp(-(x - kKnee) / (1.0f - kKnee)));
}

Vec3f Shade(const RasterTriangle& t, float b1, float b2, const LightRig& rig) {
  const float b0 = 1.0f - b1 - b2;
  const Vec3f pos = b0 * t.v[0].pos + b1 * t.v[1].pos + b2 * t.v[2].pos;
  const Vec3f albedo = b0 * t.v[0].albedo + b1 * t.v[1].albedo + b2 * t.v[2].albedo;
  Vec3f n = b0 * t.v[0].normal + b1 * t.v[1].normal + b2 * t.v[2].normal;
  const float pos_norm = pos.norm();
  const Vec3f view = pos_norm > 0 ? Vec3f(-pos / pos_norm) : Vec3f(0, 0, -1);
  const float n_norm = n.norm();
  n = n_norm > 1e-6f ? Vec3f(n / n_norm) : t.face_normal;
  // Interpolated normals can still point away near silhouettes: bend them onto the view plane.
  const float n_dot_v = n.dot(view);
  if (n_dot_v < 0) {
    const Vec3f bent = n - n_dot_v * view;
    const float bent_norm = bent.norm();
    n = bent_norm > 1e-6f ? Vec3f(bent / bent_norm) : t.face_normal;
  }

  const float n_dot_key = n.dot(rig.key_dir);
  const float key = std::max(0.0f, (n_dot_key + rig.key_wrap) / (1.0f + rig.key_wrap));
  const float fill = std::max(0.0f, n.dot(rig.fill_dir));
  const float rim = std::max(0.0f, n.dot(rig.rim_dir));
  const float sky = 0.5f + 0.5f * n.y();
  const Vec3f ambient = rig.ground_color + sky * (rig.sky_color - rig.ground_color);
  const Vec3f irradiance =
      ambient + key * rig.key_color + fill * rig.fill_color + rim * rig.rim_color;
  Vec3f color = albedo.cwiseProduct(irradiance);

  const Vec3f half = (rig.key_dir + view).normalized();
  const float n_dot_h = std::max(0.0f, n.dot(half));
  const float spec =
      rig.specular * std::pow(n_dot_h, rig.shininess) * SmoothStep(0.0f, 0.15f, n_dot_key);
  color += spec * rig.key_color;
  return Vec3f(Shoulder(color.x()), Shoulder(color.y()), Shoulder(color.z()));
}

bool MakeCameraFrame(const PreviewCamera& camera, int ss, CameraFrame& frame) {
  const Vec3f forward = camera.target - camera.eye;
  if (!(forward.norm() > 0) || !std::isfinite(forward.norm())) return false;
  frame.forward = forward.normalized();
  const Vec3f right = frame.forward.cross(camera.up);
  if (!(right.norm() > 1e-6f * std::max(1.0f, camera.up.norm()))) return false;
  frame.right = right.normalized();
  frame.up = frame.right.cross(frame.forward);
  frame.eye = camera.eye;
  if (!(camera.fov_y_degrees > 0 && camera.fov_y_degrees < 180)) return false;
  frame.width = camera.width * ss;
  frame.height = camera.height * ss;
  const double half_fov = 0.5 * camera.fov_y_degrees * kPi / 180.0;
  frame.focal = static_cast<float>(0.5 * frame.height / std::tan(half_fov));
  frame.cx = 0.5f * static_cast<float>(frame.width);
  frame.cy = 0.5f * static_cast<float>(frame.height);
  return true;
}

}  // namespace

Points3f ComputeSmoothVertexNormals(const Points3f& vertices, const Faces3i& faces) {
  const int nv = static_cast<int>(vertices.rows());
  Points3f normals = Points3f::Zero(nv, 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const int i0 = faces(f, 0), i1 = faces(f, 1), i2 = faces(f, 2);
    if (i0 < 0 || i1 < 0 || i2 < 0 || i0 >= nv || i1 >= nv || i2 >= nv) continue;
    const Vec3f p0 = vertices.row(i0).transpose();
    const Vec3f e1 = vertices.row(i1).transpose() - p0;
    const Vec3f e2 = vertices.row(i2).transpose() - p0;
    const Vec3f n = e1.cross(e2);  // length = twice the area: area weighting
    if (!n.allFinite()) continue;
    normals.row(i0) += n.transpose();
    normals.row(i1) += n.transpose();
    normals.row(i2) += n.transpose();
  }
  for (int v = 0; v < nv; ++v) {
    const float len = normals.row(v).norm();
    if (len > 0) {
      normals.row(v) /= len;
    } else {
      normals.row(v).setZero();
    }
  }
  return normals;
}

RgbImage RenderMeshPreview(const Points3f& vertices, const Faces3i& faces,
                           const Points3f& vertex_albedo, const PreviewCamera& camera,
                           const Vec3f& background) {
  if (camera.width <= 0 || camera.height <= 0) return RgbImage{};
  const int ss = std::max(1, camera.supersample);
  CameraFrame cam;
  if (!MakeCameraFrame(camera, ss, cam)) return RgbImage{};

  // Vertices and normals to camera space.
  const int nv = static_cast<int>(vertices.rows());
  const Points3f normals = ComputeSmoothVertexNormals(vertices, faces);
  Mat3f world_to_cam;
  world_to_cam.row(0) = cam.right.transpose();
  world_to_cam.row(1) = cam.up.transpose();
  world_to_cam.row(2) = cam.forward.transpose();
  std::vector<Vec3f> cam_pos(nv), cam_normal(nv);
  for (int v = 0; v < nv; ++v) {
    cam_pos[v] = world_to_cam * (vertices.row(v).transpose() - cam.eye);
    cam_normal[v] = world_to_cam * normals.row(v).transpose();
  }
  const bool has_albedo = vertex_albedo.rows() == vertices.rows();
  const Vec3f default_albedo(0.7f, 0.7f, 0.7f);

  // Near plane plus a guard band one image wide on every side (keeps fixed-point in range).
  const float guard = static_cast<float>(std::max(cam.width, cam.height));
  const float w = static_cast<float>(cam.width), h = static_cast<float>(cam.height);
  const ClipPlane planes[] = {
      {0, 0, 1, -kNearZ},
      {cam.focal, 0, cam.cx + guard, 0},
      {-cam.focal, 0, w + guard - cam.cx, 0},
      {0, -cam.focal, cam.cy + guard, 0},
      {0, cam.focal, h + guard - cam.cy, 0},
  };

  std::vector<RasterTriangle> tris;
  tris.reserve(static_cast<size_t>(faces.rows()));
  ClipVertex poly_a[kMaxClipVertices], poly_b[kMaxClipVertices];
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const int idx[3] = {faces(f, 0), faces(f, 1), faces(f, 2)};
    if (std::any_of(idx, idx + 3, [nv](int i) { return i < 0 || i >= nv; })) continue;
    const Vec3f& p0 = cam_pos[idx[0]];
    const Vec3f& p1 = cam_pos[idx[1]];
    const Vec3f& p2 = cam_pos[idx[2]];
    if (!p0.allFinite() || !p1.allFinite() || !p2.allFinite()) continue;
    if (p0.z() < kNearZ && p1.z() < kNearZ && p2.z() < kNearZ) continue;
    // Cross products are taken in world space: (right, up, forward) is a left-handed basis.
    const Vec3f w0 = vertices.row(idx[0]).transpose();
    Vec3f face_normal =
        world_to_cam *
        (vertices.row(idx[1]).transpose() - w0).cross(vertices.row(idx[2]).transpose() - w0);
    const float fn_norm = face_normal.norm();
    if (!(fn_norm > 0) || !std::isfinite(fn_norm)) continue;
    face_normal /= fn_norm;
    // Two-sided: orient the face (and the vertex normals it interpolates) toward the viewer.
    const float facing = face_normal.dot(-p0) >= 0 ? 1.0f : -1.0f;
    face_normal *= facing;
    for (int k = 0; k < 3; ++k) {
      poly_a[k].pos = cam_pos[idx[k]];
      poly_a[k].normal = facing * cam_normal[idx[k]];
      poly_a[k].albedo = has_albedo ? Vec3f(vertex_albedo.row(idx[k]).transpose()) : default_albedo;
    }
    int n = 3;
    ClipVertex* in = poly_a;
    ClipVertex* out = poly_b;
    for (const ClipPlane& plane : planes) {
      bool all_inside = true;
      for (int k = 0; k < n && all_inside; ++k) all_inside = plane.Eval(in[k].pos) >= 0;
      if (all_inside) continue;
      n = ClipPolygon(in, n, plane, out);
      std::swap(in, out);
      if (n < 3) break;
    }
    for (int k = 1; k + 1 < n; ++k) SetupTriangle(in[0], in[k], in[k + 1], face_normal, cam, tris);
  }

  RgbImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
  const LightRig rig;
  const int num_bands = (camera.height + kBandRows - 1) / kBandRows;
  const float inv_samples = 1.0f / static_cast<float>(ss * ss);
  std::atomic<int> next_band{0};
  auto worker = [&]() {
    BandBuffers buf;
    for (int band = next_band++; band < num_bands; band = next_band++) {
      const int r0 = band * kBandRows;
      const int r1 = std::min(camera.height, r0 + kBandRows);
      const int s0 = r0 * ss;
      RasterizeBand(tris, s0, r1 * ss, cam.width, buf);
      for (int r = r0; r < r1; ++r) {
        for (int x = 0; x < camera.width; ++x) {
          Vec3f sum = Vec3f::Zero();
          for (int sy = 0; sy < ss; ++sy) {
            const size_t row = static_cast<size_t>((r - r0) * ss + sy) * cam.width;
            for (int sx = 0; sx < ss; ++sx) {
              const size_t i = row + static_cast<size_t>(x) * ss + sx;
              const int t = buf.tri[i];
              sum += t < 0 ? background : Shade(tris[t], buf.b1[i], buf.b2[i], rig);
            }
          }
          SetPixel(image, x, r, sum * inv_samples);
        }
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int num_threads =
      static_cast<int>(std::min<unsigned>(hw, static_cast<unsigned>(num_bands)));
  std::vector<std::thread> threads;
  for (int i = 1; i < num_threads; ++i) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  return image;
}

RgbImage ComposeGrid(const std::vector<RgbImage>& tiles, int columns, const Vec3f& gap_color,
                     int gap_px) {
  if (tiles.empty() || columns < 1 || gap_px < 0) return RgbImage{};
  const int w = tiles[0].width, h = tiles[0].height;
  for (const RgbImage& tile : tiles) {
    if (tile.width != w || tile.height != h || w <= 0 || h <= 0 ||
        tile.rgb.size() != static_cast<size_t>(w) * h * 3) {
      return RgbImage{};
    }
  }
  const int n = static_cast<int>(tiles.size());
  const int rows = (n + columns - 1) / columns;
  RgbImage grid =
      MakeRgbImage(columns * w + (columns + 1) * gap_px, rows * h + (rows + 1) * gap_px, gap_color);
  for (int k = 0; k < n; ++k) {
    const int x0 = gap_px + (k % columns) * (w + gap_px);
    const int y0 = gap_px + (k / columns) * (h + gap_px);
    for (int y = 0; y < h; ++y) {
      const float* src = tiles[k].rgb.data() + static_cast<size_t>(y) * w * 3;
      float* dst = grid.rgb.data() + (static_cast<size_t>(y0 + y) * grid.width + x0) * 3;
      std::copy(src, src + static_cast<size_t>(w) * 3, dst);
    }
  }
  return grid;
}

}  // namespace gaia
