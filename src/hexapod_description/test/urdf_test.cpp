// Checks the committed URDF against what a physically valid LittleStrong-like hexapod must be.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <urdf_model/model.h>

#include "hexapod_description/robot_description.h"

using hexapod_description::DescriptionError;
using hexapod_description::loadRobotDescription;
using hexapod_description::loadRobotDescriptionFromString;
using hexapod_description::RobotDescription;

namespace {
const std::string kDir = HEXAPOD_DESCRIPTION_DIR;
const std::string kUrdf = kDir + "/urdf/hexapod.urdf";
const std::string kYaml = kDir + "/config/robot.yaml";

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Forward kinematics at q = 0 through the description's own transforms.
Eigen::Vector3d footAtZero(const hexapod_description::Leg& leg) {
  Eigen::Isometry3d t = leg.base_to_hip;
  for (const auto& j : leg.joints) t = t * j.origin;
  return (t * leg.shank_to_foot).translation();
}
}  // namespace

TEST(Urdf, CommittedFileIsWhatTheGeneratorWrites) {
  const std::string cmd = std::string(PYTHON3) + " " + kDir + "/scripts/generate_urdf.py";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, n);
  EXPECT_EQ(out, readFile(kUrdf)) << "urdf/hexapod.urdf is stale: run scripts/generate_urdf.py > urdf/hexapod.urdf";
}

TEST(Urdf, KinematicTree) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  ASSERT_EQ(d.numLegs(), 6);
  EXPECT_EQ(d.model->getRoot()->name, "base_link");
  const std::vector<std::string> names = {"rf", "rm", "rr", "lr", "lm", "lf"};
  std::set<std::string> joints;
  for (int i = 0; i < 6; ++i) {
    const auto& leg = d.legs[i];
    EXPECT_EQ(leg.name, names[i]);
    for (const auto& j : leg.joints) joints.insert(j.name);
    // hip yaw about z, thigh and shank pitch about the leg's horizontal axis
    EXPECT_NEAR(std::abs(leg.joints[0].axis.z()), 1.0, 1e-12);
    EXPECT_NEAR(leg.joints[1].axis.z(), 0.0, 1e-12);
    EXPECT_NEAR(leg.joints[2].axis.z(), 0.0, 1e-12);
    EXPECT_GT(leg.foot_radius, 0.0);
  }
  EXPECT_EQ(joints.size(), 18u);
  EXPECT_EQ(d.jointNames().size(), 18u);
  // Every movable joint in the URDF is a leg joint.
  int movable = 0;
  for (const auto& kv : d.model->joints_)
    if (kv.second->type != urdf::Joint::FIXED) {
      ++movable;
      EXPECT_TRUE(joints.count(kv.first)) << kv.first;
    }
  EXPECT_EQ(movable, 18);
  // Camera and its REP-103 optical frame.
  ASSERT_TRUE(d.model->getLink("camera_link"));
  auto optical = d.model->getLink("camera_depth_optical_frame");
  ASSERT_TRUE(optical);
  EXPECT_EQ(optical->getParent()->name, "camera_link");
  double r, p, y;
  optical->parent_joint->parent_to_joint_origin_transform.rotation.getRPY(r, p, y);
  EXPECT_NEAR(r, -M_PI / 2, 1e-9);
  EXPECT_NEAR(y, -M_PI / 2, 1e-9);
  // The camera is pitched down so that its axis meets the ground ahead of the robot.
  d.model->getLink("camera_link")->parent_joint->parent_to_joint_origin_transform.rotation.getRPY(r, p, y);
  EXPECT_GT(p, 0.5);
  EXPECT_LT(p, 1.2);
}

TEST(Urdf, SymmetryAndTripods) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  // Mirror pairs: rf<->lf (0,5), rm<->lm (1,4), rr<->lr (2,3).
  const int mirror[6] = {5, 4, 3, 2, 1, 0};
  for (int i = 0; i < 6; ++i) {
    Eigen::Vector3d a = d.legs[i].hip_position, b = d.legs[mirror[i]].hip_position;
    EXPECT_NEAR(a.x(), b.x(), 1e-12);
    EXPECT_NEAR(a.y(), -b.y(), 1e-12);
    Eigen::Vector3d fa = footAtZero(d.legs[i]), fb = footAtZero(d.legs[mirror[i]]);
    EXPECT_NEAR(fa.x(), fb.x(), 1e-9);
    EXPECT_NEAR(fa.y(), -fb.y(), 1e-9);
  }
  // Middle legs are mounted farther from the sagittal plane (paper 2.1).
  EXPECT_GT(std::abs(d.legs[1].hip_position.y()), std::abs(d.legs[0].hip_position.y()));
  EXPECT_GT(std::abs(d.legs[4].hip_position.y()), std::abs(d.legs[5].hip_position.y()));
  // Each tripod has a front and a rear leg on one side and the middle leg of the other.
  EXPECT_EQ(d.tripod_groups[0], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(d.tripod_groups[1], (std::vector<int>{1, 3, 5}));
  for (const auto& g : d.tripod_groups) {
    double ysum_front_rear = 0;
    int sides = 0;
    for (int i : g) {
      if (std::abs(d.legs[i].hip_position.x()) > 1e-9) ysum_front_rear += d.legs[i].hip_position.y();
      else sides = d.legs[i].hip_position.y() > 0 ? 1 : -1;
    }
    EXPECT_NE(sides, 0);
    EXPECT_LT(ysum_front_rear * sides, 0.0) << "front and rear legs must be opposite the middle one";
  }
}

