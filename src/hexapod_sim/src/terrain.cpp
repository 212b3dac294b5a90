#include <hexapod_sim/terrain.h>

#include "terrain_geometry.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace hexapod_sim {

Eigen::Isometry3d TerrainBox::pose() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = position;
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return t;
}

namespace detail {

void appendBox(const TerrainBox& box, TriangleMesh* mesh) {
  const Eigen::Isometry3d t = box.pose();
  const int base = static_cast<int>(mesh->vertices.size());
  for (int k = 0; k < 8; ++k) {
    Eigen::Vector3d c((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    mesh->vertices.push_back(t * c.cwiseProduct(box.size));
  }
  // faces as quads (outward, counter-clockwise)
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh->triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    mesh->triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

void appendHeightmap(const TerrainHeightmap& hm, TriangleMesh* mesh) {
  const int nr = static_cast<int>(hm.heights.rows()), nc = static_cast<int>(hm.heights.cols());
  if (nr < 2 || nc < 2) return;
  const int base = static_cast<int>(mesh->vertices.size());
  auto vid = [&](int i, int j) { return base + i * nc + j; };
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nc; ++j)
      mesh->vertices.emplace_back(hm.origin.x() + i * hm.resolution, hm.origin.y() + j * hm.resolution, hm.heights(i, j));
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nc; ++j) {
      mesh->triangles.emplace_back(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1));
      mesh->triangles.emplace_back(vid(i, j), vid(i + 1, j + 1), vid(i, j + 1));
    }
  // skirts: a wall from each boundary vertex down to base_z
  auto skirt = [&](int i0, int j0, int i1, int j1) {
    const int b = static_cast<int>(mesh->vertices.size());
    mesh->vertices.emplace_back(hm.origin.x() + i0 * hm.resolution, hm.origin.y() + j0 * hm.resolution, hm.base_z);
    mesh->vertices.emplace_back(hm.origin.x() + i1 * hm.resolution, hm.origin.y() + j1 * hm.resolution, hm.base_z);
    mesh->triangles.emplace_back(vid(i0, j0), b, b + 1);
    mesh->triangles.emplace_back(vid(i0, j0), b + 1, vid(i1, j1));
  };
  for (int i = 0; i + 1 < nr; ++i) {
    skirt(i, 0, i + 1, 0);
    skirt(i + 1, nc - 1, i, nc - 1);
  }
  for (int j = 0; j + 1 < nc; ++j) {
    skirt(nr - 1, j, nr - 1, j + 1);
    skirt(0, j + 1, 0, j);
  }
}

double heightmapHeightAt(const TerrainHeightmap& hm, double x, double y) {
  const int nr = static_cast<int>(hm.heights.rows()), nc = static_cast<int>(hm.heights.cols());
  const double u = (x - hm.origin.x()) / hm.resolution, v = (y - hm.origin.y()) / hm.resolution;
  if (nr < 2 || nc < 2 || u < 0 || v < 0 || u > nr - 1 || v > nc - 1) return std::numeric_limits<double>::quiet_NaN();
  const int i = std::min(static_cast<int>(u), nr - 2), j = std::min(static_cast<int>(v), nc - 2);
  const double fu = u - i, fv = v - j;
  const double h00 = hm.heights(i, j), h10 = hm.heights(i + 1, j), h11 = hm.heights(i + 1, j + 1),
               h01 = hm.heights(i, j + 1);
  // diagonal (i,j)-(i+1,j+1): the lower triangle has fu >= fv
  if (fu >= fv) return h00 + fu * (h10 - h00) + fv * (h11 - h10);
  return h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

double boxTopAt(const TerrainBox& box, double x, double y) {
  // Slab test of the vertical ray (x, y, +inf) -> (x, y, -inf) in the box frame.
  const Eigen::Isometry3d inv = box.pose().inverse();
  const Eigen::Vector3d o = inv * Eigen::Vector3d(x, y, 0.0);
  const Eigen::Vector3d d = inv.linear() * Eigen::Vector3d(0, 0, -1);
  double tmin = -std::numeric_limits<double>::infinity(), tmax = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double h = 0.5 * box.size[k];
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < -h || o[k] > h) return std::numeric_limits<double>::quiet_NaN();
    } else {
      double t0 = (-h - o[k]) / d[k], t1 = (h - o[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      tmin = std::max(tmin, t0);
      tmax = std::min(tmax, t1);
    }
  }
  if (tmin > tmax) return std::numeric_limits<double>::quiet_NaN();
  return -tmin;  // the ray goes down: z = -t, entry at tmin
}

}  // namespace detail

