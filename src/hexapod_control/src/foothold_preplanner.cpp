#include "hexapod_control/foothold_preplanner.h"

#include <hexapod_description/validation.h>

#include <algorithm>
#include <cmath>

namespace hexapod_control {

void FootholdPreplanner::Config::validate() const {
  hexapod_description::validation::requireRangeOpenLow("controller.max_step", max_step, 0.0, 1.0, "m");
}

FootholdPreplanner::FootholdPreplanner(const Config& config) : config_(config) { config_.validate(); }

Eigen::Vector3d FootholdPreplanner::preplan(const Eigen::Vector3d& p_b, const Eigen::Matrix3d& R,
                                            const Eigen::Vector3d& p_nom, const Eigen::Vector3d& v,
                                            const Eigen::Vector3d& w, const Eigen::Vector3d& v_d,
                                            const Eigen::Vector3d& w_d, double t_st, double t_sw,
                                            double t_sw_i) const {
  const Eigen::Vector3d r = R * p_nom;
  const Eigen::Vector3d vi = v + w.cross(r);
  const Eigen::Vector3d vdi = v_d + w_d.cross(r);
  Eigen::Vector3d shift = 0.5 * t_st * vi + std::max(0.0, t_sw - t_sw_i) * vdi;
  shift.z() = 0.0;
  const double n = shift.norm();
  if (n > config_.max_step) shift *= config_.max_step / n;
  return p_b + r + shift;
}

Eigen::Vector3d FootholdPreplanner::withHeight(Eigen::Vector3d p, const HeightFunction& height, double foot_radius,
                                               const Eigen::Vector3d& plane) {
  double h = std::numeric_limits<double>::quiet_NaN();
  if (height) h = height(p.x(), p.y());
  p.z() = std::isfinite(h) ? h + foot_radius : plane[0] + plane[1] * p.x() + plane[2] * p.y();
  return p;
}

Eigen::Vector3d FootholdPreplanner::fitPlane(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d plane = Eigen::Vector3d::Zero();
  if (points.empty()) return plane;
  double mean = 0;
  for (const auto& p : points) mean += p.z();
  mean /= static_cast<double>(points.size());
  plane[0] = mean;
  if (points.size() < 3) return plane;
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    a.row(k) << 1.0, points[k].x(), points[k].y();
    b[k] = points[k].z();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (svd.singularValues()[2] < 1e-3 * svd.singularValues()[0]) return plane;
  return svd.solve(b);
}

}  // namespace hexapod_control
