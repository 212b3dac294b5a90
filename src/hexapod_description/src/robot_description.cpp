#include "hexapod_description/robot_description.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace hexapod_description {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << p.position.x, p.position.y, p.position.z;
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return t;
}

Eigen::Matrix3d toInertia(const urdf::Inertial& in) {
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return i;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw DescriptionError(file + ": " + what);
}

std::vector<int> readGroup(const YAML::Node& n, const std::string& file, const char* key, int num_legs) {
  if (!n || !n.IsSequence()) fail(file, std::string("tripod_groups.") + key + " must be a list of leg indices");
  std::vector<int> g;
  for (const auto& e : n) {
    int i = e.as<int>();
    if (i < 0 || i >= num_legs)
      fail(file, std::string("tripod_groups.") + key + " has leg index " + std::to_string(i) + ", allowed [0, " +
                     std::to_string(num_legs - 1) + "]");
    g.push_back(i);
  }
  return g;
}

}  // namespace

std::vector<std::string> RobotDescription::jointNames() const {
  std::vector<std::string> names;
  names.reserve(numJoints());
  for (const auto& leg : legs)
    for (const auto& j : leg.joints) names.push_back(j.name);
  return names;
}

RobotDescription loadRobotDescription(const std::string& urdf_path, const std::string& robot_yaml_path) {
  std::ifstream in(urdf_path);
  if (!in) throw DescriptionError(urdf_path + ": cannot open the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  RobotDescription d = loadRobotDescriptionFromString(ss.str(), robot_yaml_path, urdf_path);
  d.urdf_path = urdf_path;
  return d;
}

RobotDescription loadRobotDescriptionFromString(const std::string& urdf_xml, const std::string& yaml_path,
                                                const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) fail(source_name, "not a valid URDF (urdfdom could not parse it)");

  YAML::Node cfg;
  try {
    cfg = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    fail(yaml_path, std::string("cannot read robot semantics: ") + e.what());
  }
  RobotDescription d;
  d.model = model;
  d.urdf_path = source_name;
  try {
    d.base_link = cfg["base_link"].as<std::string>();
    d.camera_optical_frame = cfg["camera_optical_frame"] ? cfg["camera_optical_frame"].as<std::string>() : "";
    auto leg_names = cfg["legs"].as<std::vector<std::string>>();
    auto suffixes = cfg["joint_suffixes"].as<std::vector<std::string>>();
    auto hip_suffix = cfg["hip_frame_suffix"].as<std::string>();
    auto foot_suffix = cfg["foot_link_suffix"].as<std::string>();
    if (suffixes.size() != 3) fail(yaml_path, "joint_suffixes must name exactly 3 joints per leg");
    if (leg_names.empty()) fail(yaml_path, "legs is empty");
    if (!model->getLink(d.base_link)) fail(source_name, "has no link '" + d.base_link + "' (base_link in " + yaml_path + ")");

    for (size_t li = 0; li < leg_names.size(); ++li) {
      Leg leg;
      leg.index = static_cast<int>(li);
      leg.name = leg_names[li];
      leg.hip_frame = leg.name + hip_suffix;
      leg.foot_link = leg.name + foot_suffix;
      // base_link -> hip frame through fixed joints
      auto hip_link = model->getLink(leg.hip_frame);
      if (!hip_link) fail(source_name, "has no hip frame link '" + leg.hip_frame + "' for leg " + leg.name);
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      for (auto l = hip_link; l && l->name != d.base_link; l = l->getParent()) {
        if (!l->parent_joint) fail(source_name, "link '" + leg.hip_frame + "' is not below '" + d.base_link + "'");
        if (l->parent_joint->type != urdf::Joint::FIXED)
          fail(source_name, "the hip frame '" + leg.hip_frame + "' must be fixed to the base");
        t = toIsometry(l->parent_joint->parent_to_joint_origin_transform) * t;
      }
      leg.base_to_hip = t;
      leg.hip_position = t.translation();
      std::string parent = leg.hip_frame;
      for (int k = 0; k < 3; ++k) {
        const std::string jn = leg.name + "_" + suffixes[k];
        auto j = model->getJoint(jn);
        if (!j) fail(source_name, "has no joint '" + jn + "' (leg " + leg.name + ", expected from " + yaml_path + ")");
        if (j->type != urdf::Joint::REVOLUTE) fail(source_name, "joint '" + jn + "' must be revolute");
        if (j->parent_link_name != parent)
          fail(source_name, "joint '" + jn + "' has parent '" + j->parent_link_name + "', expected '" + parent + "'");
        if (!j->limits) fail(source_name, "joint '" + jn + "' has no <limit>");
        LegJoint& lj = leg.joints[k];
        lj.name = jn;
        lj.origin = toIsometry(j->parent_to_joint_origin_transform);
        lj.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
        lj.lower = j->limits->lower;
        lj.upper = j->limits->upper;
        lj.effort = j->limits->effort;
        lj.velocity = j->limits->velocity;
        if (!(lj.lower < lj.upper)) fail(source_name, "joint '" + jn + "' has lower limit >= upper limit");
        if (!(lj.effort > 0)) fail(source_name, "joint '" + jn + "' has no positive effort limit");
        parent = j->child_link_name;
      }
      auto foot = model->getLink(leg.foot_link);
      if (!foot) fail(source_name, "has no foot link '" + leg.foot_link + "'");
      if (!foot->parent_joint || foot->parent_joint->type != urdf::Joint::FIXED || foot->parent_joint->parent_link_name != parent)
        fail(source_name, "foot '" + leg.foot_link + "' must be fixed to '" + parent + "'");
      leg.shank_to_foot = toIsometry(foot->parent_joint->parent_to_joint_origin_transform);
      if (foot->collision && foot->collision->geometry && foot->collision->geometry->type == urdf::Geometry::SPHERE)
        leg.foot_radius = std::static_pointer_cast<urdf::Sphere>(foot->collision->geometry)->radius;
      else
        fail(source_name, "foot '" + leg.foot_link + "' needs a sphere collision geometry");
      // leg mass: every link below the hip frame
      std::function<void(const urdf::LinkConstSharedPtr&)> add = [&](const urdf::LinkConstSharedPtr& l) {
        if (l->inertial) leg.mass += l->inertial->mass;
        for (const auto& c : l->child_links) add(c);
      };
      add(hip_link);
      d.legs.push_back(leg);
    }
    const int n = static_cast<int>(d.legs.size());
    d.tripod_groups[0] = readGroup(cfg["tripod_groups"]["A"], yaml_path, "A", n);
    d.tripod_groups[1] = readGroup(cfg["tripod_groups"]["B"], yaml_path, "B", n);
  } catch (const YAML::Exception& e) {
    fail(yaml_path, std::string("malformed robot semantics: ") + e.what());
  }

  // Masses: everything, and the base with the links rigidly attached to it (camera).
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (const auto& l : links)
    if (l->inertial) d.total_mass += l->inertial->mass;
  // The base body: base_link and every link fixed to it, directly or through other fixed joints (the body's
  // inertia link, the camera; KDL forbids an inertia on the root link itself). Parallel-axis sum at the
  // merged COM, in base_link axes -- the rigid body the simulator builds from the same links.
  struct Part {
    double mass;
    Eigen::Vector3d com;
    Eigen::Matrix3d inertia;  // at the part's COM, base_link axes
  };
  std::vector<Part> parts;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> collect =
      [&](const urdf::LinkConstSharedPtr& l, const Eigen::Isometry3d& base_to_link) {
        if (l->inertial) {
          const Eigen::Isometry3d c = base_to_link * toIsometry(l->inertial->origin);
          parts.push_back({l->inertial->mass, c.translation(), c.linear() * toInertia(*l->inertial) * c.linear().transpose()});
        }
        for (const auto& child : l->child_links)
          if (child->parent_joint && child->parent_joint->type == urdf::Joint::FIXED)
            collect(child, base_to_link * toIsometry(child->parent_joint->parent_to_joint_origin_transform));
      };
  collect(model->getLink(d.base_link), Eigen::Isometry3d::Identity());
  for (const auto& p : parts) {
    d.base_mass += p.mass;
    d.base_com += p.mass * p.com;
  }
  if (!(d.base_mass > 0)) fail(source_name, "base_link and the links fixed to it have no mass");
  d.base_com /= d.base_mass;
  for (const auto& p : parts) {
    const Eigen::Vector3d r = p.com - d.base_com;
    d.base_inertia += p.inertia + p.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return d;
}

Eigen::VectorXd stanceJointPositions(const RobotDescription& robot, double reach, double depth) {
  Eigen::VectorXd q(robot.numJoints());
  for (const auto& leg : robot.legs) {
    const double l0 = leg.joints[1].origin.translation().x();  // hip yaw -> thigh pitch
    const double l1 = leg.joints[2].origin.translation().x();  // thigh pitch -> shank pitch
    const double l2 = leg.shank_to_foot.translation().x();     // shank pitch -> foot centre
    const double s = -leg.joints[1].axis.y();                  // +1 when the pitch axis is -y (positive lifts)
    const double a = reach - l0, b = -depth;
    const double c2 = (a * a + b * b - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (!(std::abs(c2) <= 1.0))
      throw DescriptionError("stance reach = " + std::to_string(reach) + " m, depth = " + std::to_string(depth) +
                             " m is out of reach of leg " + leg.name);
    const double t2 = -std::acos(c2);  // knee up
    const double t1 = std::atan2(b, a) - std::atan2(l2 * std::sin(t2), l1 + l2 * std::cos(t2));
    q[3 * leg.index] = 0.0;
    q[3 * leg.index + 1] = s * t1;
    q[3 * leg.index + 2] = s * t2;
  }
  return q;
}

}  // namespace hexapod_description
