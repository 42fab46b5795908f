#include "tests/render/test_scenes.h"

#include <algorithm>
#include <cmath>

#include "core/util/rng.h"

namespace gaia {
namespace {

float Sigmoid(double x) { return static_cast<float>(1.0 / (1.0 + std::exp(-x))); }
double Softplus(double x) { return std::log1p(std::exp(x)); }

}  // namespace

GaussianCloud RandomCloudScene(int n, uint64_t seed) {
  SplitMix64 rng(seed);
  GaussianCloud cloud(n, 1);
  for (int i = 0; i < n; ++i) {
    cloud.SetPosition(i, Vec3f(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(3, 5)));
    Vec3f s;
    for (int k = 0; k < 3; ++k) s[k] = static_cast<float>(std::exp(rng.Uniform(std::log(0.005), std::log(0.03))));
    cloud.SetScale(i, s);
    cloud.SetRotation(i, Eigen::Vector4f(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()));
    cloud.opacities[i] = Sigmoid(rng.Uniform(-2, 3));
    float* sh = cloud.sh_of(i);
    for (int k = 0; k < 3; ++k) sh[k] = static_cast<float>(rng.Uniform(-1.5, 1.5));
    for (int k = 3; k < 12; ++k) sh[k] = static_cast<float>(rng.Uniform(-0.2, 0.2));
  }
  return cloud;
}

Camera RandomCloudCamera(int width, int height) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fy = height / (2.0 * std::tan(30.0 * kPi / 180.0));
  c.fx = c.fy;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}

GaussianCloud HeadShellScene(int n, uint64_t seed) {
  SplitMix64 rng(seed);
  GaussianCloud cloud(n, 1);
  const Vec3d axes(0.08, 0.11, 0.10);
  for (int i = 0; i < n; ++i) {
    // Uniform direction, pushed onto the ellipsoid; normal from the implicit gradient.
    Vec3d d(rng.Normal(), rng.Normal(), rng.Normal());
    d.normalize();
    const Vec3d p = d.cwiseProduct(axes);
    const Vec3d normal = p.cwiseQuotient(axes.cwiseProduct(axes)).normalized();
    cloud.SetPosition(i, p.cast<float>());
    // Orientation: local z along the normal (quaternion from (0,0,1) to n), random twist.
    const Eigen::Quaterniond align = Eigen::Quaterniond::FromTwoVectors(Vec3d::UnitZ(), normal);
    const Eigen::Quaterniond twist(Eigen::AngleAxisd(rng.Uniform(0, 2 * kPi), Vec3d::UnitZ()));
    const Eigen::Quaterniond q = align * twist;
    cloud.SetRotation(i, Eigen::Vector4f(q.w(), q.x(), q.y(), q.z()));
    // The avatar's activation exp(−3 − softplus(3.2 − a)), a ~ N(0, 0.7): ~2 mm at 65K splats
    // (about the spacing, as in a trained avatar), shrunk with the spacing for denser clouds.
    const double density = std::sqrt(65536.0 / std::max(n, 1));
    auto scale = [&] {
      return static_cast<float>(std::min(0.0498, std::exp(-3.0 - Softplus(3.2 - 0.7 * rng.Normal())) * density));
    };
    cloud.SetScale(i, Vec3f(scale(), scale(), 0.2f * scale()));
    cloud.opacities[i] = Sigmoid(rng.Normal() + 2.5);
    float* sh = cloud.sh_of(i);
    const double tone = rng.Uniform(-0.3, 0.3);
    sh[0] = static_cast<float>(0.9 + tone);
    sh[1] = static_cast<float>(0.3 + tone);
    sh[2] = static_cast<float>(0.0 + tone);
    for (int k = 3; k < 12; ++k) sh[k] = static_cast<float>(rng.Uniform(-0.1, 0.1));
  }
  return cloud;
}

Camera HeadShellCamera(int width, int height, double yaw) {
  OrbitParams orbit;
  orbit.yaw = yaw;
  orbit.pitch = 0.15;
  orbit.radius = 1.2;  // the head fills ~80% of the frame
  return OrbitCamera(orbit, width, height);
}

}  // namespace gaia
