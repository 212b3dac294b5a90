#include <hexapod_sim/depth_camera.h>

#include "terrain_geometry.h"

#include <hexapod_description/validation.h>

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>

namespace hexapod_sim {

void CameraConfig::validate() const {
  namespace v = hexapod_description::validation;
  v::requireNonEmpty("CameraConfig.optical_frame", optical_frame);
  v::requireRange("CameraConfig.width", width, 1, 16384, "px");
  v::requireRange("CameraConfig.height", height, 1, 16384, "px");
  if (!(hfov > 0.0 && hfov < M_PI)) throw hexapod_description::ParameterError("CameraConfig.hfov", v::toText(hfov), "(0, pi) rad");
  v::requireNonNegative("CameraConfig.min_range", min_range, "m");
  v::requireOrdered("CameraConfig.min_range", min_range, "CameraConfig.max_range", max_range);
  v::requireNonNegative("CameraConfig.noise_sigma0", noise_sigma0, "m");
  v::requireNonNegative("CameraConfig.noise_sigma_quadratic", noise_sigma_quadratic, "1/m");
  v::requireRange("CameraConfig.dropout_probability", dropout_probability, 0.0, 1.0);
}

PinholeIntrinsics PinholeIntrinsics::fromConfig(const CameraConfig& c) {
  PinholeIntrinsics k;
  k.fx = 0.5 * c.width / std::tan(0.5 * c.hfov);
  k.fy = k.fx;
  k.cx = 0.5 * c.width;
  k.cy = 0.5 * c.height;
  return k;
}

FastRng::FastRng(uint64_t seed) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull;
  for (auto& w : s_) {  // splitmix64 seeding
    z += 0x9e3779b97f4a7c15ull;
    uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    w = x ^ (x >> 31);
  }
}

double FastRng::uniform() {
  const uint64_t result = s_[0] + s_[3];
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = (s_[3] << 45) | (s_[3] >> 19);
  return static_cast<double>(result >> 11) * 0x1.0p-53;
}

double FastRng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * M_PI * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