namespace {

struct Rng {
  std::mt19937 gen;
  explicit Rng(uint32_t seed) : gen(seed) {}
  /// Portable uniform in [a, b) (std::uniform_real_distribution differs between libraries).
  double uniform(double a, double b) { return a + (b - a) * (static_cast<double>(gen()) / 4294967296.0); }
};

struct Ctx {
  std::string source;
  std::string where;
  [[noreturn]] void fail(const std::string& what) const {
    throw TerrainError("terrain file '" + source + "': " + where + ": " + what);
  }
};

double num(const YAML::Node& n, const char* key, const Ctx& c) {
  if (!n[key]) c.fail(std::string("missing key '") + key + "'");
  try {
    const double v = n[key].as<double>();
    if (!std::isfinite(v)) c.fail(std::string("'") + key + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    c.fail(std::string("'") + key + "' is not a number");
  }
}
double num(const YAML::Node& n, const char* key, double def, const Ctx& c) { return n[key] ? num(n, key, c) : def; }
double positive(const YAML::Node& n, const char* key, double def, const Ctx& c) {
  const double v = num(n, key, def, c);
  if (!(v > 0)) c.fail(std::string("'") + key + "' must be > 0, got " + std::to_string(v));
  return v;
}

/// A scalar or a [min, max] pair.
std::pair<double, double> range(const YAML::Node& n, const char* key, std::pair<double, double> def, const Ctx& c,
                                bool require_positive = true) {
  std::pair<double, double> r = def;
  if (n[key]) {
    const YAML::Node v = n[key];
    try {
      if (v.IsSequence()) {
        if (v.size() != 2) c.fail(std::string("'") + key + "' must be a number or [min, max]");
        r = {v[0].as<double>(), v[1].as<double>()};
      } else {
        r = {v.as<double>(), v.as<double>()};
      }
    } catch (const YAML::Exception&) {
      c.fail(std::string("'") + key + "' must be a number or [min, max]");
    }
  }
  if (!std::isfinite(r.first) || !std::isfinite(r.second) || r.first > r.second)
    c.fail(std::string("'") + key + "' must satisfy min <= max");
  if (require_positive && r.first < 0) c.fail(std::string("'") + key + "' must be >= 0");
  return r;
}

Eigen::VectorXd vec(const YAML::Node& n, const char* key, int size, const Ctx& c) {
  if (!n[key]) c.fail(std::string("missing key '") + key + "'");
  const YAML::Node v = n[key];
  if (!v.IsSequence() || static_cast<int>(v.size()) != size)
    c.fail(std::string("'") + key + "' must be a list of " + std::to_string(size) + " numbers");
  Eigen::VectorXd out(size);
  try {
    for (int i = 0; i < size; ++i) out[i] = v[i].as<double>();
  } catch (const YAML::Exception&) {
    c.fail(std::string("'") + key + "' must be a list of numbers");
  }
  if (!out.allFinite()) c.fail(std::string("'") + key + "' is not finite");
  return out;
}

uint32_t seedOf(const YAML::Node& n, const Ctx& c) {
  if (!n["seed"]) return 1;
  try {
    return n["seed"].as<uint32_t>();
  } catch (const YAML::Exception&) {
    c.fail("'seed' must be a non-negative integer");
  }
}

TerrainBox makeBox(double x0, double x1, double y0, double y1, double z0, double z1, double yaw = 0.0) {
  TerrainBox b;
  b.size = Eigen::Vector3d(x1 - x0, y1 - y0, z1 - z0);
  b.position = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
  b.yaw = yaw;
  return b;
}

// Reads a binary (P5) or ASCII (P2) PGM image; returns values in [0, 1].
Eigen::MatrixXd readPgm(const std::string& path, const Ctx& c) {
  std::ifstream f(path, std::ios::binary);
  if (!f) c.fail("cannot open heightmap image '" + path + "'");
  std::string magic;
  f >> magic;
  auto next = [&]() {
    std::string tok;
    while (f >> tok) {
      if (tok[0] == '#') {
        std::string rest;
        std::getline(f, rest);
        continue;
      }
      return std::stoi(tok);
    }
    c.fail("truncated PGM '" + path + "'");
  };
  if (magic != "P5" && magic != "P2") c.fail("heightmap image '" + path + "' is not a PGM (P2/P5)");
  const int w = next(), h = next(), maxval = next();
  if (w < 2 || h < 2 || maxval <= 0 || maxval > 65535) c.fail("bad PGM header in '" + path + "'");
  // image rows run along -x? No: image row r = heightmap row i (along x), image column = j (along y).
  Eigen::MatrixXd m(h, w);
  if (magic == "P5") {
    f.get();
    for (int r = 0; r < h; ++r)
      for (int col = 0; col < w; ++col) {
        int v = f.get();
        if (maxval > 255) v = (v << 8) | f.get();
        if (!f) c.fail("truncated PGM data in '" + path + "'");
        m(r, col) = static_cast<double>(v) / maxval;
      }
  } else {
    for (int r = 0; r < h; ++r)
      for (int col = 0; col < w; ++col) m(r, col) = static_cast<double>(next()) / maxval;
  }
  return m;
}

void parsePrimitive(const YAML::Node& p, Terrain* t, const Ctx& c, const std::string& base_dir) {
  if (!p.IsMap() || !p["type"]) c.fail("each primitive needs a 'type'");
  const std::string type = p["type"].as<std::string>();
  const double gz = t->ground_z;
  const double yc = num(p, "y_center", 0.0, c);
  if (type == "box") {
    TerrainBox b;
    b.size = vec(p, "size", 3, c);
    if ((b.size.array() <= 0).any()) c.fail("box 'size' must be > 0");
    b.position = vec(p, "position", 3, c);
    b.yaw = num(p, "yaw", 0.0, c);
    b.pitch = num(p, "pitch", 0.0, c);
    t->boxes.push_back(b);
  } else if (type == "heightmap") {
    TerrainHeightmap hm;
    hm.resolution = positive(p, "resolution", 0.02, c);
    hm.origin = vec(p, "origin", 2, c);
    hm.base_z = num(p, "base_z", gz, c);
    if (p["heights"]) {
      const YAML::Node rows = p["heights"];
      if (!rows.IsSequence() || rows.size() < 2) c.fail("'heights' must be a list of >= 2 rows");
      const size_t nc = rows[0].size();
      if (nc < 2) c.fail("'heights' rows need >= 2 values");
      hm.heights.resize(rows.size(), nc);
      for (size_t i = 0; i < rows.size(); ++i) {
        if (!rows[i].IsSequence() || rows[i].size() != nc) c.fail("'heights' rows must all have the same length");
        for (size_t j = 0; j < nc; ++j) {
          try {
            hm.heights(i, j) = rows[i][j].as<double>();
          } catch (const YAML::Exception&) {
            c.fail("'heights' must contain numbers");
          }
        }
      }
    } else if (p["image"]) {
      std::string path = p["image"].as<std::string>();
      if (!path.empty() && path[0] != '/') path = base_dir + "/" + path;
      const double scale = num(p, "scale", 1.0, c), offset = num(p, "offset", 0.0, c);
      hm.heights = (readPgm(path, c).array() * scale + offset).matrix();
    } else {
      c.fail("heightmap needs 'heights' or 'image'");
    }
    if (!hm.heights.allFinite()) c.fail("heightmap heights must be finite");
    if (hm.base_z > hm.heights.minCoeff()) c.fail("heightmap 'base_z' must be <= the lowest height");
    t->heightmaps.push_back(hm);
  } else if (type == "strips") {
    // The paper's course: irregular strips across the walking direction (x).
    Rng rng(seedOf(p, c));
    const int count = static_cast<int>(num(p, "count", 6, c));
    if (count < 1 || count > 1000) c.fail("'count' must be in [1, 1000]");
    const auto width = range(p, "width", {0.2, 0.2}, c), height = range(p, "height", {0.12, 0.12}, c),
               gap = range(p, "gap", {0.3, 0.5}, c);
    const double length = positive(p, "length", 2.0, c), yaw_jitter = num(p, "yaw_jitter", 0.1, c);
    double x = num(p, "start_x", 0.6, c);
    for (int k = 0; k < count; ++k) {
      const double w = rng.uniform(width.first, width.second), h = rng.uniform(height.first, height.second);
      const double yaw = rng.uniform(-yaw_jitter, yaw_jitter);
      TerrainBox b = makeBox(-0.5 * w, 0.5 * w, -0.5 * length, 0.5 * length, gz, gz + h);
      // place so that the strip's nearest point on the centre line starts at x
      b.position.x() = x + 0.5 * w / std::cos(yaw);
      b.position.y() = yc;
      b.yaw = yaw;
      t->boxes.push_back(b);
      x += w / std::cos(yaw) + rng.uniform(gap.first, gap.second);
    }
  } else if (type == "stairs") {
    // `count` steps up (rise and run drawn per step when given as ranges), a landing, and with `descend`
    // the same steps mirrored down.
    Rng rng(seedOf(p, c));
    const int count = static_cast<int>(num(p, "count", 5, c));
    if (count < 1 || count > 1000) c.fail("'count' must be in [1, 1000]");
    const auto rise = range(p, "rise", {0.08, 0.08}, c), run = range(p, "run", {0.3, 0.3}, c);
    if (!(rise.first > 0)) c.fail("'rise' must be > 0");
    if (!(run.first > 0)) c.fail("'run' must be > 0");
    const double width = positive(p, "width", 2.0, c), x0 = num(p, "start_x", 0.6, c);
    const double top = positive(p, "top_length", 1.0, c);
    const bool down = p["descend"] ? p["descend"].as<bool>() : false;
    std::vector<double> edge(count + 1, x0), z(count + 1, gz);  // edge[k-1]: start of step k; z[k]: its top
    for (int k = 1; k <= count; ++k) {
      // a scalar run / rise: exact multiples (no round-off accumulated over the steps)
      edge[k] = run.first == run.second ? x0 + k * run.first : edge[k - 1] + rng.uniform(run.first, run.second);
      z[k] = rise.first == rise.second ? gz + k * rise.first : z[k - 1] + rng.uniform(rise.first, rise.second);
    }
    const double total_run = edge[count] - x0, end = edge[count] + top;
    for (int k = 1; k <= count; ++k) {
      const double xs = edge[k - 1];
      const double xe = !down ? end
                        : run.first == run.second ? end + (count - k + 1) * run.first
                                                  : end + total_run - (xs - x0);
      t->boxes.push_back(makeBox(xs, xe, yc - 0.5 * width, yc + 0.5 * width, gz, z[k]));
    }
  } else if (type == "stepping_stones") {
    Rng rng(seedOf(p, c));
    const Eigen::VectorXd xr = vec(p, "x_range", 2, c), yr = vec(p, "y_range", 2, c);
    const double pitch = positive(p, "spacing", 0.3, c), jitter = num(p, "jitter", 0.03, c);
    const auto size = range(p, "size", {0.15, 0.2}, c), height = range(p, "height", {0.1, 0.1}, c);
    const double yaw_jitter = num(p, "yaw_jitter", 0.2, c);
    if (p["gap"]) {
      // Gap layout: columns across x, each `size` deep, separated by a `gap`; in a column, stones `size` wide
      // separated by a `gap` (every size, gap and height drawn per element); no jitter or yaw, so every pit
      // between two neighbours is exactly a drawn gap. Rows are staggered per column.
      const auto gap = range(p, "gap", {0.08, 0.12}, c);
      if (!(size.first > 0)) c.fail("'size' must be > 0");
      for (double x = xr[0]; x < xr[1];) {
        const double depth = std::min(rng.uniform(size.first, size.second), xr[1] - x);
        for (double y = yr[0] - rng.uniform(0.0, size.second); y < yr[1];) {
          const double w = rng.uniform(size.first, size.second), h = rng.uniform(height.first, height.second);
          const double y0 = std::max(y, yr[0]), y1 = std::min(y + w, yr[1]);
          if (y1 - y0 > 1e-3) t->boxes.push_back(makeBox(x, x + depth, y0 + yc, y1 + yc, gz, gz + h));
          y += w + rng.uniform(gap.first, gap.second);
        }
        x += depth + rng.uniform(gap.first, gap.second);
      }
    } else {
      for (double x = xr[0] + 0.5 * pitch; x < xr[1]; x += pitch)
        for (double y = yr[0] + 0.5 * pitch; y < yr[1]; y += pitch) {
          const double s = rng.uniform(size.first, size.second), h = rng.uniform(height.first, height.second);
          TerrainBox b = makeBox(-0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s, gz, gz + h);
          b.position.x() = x + rng.uniform(-jitter, jitter);
          b.position.y() = y + yc + rng.uniform(-jitter, jitter);
          b.yaw = rng.uniform(-yaw_jitter, yaw_jitter);
          t->boxes.push_back(b);
        }
    }
    if (p["platform"]) {  // a flat start platform at the stones' mean height, e.g. [x0, x1]
      const Eigen::VectorXd pl = vec(p, "platform", 2, c);
      const double h = 0.5 * (height.first + height.second);
      t->boxes.push_back(makeBox(pl[0], pl[1], yr[0] + yc, yr[1] + yc, gz, gz + h));
    }
    if (p["exit_platform"]) {  // the same after the field, e.g. [x0, x1]
      const Eigen::VectorXd pl = vec(p, "exit_platform", 2, c);
      const double h = 0.5 * (height.first + height.second);
      t->boxes.push_back(makeBox(pl[0], pl[1], yr[0] + yc, yr[1] + yc, gz, gz + h));
    }
  } else if (type == "random_blocks") {
    Rng rng(seedOf(p, c));
    const Eigen::VectorXd xr = vec(p, "x_range", 2, c), yr = vec(p, "y_range", 2, c);
    const auto size = range(p, "size", {0.1, 0.3}, c), height = range(p, "height", {0.02, 0.08}, c);
    const double density = num(p, "density", 4.0, c);
    if (density < 0 || density > 1000) c.fail("'density' must be in [0, 1000] blocks per m^2");
    const int n = static_cast<int>(std::round(density * (xr[1] - xr[0]) * (yr[1] - yr[0])));
    for (int k = 0; k < n; ++k) {
      const double sx = rng.uniform(size.first, size.second), sy = rng.uniform(size.first, size.second);
      const double h = rng.uniform(height.first, height.second);
      TerrainBox b = makeBox(-0.5 * sx, 0.5 * sx, -0.5 * sy, 0.5 * sy, gz, gz + h);
      b.position.x() = rng.uniform(xr[0], xr[1]);
      b.position.y() = yc + rng.uniform(yr[0], yr[1]);
      b.yaw = rng.uniform(-M_PI, M_PI);
      t->boxes.push_back(b);
    }
  } else if (type == "slope") {
    const double angle = num(p, "angle_deg", 10.0, c) * M_PI / 180.0;
    if (std::abs(angle) >= 0.5 * M_PI - 1e-3) c.fail("'angle_deg' must be in (-90, 90)");
    const double x0 = num(p, "start_x", 0.6, c), length = positive(p, "length", 1.0, c),
                 width = positive(p, "width", 2.0, c), thick = positive(p, "thickness", 0.05, c),
                 plateau = num(p, "plateau", 0.0, c);
    const double ls = length / std::cos(angle);
    const Eigen::Vector3d u(std::cos(angle), 0, std::sin(angle)), w(-std::sin(angle), 0, std::cos(angle));
    TerrainBox b;
    b.size = Eigen::Vector3d(ls, width, thick);
    b.position = Eigen::Vector3d(x0, yc, gz) + 0.5 * ls * u - 0.5 * thick * w;
    b.pitch = -angle;
    t->boxes.push_back(b);
    const double top = gz + length * std::tan(angle);
    if (plateau > 0 && top > gz)
      t->boxes.push_back(makeBox(x0 + length, x0 + length + plateau, yc - 0.5 * width, yc + 0.5 * width, gz, top));
    if (p["descend"] && p["descend"].as<bool>()) {
      // the same ramp down after the plateau: from (x0 + length + plateau, top) to the ground
      const Eigen::Vector3d ud(std::cos(angle), 0, -std::sin(angle)), wd(std::sin(angle), 0, std::cos(angle));
      TerrainBox d;
      d.size = b.size;
      d.position = Eigen::Vector3d(x0 + length + std::max(plateau, 0.0), yc, top) + 0.5 * ls * ud - 0.5 * thick * wd;
      d.pitch = angle;
      t->boxes.push_back(d);
    }
  } else {
    c.fail("unknown primitive type '" + type +
           "' (box, heightmap, strips, stairs, stepping_stones, random_blocks, slope)");
  }
}

}  // namespace

Terrain parseTerrainYaml(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  Ctx c{source_name, "top level"};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    c.fail(std::string("YAML syntax error: ") + e.what());
  }
  if (!root.IsMap()) c.fail("the file must be a YAML map with a 'primitives' list");
  Terrain t;
  t.source = source_name;
  try {
    t.name = root["name"] ? root["name"].as<std::string>() : source_name;
    if (root["ground"]) {
      const YAML::Node g = root["ground"];
      if (g.IsScalar()) {
        t.ground_plane = g.as<bool>();
      } else {
        t.ground_plane = g["enabled"] ? g["enabled"].as<bool>() : true;
        t.ground_z = num(g, "z", 0.0, c);
      }
    }
    if (root["friction"]) {
      t.friction = num(root, "friction", c);
      if (!(t.friction > 0 && t.friction <= 10)) c.fail("'friction' must be in (0, 10]");
    }
    const YAML::Node prims = root["primitives"];
    if (prims && !prims.IsSequence()) c.fail("'primitives' must be a list");
    if (prims) {
      for (size_t i = 0; i < prims.size(); ++i) {
        Ctx pc{source_name, "primitive " + std::to_string(i)};
        parsePrimitive(prims[i], &t, pc, base_dir);
      }
    }
  } catch (const YAML::Exception& e) {
    c.fail(std::string("bad value: ") + e.what());
  }
  if (!t.ground_plane && t.boxes.empty() && t.heightmaps.empty()) c.fail("the terrain is empty (no ground, no primitives)");
  return t;
}

