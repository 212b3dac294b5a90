// Foothold preplanning (paper Eq. 3), the SLIP-inspired heuristic of MIT Cheetah 3.
#pragma once

#include "hexapod_control/types.h"

#include <Eigen/Dense>

namespace hexapod_control {

/// p_pre,i = p_b + R {B}p_nom,i + T_st/2 v_i + (T_sw - t_sw,i) v_d,i.
///
/// Interpretation (docs/control.md): {B}p_hip,i of Eq. 3 is the leg's *nominal foot position* in the
/// body frame (hip + nominal reach along the mounting direction), since a sprawled hexapod leg does not
/// stand under its hip; v_i and v_d,i are the current and desired velocities of that point, so that a yaw
/// rate moves the footholds along the turning circle. The height comes from the terrain height function
/// when it knows the point, else from the stance plane.
class FootholdPreplanner {
 public:
  struct Config {
    double max_step = 0.20;  ///< clamp of |p_pre - (p_b + R p_nom)| horizontally [m]
    void validate() const;
  };
  explicit FootholdPreplanner(const Config& config);

  /// Horizontal part of Eq. 3 (the returned z is the nominal point's z; see withHeight()).
  /// @param p_b body position [m]; @param R body attitude; @param p_nom nominal foot position in BCS [m]
  /// @param v, w current body linear [m/s] / angular [rad/s] velocity (world)
  /// @param v_d, w_d desired ones (world); @param t_st, t_sw, t_sw_i durations / time in swing [s]
  Eigen::Vector3d preplan(const Eigen::Vector3d& p_b, const Eigen::Matrix3d& R, const Eigen::Vector3d& p_nom,
                          const Eigen::Vector3d& v, const Eigen::Vector3d& w, const Eigen::Vector3d& v_d,
                          const Eigen::Vector3d& w_d, double t_st, double t_sw, double t_sw_i) const;

  /// Sets p.z to the terrain height + foot_radius, from `height` when it is set and finite at (x, y),
  /// else from the stance plane z = plane[0] + plane[1] x + plane[2] y (already the foot-centre height).
  static Eigen::Vector3d withHeight(Eigen::Vector3d p, const HeightFunction& height, double foot_radius,
                                    const Eigen::Vector3d& plane);

  /// Least-squares plane z = a + b x + c y through the points (a = mean z when fewer than 3 points or
  /// degenerate).
  static Eigen::Vector3d fitPlane(const std::vector<Eigen::Vector3d>& points);

 private:
  Config config_;
};

}  // namespace hexapod_control