namespace {

RTCScene triangleScene(RTCDevice dev, const detail::TriangleMesh& m) {
  RTCScene s = rtcNewScene(dev);
  if (!m.triangles.empty()) {
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
    for (size_t i = 0; i < m.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(m.vertices[i][k]);
    for (size_t i = 0; i < m.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(m.triangles[i][k]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(s);
  return s;
}

}  // namespace

struct DepthCamera::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  RTCScene terrain = nullptr;
  RTCScene proto[3] = {nullptr, nullptr, nullptr};  // unit box, unit sphere, unit cylinder
  std::vector<RTCGeometry> instances;               // one per robot shape
  const Simulator* sim = nullptr;
  int terrain_version = -1;

  ~Impl() {
    if (top) rtcReleaseScene(top);
    if (terrain) rtcReleaseScene(terrain);
    for (auto* p : proto)
      if (p) rtcReleaseScene(p);
    if (device) rtcReleaseDevice(device);
  }

  void buildPrototypes() {
    detail::TriangleMesh box;
    TerrainBox unit;
    detail::appendBox(unit, &box);
    proto[0] = triangleScene(device, box);
    // exact sphere primitive, radius 1
    proto[1] = rtcNewScene(device);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    v[0] = v[1] = v[2] = 0.0f;
    v[3] = 1.0f;
    rtcCommitGeometry(g);
    rtcAttachGeometry(proto[1], g);
    rtcReleaseGeometry(g);
    rtcCommitScene(proto[1]);
    // cylinder radius 1, z in [-0.5, 0.5], 32 facets (max radial error 0.5 % of r)
    detail::TriangleMesh cyl;
    const int n = 32;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      cyl.vertices.emplace_back(std::cos(a), std::sin(a), -0.5);
      cyl.vertices.emplace_back(std::cos(a), std::sin(a), 0.5);
    }
    cyl.vertices.emplace_back(0, 0, -0.5);
    cyl.vertices.emplace_back(0, 0, 0.5);
    const int c0 = 2 * n, c1 = 2 * n + 1;
    for (int k = 0; k < n; ++k) {
      const int a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % n), b1 = b0 + 1;
      cyl.triangles.emplace_back(a0, b0, b1);
      cyl.triangles.emplace_back(a0, b1, a1);
      cyl.triangles.emplace_back(c0, b0, a0);
      cyl.triangles.emplace_back(c1, a1, b1);
    }
    proto[2] = triangleScene(device, cyl);
  }

  void rebuild(const Simulator& s, bool see_robot) {
    if (top) rtcReleaseScene(top);
    if (terrain) rtcReleaseScene(terrain);
    instances.clear();
    detail::TriangleMesh m;
    const Terrain& t = s.terrain();
    if (t.ground_plane) {
      const int b = 0;
      const double L = 1000.0, z = t.ground_z;
      m.vertices = {{-L, -L, z}, {L, -L, z}, {L, L, z}, {-L, L, z}};
      m.triangles = {{b, b + 1, b + 2}, {b, b + 2, b + 3}};
    }
    for (const auto& box : t.boxes) detail::appendBox(box, &m);
    for (const auto& hm : t.heightmaps) detail::appendHeightmap(hm, &m);
    terrain = triangleScene(device, m);
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(top, RTC_BUILD_QUALITY_LOW);
    RTCGeometry ti = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(ti, terrain);
    const float id[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(ti, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, id);
    rtcCommitGeometry(ti);
    rtcAttachGeometry(top, ti);
    rtcReleaseGeometry(ti);
    if (see_robot) {
      for (const auto& shape : s.robotShapes()) {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(g, proto[shape.type]);
        rtcAttachGeometry(top, g);
        instances.push_back(g);
        rtcReleaseGeometry(g);  // the scene keeps a reference
      }
    }
    terrain_version = s.terrainVersion();
    sim = &s;
  }

  void updateRobot(const Simulator& s) {
    const auto& shapes = s.robotShapes();
    for (size_t i = 0; i < instances.size(); ++i) {
      const RobotShape& sh = shapes[i];
      Eigen::Affine3d t(s.linkPose(sh.link) * sh.origin);
      t.linear() = t.linear() * sh.size.asDiagonal();  // scale the unit prototype
      float xfm[12];
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) xfm[3 * c + r] = static_cast<float>(t.matrix()(r, c));
      rtcSetGeometryTransform(instances[i], 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
      rtcCommitGeometry(instances[i]);
    }
    rtcCommitScene(top);
  }
};

DepthCamera::DepthCamera(const CameraConfig& config) : impl_(std::make_unique<Impl>()), config_(config), rng_(config.seed) {
  config_.validate();
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw SimError("Embree: rtcNewDevice failed");
  impl_->buildPrototypes();
}

DepthCamera::~DepthCamera() = default;

DepthFrame DepthCamera::render(const Simulator& sim) {
  const CameraConfig& c = config_;
  const PinholeIntrinsics k = PinholeIntrinsics::fromConfig(c);
  const Eigen::Isometry3d cam = sim.linkPose(c.optical_frame);
  const Eigen::Matrix3d R = cam.linear();
  const Eigen::Vector3d o = cam.translation();
  DepthFrame f;
  f.width = c.width;
  f.height = c.height;
  f.depth.assign(static_cast<size_t>(c.width) * c.height, std::numeric_limits<float>::quiet_NaN());
  f.points.reserve(f.depth.size());

  if (impl_->sim != &sim || impl_->terrain_version != sim.terrainVersion()) impl_->rebuild(sim, c.see_robot);
  if (!impl_->instances.empty()) impl_->updateRobot(sim);
  else rtcCommitScene(impl_->top);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const bool noisy = c.noise_sigma0 > 0 || c.noise_sigma_quadratic > 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> row(c.width, nan);
  for (int v = 0; v < c.height; ++v) {
    const double yc = (v + 0.5 - k.cy) / k.fy;
    // 1. cast the row in packets of 16 coherent rays
    for (int u0 = 0; u0 < c.width; u0 += 16) {
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[16];
      for (int i = 0; i < 16; ++i) {
        const int u = u0 + i;
        valid[i] = u < c.width ? -1 : 0;
        const Eigen::Vector3d d = R * Eigen::Vector3d((std::min(u, c.width - 1) + 0.5 - k.cx) / k.fx, yc, 1.0);
        rh.ray.org_x[i] = static_cast<float>(o.x());
        rh.ray.org_y[i] = static_cast<float>(o.y());
        rh.ray.org_z[i] = static_cast<float>(o.z());
        rh.ray.dir_x[i] = static_cast<float>(d.x());
        rh.ray.dir_y[i] = static_cast<float>(d.y());
        rh.ray.dir_z[i] = static_cast<float>(d.z());
        rh.ray.tnear[i] = static_cast<float>(c.min_range);
        rh.ray.tfar[i] = static_cast<float>(c.max_range);
        rh.ray.mask[i] = 0xffffffffu;
        rh.ray.flags[i] = 0;
        rh.ray.time[i] = 0.0f;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->top, &ctx, &rh);
      for (int i = 0; i < 16 && u0 + i < c.width; ++i)
        row[u0 + i] = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar[i] : nan;
    }
    // 2. sensor model: dropouts, then Gaussian depth noise sigma(z) = sigma0 + sigma2 z^2
    for (int u = 0; u < c.width; ++u) {
      double z = row[u];
      if (std::isnan(z)) continue;
      if (c.dropout_probability > 0 && rng_.uniform() < c.dropout_probability) continue;
      if (noisy) z += (c.noise_sigma0 + c.noise_sigma_quadratic * z * z) * rng_.normal();
      if (z < c.min_range || z > c.max_range) continue;
      f.depth[static_cast<size_t>(v) * c.width + u] = static_cast<float>(z);
      f.points.emplace_back(static_cast<float>(z * (u + 0.5 - k.cx) / k.fx), static_cast<float>(z * yc),
                            static_cast<float>(z));
    }
  }
  return f;
}

}  // namespace hexapod_sim