Terrain loadTerrainFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw TerrainError("terrain file '" + path + "': cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return parseTerrainYaml(ss.str(), path, dir);
}

Terrain flatTerrain(double z) {
  Terrain t;
  t.name = "flat";
  t.ground_z = z;
  return t;
}

double terrainHeightAt(const Terrain& terrain, double x, double y) {
  double h = terrain.ground_plane ? terrain.ground_z : -std::numeric_limits<double>::infinity();
  for (const auto& b : terrain.boxes) {
    const double r = 0.5 * b.size.norm();
    if (std::abs(x - b.position.x()) > r || std::abs(y - b.position.y()) > r) continue;
    const double z = detail::boxTopAt(b, x, y);
    if (std::isfinite(z)) h = std::max(h, z);
  }
  for (const auto& hm : terrain.heightmaps) {
    const double z = detail::heightmapHeightAt(hm, x, y);
    if (std::isfinite(z)) h = std::max(h, z);
  }
  return std::isfinite(h) ? h : std::numeric_limits<double>::quiet_NaN();
}

hexapod_description::GridLayer exportHeightGrid(const Terrain& terrain, double resolution, double x_min, double x_max,
                                                double y_min, double y_max) {
  if (!(resolution > 0) || !(x_max > x_min) || !(y_max > y_min))
    throw TerrainError("exportHeightGrid: need resolution > 0 and a non-empty range");
  hexapod_description::GridGeometry geometry;
  geometry.resolution = resolution;
  geometry.origin = Eigen::Vector2d(x_min, y_min);
  geometry.rows = static_cast<int>(std::ceil((x_max - x_min) / resolution - 1e-9));
  geometry.cols = static_cast<int>(std::ceil((y_max - y_min) / resolution - 1e-9));
  hexapod_description::GridLayer g(geometry, 0.0f);
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) {
      const Eigen::Vector2d p = geometry.cellCenter(i, j);
      g.at(i, j) = static_cast<float>(terrainHeightAt(terrain, p.x(), p.y()));
    }
  return g;
}

}  // namespace hexapod_sim
