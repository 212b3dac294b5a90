// ROS-free access to the robot's geometry: the URDF (urdfdom) plus the semantics of config/robot.yaml.
// The simulator, the controller and the tests all read the robot through this one loader, so the URDF
// stays the single source of lengths, masses and limits.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace hexapod_description {

/// Thrown for a missing or malformed URDF or robot.yaml; the message names the file and the problem.
class DescriptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One revolute joint of a leg, in its parent's frame.
struct LegJoint {
  std::string name;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent link frame -> joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();            ///< rotation axis in the joint frame (unit)
  double lower = 0.0;      ///< [rad]
  double upper = 0.0;      ///< [rad]
  double effort = 0.0;     ///< [N m]
  double velocity = 0.0;   ///< [rad/s]
};

/// A 3-DOF leg: hip yaw, thigh pitch, shank pitch, then a fixed offset to the foot centre.
struct Leg {
  int index = 0;                 ///< paper numbering 0..5
  std::string name;              ///< e.g. "rf"
  std::string hip_frame;         ///< the LCS link (parallel to base_link, origin at the hip)
  std::string foot_link;
  Eigen::Vector3d hip_position = Eigen::Vector3d::Zero();    ///< {B}p_hip,i [m] (Eq. 3)
  Eigen::Isometry3d base_to_hip = Eigen::Isometry3d::Identity();  ///< base_link -> hip frame
  std::array<LegJoint, 3> joints;                            ///< in serial order
  Eigen::Isometry3d shank_to_foot = Eigen::Isometry3d::Identity();  ///< last joint's child -> foot centre
  double foot_radius = 0.0;      ///< [m] sphere foot
  double mass = 0.0;             ///< [kg] all links of the leg
};

struct RobotDescription {
  std::string urdf_path;
  std::string base_link;
  std::string camera_optical_frame;
  std::vector<Leg> legs;                       ///< in leg-index order
  std::array<std::vector<int>, 2> tripod_groups;  ///< [0] = group A, [1] = group B
  double total_mass = 0.0;                     ///< [kg] all links with inertia
  double base_mass = 0.0;                      ///< [kg] base_link + the links fixed to it (body inertia, camera)
  Eigen::Matrix3d base_inertia = Eigen::Matrix3d::Zero();  ///< that rigid body's inertia at its COM, base_link axes
  Eigen::Vector3d base_com = Eigen::Vector3d::Zero();      ///< that rigid body's COM in base_link [m]
  std::shared_ptr<const urdf::ModelInterface> model;       ///< the parsed URDF, for whoever needs more

  int numLegs() const { return static_cast<int>(legs.size()); }
  int numJoints() const { return 3 * numLegs(); }
  /// Joint names in leg order (leg 0 hip, thigh, shank, leg 1 ...), the order of every joint vector.
  std::vector<std::string> jointNames() const;
};

/// Joint angles of the nominal stance, in the order of jointNames(): for each leg hip yaw 0, and the foot
/// centre `reach` [m] from the hip yaw axis along the leg's mounting direction and `depth` [m] below the
/// hip, knee up (planar two-link IK in the leg's vertical plane). The one stance IK of the stack: the
/// simulator's spawn pose, the stance publisher and the tests all use it. Throws DescriptionError naming
/// the leg when the stance is out of reach.
Eigen::VectorXd stanceJointPositions(const RobotDescription& robot, double reach, double depth);

/// Loads the URDF at `urdf_path` and the semantics at `robot_yaml_path`; throws DescriptionError.
RobotDescription loadRobotDescription(const std::string& urdf_path, const std::string& robot_yaml_path);
/// Same, with the URDF given as an XML string (e.g. the robot_description parameter).
RobotDescription loadRobotDescriptionFromString(const std::string& urdf_xml, const std::string& robot_yaml_path,
                                                const std::string& source_name = "<robot_description>");

}  // namespace hexapod_description