TEST(Urdf, JointLimits) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  for (const auto& leg : d.legs)
    for (const auto& j : leg.joints) {
      EXPECT_LT(j.lower, j.upper) << j.name;
      EXPECT_GT(j.effort, 0.0) << j.name;
      EXPECT_GT(j.velocity, 0.0) << j.name;
      EXPECT_LE(j.upper - j.lower, 2 * M_PI) << j.name;
      // a standing torque budget: 1/3 of the weight on a 0.3 m lever must be within the limit
      EXPECT_GE(j.effort, d.total_mass * 9.81 / 3 * 0.3 * 0.5) << j.name;
    }
}

TEST(Urdf, InertiasArePhysical) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  std::vector<urdf::LinkSharedPtr> links;
  d.model->getLinks(links);
  int with_inertia = 0;
  for (const auto& l : links) {
    if (!l->inertial) {
      EXPECT_TRUE(l->name.find("_hip_frame") != std::string::npos || l->name == "camera_depth_optical_frame" ||
                  l->name == "base_link")
          << l->name << " has no inertia but is not a pure frame (or the root)";
      continue;
    }
    ++with_inertia;
    const auto& in = *l->inertial;
    EXPECT_GT(in.mass, 0.0) << l->name;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Vector3d ev = es.eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0.0) << l->name << " inertia not positive definite";
    // triangle inequality on the principal moments
    EXPECT_GE(ev(0) + ev(1), ev(2) * (1 - 1e-9)) << l->name;
    EXPECT_GE(ev(0) + ev(2), ev(1) * (1 - 1e-9)) << l->name;
    EXPECT_GE(ev(1) + ev(2), ev(0) * (1 - 1e-9)) << l->name;
    if (l->name != "base_inertia") {  // the body's mass; its geometry is on base_link
      EXPECT_TRUE(l->collision && l->collision->geometry) << l->name << " has no collision geometry";
    }
  }
  EXPECT_EQ(with_inertia, 1 + 6 * 4 + 1);
  EXPECT_GE(d.total_mass, 15.0);
  EXPECT_LE(d.total_mass, 25.0);
}

// KDL (robot_state_publisher) ignores an inertia on the root link and warns: the body's mass sits on the fixed
// child base_inertia, and the loader's base body merges every link fixed to base_link, as the simulator does.
TEST(Urdf, RootHasNoInertiaAndTheBaseBodyMergesFixedLinks) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  ASSERT_EQ(d.model->getRoot()->name, "base_link");
  EXPECT_FALSE(d.model->getRoot()->inertial);
  double legs = 0;
  for (const auto& leg : d.legs) legs += leg.mass;
  EXPECT_NEAR(d.base_mass, d.total_mass - legs, 1e-12);  // everything that is not a leg
  // by hand from the two massive fixed links: the body (at base_link's origin) and the camera
  const auto body = d.model->getLink("base_inertia"), cam = d.model->getLink("camera_link");
  ASSERT_TRUE(body && body->inertial && cam && cam->inertial);
  const auto& o = cam->parent_joint->parent_to_joint_origin_transform.position;
  const double mb = body->inertial->mass, mc = cam->inertial->mass;
  EXPECT_NEAR(d.base_mass, mb + mc, 1e-12);
  const Eigen::Vector3d com = mc * Eigen::Vector3d(o.x, o.y, o.z) / (mb + mc);  // both link COMs at their origins
  EXPECT_LT((d.base_com - com).norm(), 1e-12);
  // parallel axis about the merged COM: the body's own moment plus m r^2 terms; the camera's own (rotated)
  // moment is bounded by its largest principal value
  const Eigen::Vector3d rb = -com, rc = Eigen::Vector3d(o.x, o.y, o.z) - com;
  const double izz = body->inertial->izz + mb * rb.head<2>().squaredNorm() + mc * rc.head<2>().squaredNorm();
  const double cam_max = std::max({cam->inertial->ixx, cam->inertial->iyy, cam->inertial->izz});
  EXPECT_GE(d.base_inertia(2, 2), izz);
  EXPECT_LE(d.base_inertia(2, 2), izz + cam_max + 1e-12);
  EXPECT_LT((d.base_inertia - d.base_inertia.transpose()).norm(), 1e-12);
}

TEST(Urdf, OverallSizeIsLittleStrongLike) {
  RobotDescription d = loadRobotDescription(kUrdf, kYaml);
  // Legs fully stretched sideways overshoot the standing width; a standing posture (thigh level, shank
  // vertical) gives the paper's ~0.6 m x 0.4 m footprint order of magnitude.
  double max_leg = 0;
  for (const auto& leg : d.legs) max_leg = std::max(max_leg, footAtZero(leg).head<2>().norm());
  EXPECT_GT(max_leg, 0.4);
  EXPECT_LT(max_leg, 0.8);
}

TEST(Urdf, BadInputNamesTheFileAndTheProblem) {
  try {
    loadRobotDescription("/nonexistent/hexapod.urdf", kYaml);
    FAIL() << "expected DescriptionError";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hexapod.urdf"), std::string::npos) << e.what();
  }
  try {
    loadRobotDescriptionFromString("<robot name='x'><link name='a'/", kYaml, "broken.urdf");
    FAIL() << "expected DescriptionError";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
  }
  // A URDF without the expected joints.
  std::string urdf = readFile(kUrdf);
  const std::string from = "name=\"lm_thigh_joint\"", to = "name=\"lm_thigh_joint_renamed\"";
  urdf.replace(urdf.find(from), from.size(), to);
  try {
    loadRobotDescriptionFromString(urdf, kYaml, "renamed.urdf");
    FAIL() << "expected DescriptionError";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("lm_thigh_joint"), std::string::npos) << e.what();
  }
  try {
    loadRobotDescription(kUrdf, "/nonexistent/robot.yaml");
    FAIL() << "expected DescriptionError";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos) << e.what();
  }
}
