#include <hexapod_sim/simulator.h>

#include "joint_friction.h"
#include "terrain_geometry.h"

#include <hexapod_description/robot_description.h>
#include <hexapod_description/validation.h>

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <sstream>

namespace hexapod_sim {

namespace {

constexpr int kFootShapeTag = 0x600d;

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion btq(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Quaterniond eigq(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }
Eigen::Isometry3d eigT(const btTransform& t) {
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.linear()(i, j) = b[i][j];
  r.translation() = eig(t.getOrigin());
  return r;
}
btTransform btT(const Eigen::Isometry3d& t) {
  return btTransform(btq(Eigen::Quaterniond(t.linear()).normalized()), bt(t.translation()));
}
Eigen::Isometry3d fromUrdf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

/// Per-shape friction for the sphere feet: Bullet combines the two objects' friction, so the foot
/// sphere inside a merged shank compound would otherwise get the shank's coefficient.
bool contactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int, const btCollisionObjectWrapper* w1,
                  int, int) {
  const btCollisionShape* s0 = w0->getCollisionShape();
  const btCollisionShape* s1 = w1->getCollisionShape();
  if (s0->getUserIndex() == kFootShapeTag && s0->getUserPointer())
    cp.m_combinedFriction = *static_cast<const double*>(s0->getUserPointer()) * w1->getCollisionObject()->getFriction();
  else if (s1->getUserIndex() == kFootShapeTag && s1->getUserPointer())
    cp.m_combinedFriction = *static_cast<const double*>(s1->getUserPointer()) * w0->getCollisionObject()->getFriction();
  return true;
}

/// btMultiBodyDynamicsWorld with a hook between the constraint solve (final velocities of the substep) and
/// the integration of the positions: the implicit Coulomb joint friction acts there.
class FrictionHookWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  std::function<void(double)> after_solve;  ///< called with the substep length [s]

  void solveInternalConstraints(btContactSolverInfo& info) override {
    btMultiBodyDynamicsWorld::solveInternalConstraints(info);
    if (after_solve) after_solve(info.m_timeStep);
  }
};

}  // namespace

struct Simulator::Impl {
  /// A rigid body of the multibody: one movable-joint link plus everything welded to it.
  struct Body {
    std::string root_link;
    int mb_index = -1;                       ///< -1 = base
    int parent_body = -1;
    urdf::JointConstSharedPtr joint;         ///< joint from the parent body (null for the root)
    Eigen::Isometry3d parent_to_joint = Eigen::Isometry3d::Identity();  ///< parent body root link -> joint frame
    Eigen::Isometry3d inertial = Eigen::Isometry3d::Identity();  ///< root link frame -> COM principal frame
    double mass = 0.0;
    Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis_com = Eigen::Vector3d::UnitZ();  ///< joint axis in the COM frame
    btCompoundShape* shape = nullptr;
    btMultiBodyLinkCollider* collider = nullptr;
    int foot = -1;
  };
  struct LinkRef {
    int body = 0;
    Eigen::Isometry3d root_to_link = Eigen::Isometry3d::Identity();
  };
  struct Foot {
    std::string link;
    int body = 0;
    Eigen::Vector3d center_in_link = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  struct Joint {
    std::string name;
    int body = 0;
    int mb_link = 0;
    double lower = -1e9, upper = 1e9, effort = 0.0, damping = 0.0;
    bool prismatic = false;
  };

  urdf::ModelInterfaceSharedPtr model;
  std::vector<Body> bodies;
  std::map<std::string, LinkRef> links;
  std::vector<Joint> joints;           // actuated, in command order
  std::vector<int> passive_links;      // movable mb links that are not actuated
  std::vector<Foot> feet;
  std::vector<std::string> joint_names, foot_names;
  std::vector<RobotShape> shapes;
  std::vector<std::unique_ptr<btCollisionShape>> owned_shapes;
  double foot_friction = 1.0;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<FrictionHookWorld> world;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  /// Coulomb friction, CoulombSolver::kBulletMotor: one velocity-target-0 motor per actuated joint, impulse
  /// bounded by friction * h.
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> friction_motors;
  /// Coulomb friction, CoulombSolver::kImplicit (joint_friction.h).
  detail::ImplicitJointFriction friction;
  bool implicit_friction = false;

  // actuator model state (SimConfig::actuators)
  std::deque<JointCommandData> pending;  ///< commands waiting out the transport delay (oldest first)
  JointCommandData applied;              ///< the command the PD used in the last step
  Eigen::VectorXd motor_tau;             ///< lagged motor torque [N m]

  Terrain terrain;
  std::vector<std::unique_ptr<btCollisionObject>> terrain_objects;
  std::vector<std::unique_ptr<btCollisionShape>> terrain_shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> terrain_meshes;

  Eigen::Vector3d prev_velocity = Eigen::Vector3d::Zero();

  ~Impl() {
    if (world) {
      for (auto& o : terrain_objects) world->removeCollisionObject(o.get());
      for (auto& l : limits) world->removeMultiBodyConstraint(l.get());
      for (auto& f : friction_motors) world->removeMultiBodyConstraint(f.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      if (mb) world->removeMultiBody(mb.get());
    }
  }

  Eigen::Isometry3d comPose(int body) const {
    // a collider sits at its body's COM frame and Bullet updates it after every step (and
    // resetRobot does): O(1) instead of walking the chain
    if (bodies[body].collider) return eigT(bodies[body].collider->getWorldTransform());
    const int i = bodies[body].mb_index;
    const btMatrix3x3 r = mb->localFrameToWorld(i, btMatrix3x3::getIdentity());
    btQuaternion q;
    r.getRotation(q);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = eigq(q).normalized().toRotationMatrix();
    t.translation() = eig(mb->localPosToWorld(i, btVector3(0, 0, 0)));
    return t;
  }
  Eigen::Isometry3d rootLinkPose(int body) const { return comPose(body) * bodies[body].inertial.inverse(); }

  void build(const std::vector<std::string>& actuated, const std::vector<std::string>& foot_links, const SimConfig& cfg);
  void buildTerrain(const Terrain& t, const SimConfig& cfg);
};

void Simulator::Impl::build(const std::vector<std::string>& actuated, const std::vector<std::string>& foot_links,
                            const SimConfig& cfg) {
  const std::string src = "URDF '" + model->getName() + "'";
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw SimError(src + ": no root link");

  // 1. group links into rigid bodies (fixed joints merge a link into its parent's body)
  std::function<void(const urdf::LinkConstSharedPtr&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::LinkConstSharedPtr& link, int body, const Eigen::Isometry3d& root_to_link) {
        links[link->name] = LinkRef{body, root_to_link};
        for (const auto& child : link->child_links) {
          const auto& j = child->parent_joint;
          const Eigen::Isometry3d origin = fromUrdf(j->parent_to_joint_origin_transform);
          if (j->type == urdf::Joint::FIXED) {
            visit(child, body, root_to_link * origin);
          } else if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS ||
                     j->type == urdf::Joint::PRISMATIC) {
            Body b;
            b.root_link = child->name;
            b.parent_body = body;
            b.joint = j;
            b.parent_to_joint = root_to_link * origin;
            bodies.push_back(b);
            visit(child, static_cast<int>(bodies.size()) - 1, Eigen::Isometry3d::Identity());
          } else {
            throw SimError(src + ": joint '" + j->name + "' has an unsupported type (floating/planar)");
          }
        }
      };
  Body base;
  base.root_link = root->name;
  bodies.push_back(base);
  visit(root, 0, Eigen::Isometry3d::Identity());
  for (size_t b = 0; b < bodies.size(); ++b) bodies[b].mb_index = static_cast<int>(b) - 1;

  // 2. mass properties per body (parallel-axis sum, then principal axes)
  std::vector<double> mass(bodies.size(), 0.0);
  std::vector<Eigen::Vector3d> mc(bodies.size(), Eigen::Vector3d::Zero());
  for (const auto& [name, ref] : links) {
    const auto link = model->getLink(name);
    if (!link->inertial) continue;
    mass[ref.body] += link->inertial->mass;
    mc[ref.body] += link->inertial->mass * (ref.root_to_link * fromUrdf(link->inertial->origin)).translation();
  }
  std::vector<Eigen::Matrix3d> inertia(bodies.size(), Eigen::Matrix3d::Zero());
  for (size_t b = 0; b < bodies.size(); ++b)
    if (mass[b] > 0) mc[b] /= mass[b];
  for (const auto& [name, ref] : links) {
    const auto link = model->getLink(name);
    if (!link->inertial) continue;
    const auto& in = *link->inertial;
    Eigen::Matrix3d il;
    il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Isometry3d t = ref.root_to_link * fromUrdf(in.origin);
    const Eigen::Matrix3d r = t.linear();
    const Eigen::Vector3d d = t.translation() - mc[ref.body];
    inertia[ref.body] += r * il * r.transpose() + in.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  for (size_t b = 0; b < bodies.size(); ++b) {
    Body& body = bodies[b];
    if (mass[b] <= 0) {
      if (b == 0 && cfg.fixed_base) {
        mass[b] = 1.0;
        inertia[b] = Eigen::Matrix3d::Identity() * 1e-2;
      } else {
        throw SimError(src + ": link '" + body.root_link + "' (with its fixed children) has no mass");
      }
    }
    body.mass = mass[b];
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    Eigen::Vector3d diag = inertia[b].diagonal();
    const Eigen::Matrix3d off = inertia[b] - Eigen::Matrix3d(inertia[b].diagonal().asDiagonal());
    if (off.norm() > 1e-9 * inertia[b].norm()) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia[b]);
      rot = es.eigenvectors();
      if (rot.determinant() < 0) rot.col(2) *= -1;
      diag = es.eigenvalues();
    }
    if ((diag.array() <= 0).any()) throw SimError(src + ": link '" + body.root_link + "' has a non-positive inertia");
    body.inertia = diag;
    body.inertial = Eigen::Isometry3d::Identity();
    body.inertial.linear() = rot;
    body.inertial.translation() = mc[b];
  }

  // 3. joints
  std::map<std::string, int> body_of_joint;
  for (size_t b = 1; b < bodies.size(); ++b) body_of_joint[bodies[b].joint->name] = static_cast<int>(b);
  std::vector<std::string> names = actuated;
  if (names.empty())
    for (size_t b = 1; b < bodies.size(); ++b) names.push_back(bodies[b].joint->name);
  std::vector<bool> is_actuated(bodies.size(), false);
  for (const auto& n : names) {
    auto it = body_of_joint.find(n);
    if (it == body_of_joint.end()) throw SimError(src + ": has no movable joint named '" + n + "'");
    const Body& b = bodies[it->second];
    Joint j;
    j.name = n;
    j.body = it->second;
    j.mb_link = b.mb_index;
    j.prismatic = b.joint->type == urdf::Joint::PRISMATIC;
    if (b.joint->limits) {
      if (b.joint->type != urdf::Joint::CONTINUOUS) {
        j.lower = b.joint->limits->lower;
        j.upper = b.joint->limits->upper;
      }
      j.effort = b.joint->limits->effort;
    }
    if (b.joint->dynamics && cfg.use_urdf_joint_damping) j.damping = b.joint->dynamics->damping;
    is_actuated[it->second] = true;
    joints.push_back(j);
  }
  joint_names = names;
  for (size_t b = 1; b < bodies.size(); ++b)
    if (!is_actuated[b]) passive_links.push_back(bodies[b].mb_index);

  // 4. feet
  for (const auto& f : foot_links) {
    auto it = links.find(f);
    if (it == links.end()) throw SimError(src + ": has no foot link '" + f + "'");
    Foot foot;
    foot.link = f;
    foot.body = it->second.body;
    bool found = false;
    for (const auto& c : model->getLink(f)->collision_array) {
      if (c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
        foot.center_in_link = fromUrdf(c->origin).translation();
        foot.radius = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
        found = true;
        break;
      }
    }
    if (!found) throw SimError(src + ": foot link '" + f + "' has no sphere collision");
    feet.push_back(foot);
    foot_names.push_back(f);
  }

  // 5. Bullet world
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<FrictionHookWorld>(dispatcher.get(), broadphase.get(), solver.get(), collision_config.get());
  world->setGravity(bt(cfg.gravity));
  auto& si = world->getSolverInfo();
  si.m_numIterations = cfg.solver_iterations;
  si.m_leastSquaresResidualThreshold = cfg.solver_residual_threshold;  // stop iterating once converged
  si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;  // one direction lets a pushed robot slide away
  gContactAddedCallback = contactAdded;

  const int n_links = static_cast<int>(bodies.size()) - 1;
  mb = std::make_unique<btMultiBody>(n_links, bodies[0].mass, bt(bodies[0].inertia), cfg.fixed_base, false);
  mb->setCanSleep(false);  // a sleeping multibody ignores joint torques
  for (int b = 1; b <= n_links; ++b) {
    Body& body = bodies[b];
    const Body& parent = bodies[body.parent_body];
    const Eigen::Isometry3d a = parent.inertial.inverse() * body.parent_to_joint;  // joint frame in parent COM frame
    const Eigen::Matrix3d r_parent_this = a.linear() * body.inertial.linear();
    const Eigen::Quaterniond rot_parent_to_this(r_parent_this.transpose());
    const Eigen::Vector3d axis(body.joint->axis.x, body.joint->axis.y, body.joint->axis.z);
    body.axis_com = body.inertial.linear().transpose() * axis.normalized();
    const Eigen::Vector3d pivot_to_com = body.inertial.linear().transpose() * body.inertial.translation();
    if (body.joint->type == urdf::Joint::PRISMATIC)
      mb->setupPrismatic(body.mb_index, body.mass, bt(body.inertia), parent.mb_index, btq(rot_parent_to_this),
                         bt(body.axis_com), bt(a.translation()), bt(pivot_to_com), true);
    else
      mb->setupRevolute(body.mb_index, body.mass, bt(body.inertia), parent.mb_index, btq(rot_parent_to_this),
                        bt(body.axis_com), bt(a.translation()), bt(pivot_to_com), true);
  }
  mb->finalizeMultiDof();
  mb->setHasSelfCollision(false);
  mb->setLinearDamping(cfg.linear_damping);
  mb->setAngularDamping(cfg.angular_damping);
  mb->setUseGyroTerm(true);
  world->addMultiBody(mb.get());

  // 6. collision shapes in each body's COM frame
  for (const auto& [name, ref] : links) {
    const auto link = model->getLink(name);
    for (const auto& c : link->collision_array) {
      if (!c->geometry) continue;
      RobotShape rs;
      rs.link = name;
      rs.origin = fromUrdf(c->origin);
      btCollisionShape* s = nullptr;
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE: {
          const double r = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
          rs.type = RobotShape::kSphere;
          rs.size = Eigen::Vector3d::Constant(r);
          s = new btSphereShape(r);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& d = std::static_pointer_cast<urdf::Box>(c->geometry)->dim;
          rs.type = RobotShape::kBox;
          rs.size = Eigen::Vector3d(d.x, d.y, d.z);
          s = new btBoxShape(bt(0.5 * rs.size));
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto cyl = std::static_pointer_cast<urdf::Cylinder>(c->geometry);
          rs.type = RobotShape::kCylinder;
          rs.size = Eigen::Vector3d(cyl->radius, cyl->radius, cyl->length);
          s = new btCylinderShapeZ(btVector3(cyl->radius, cyl->radius, 0.5 * cyl->length));
          break;
        }
        default:
          continue;  // meshes are not simulated (none in this robot)
      }
      owned_shapes.emplace_back(s);
      Body& body = bodies[ref.body];
      if (!body.shape) {
        body.shape = new btCompoundShape();
        owned_shapes.emplace_back(body.shape);
      }
      for (size_t f = 0; f < feet.size(); ++f) {
        if (feet[f].link == name && rs.type == RobotShape::kSphere) {
          s->setUserIndex(kFootShapeTag);
          s->setUserPointer(&foot_friction);
          body.foot = static_cast<int>(f);
        }
      }
      body.shape->addChildShape(btT(body.inertial.inverse() * ref.root_to_link * rs.origin), s);
      shapes.push_back(rs);
    }
  }
  for (size_t b = 0; b < bodies.size(); ++b) {
    Body& body = bodies[b];
    if (!body.shape) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), body.mb_index);
    col->setCollisionShape(body.shape);
    col->setFriction(cfg.link_friction);
    col->setRestitution(cfg.restitution);
    if (body.foot >= 0) col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    world->addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (body.mb_index < 0)
      mb->setBaseCollider(col.get());
    else
      mb->getLink(body.mb_index).m_collider = col.get();
    body.collider = col.get();
    colliders.push_back(std::move(col));
  }

  // 7. joint limits
  for (const auto& j : joints) {
    if (j.upper - j.lower < 1e8 && j.upper > j.lower) {
      limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), j.mb_link, j.lower, j.upper));
      world->addMultiBodyConstraint(limits.back().get());
    }
  }

  // 8. Coulomb joint friction (actuator model, ActuatorConfig::coulomb_solver)
  if (cfg.actuators.coulomb_friction > 0 && cfg.actuators.coulomb_solver == CoulombSolver::kImplicit) {
    std::vector<int> dofs;
    for (const auto& j : joints) dofs.push_back(6 + mb->getLink(j.mb_link).m_dofOffset);
    std::vector<std::pair<btMultiBodyJointLimitConstraint*, int>> lim;
    for (const auto& l : limits) lim.emplace_back(l.get(), 6 + mb->getLink(l->getLinkA()).m_dofOffset);
    try {
      friction.setup(mb.get(), dofs, cfg.actuators.coulomb_friction, lim, dispatcher.get());
    } catch (const std::invalid_argument& e) {
      throw SimError(src + ": " + e.what());
    }
    implicit_friction = true;
    world->after_solve = [this](double h) { friction.apply(h); };
  } else if (cfg.actuators.coulomb_friction > 0) {
    // a velocity constraint towards 0 whose impulse per step is bounded by coulomb_friction * h
    const double h = cfg.dt / cfg.substeps;
    for (const auto& j : joints) {
      // Bullet solves a multibody constraint only in the island of a link collider
      if (!bodies[j.body].collider)
        throw SimError(src + ": joint '" + j.name + "' moves link '" + bodies[j.body].root_link +
                       "' that has no collision shape; Coulomb joint friction (SimConfig.actuators.coulomb_friction) "
                       "with CoulombSolver::kBulletMotor needs one");
      friction_motors.push_back(
          std::make_unique<btMultiBodyJointMotor>(mb.get(), j.mb_link, 0.0, cfg.actuators.coulomb_friction * h));
      world->addMultiBodyConstraint(friction_motors.back().get());
    }
  }
}

void Simulator::Impl::buildTerrain(const Terrain& t, const SimConfig& cfg) {
  for (auto& o : terrain_objects) world->removeCollisionObject(o.get());
  terrain_objects.clear();
  terrain_shapes.clear();
  terrain_meshes.clear();
  terrain = t;
  const double mu = t.friction > 0 ? t.friction : cfg.ground_friction;
  auto add = [&](btCollisionShape* s, const btTransform& tr) {
    terrain_shapes.emplace_back(s);
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(s);
    o->setWorldTransform(tr);
    o->setFriction(mu);
    o->setRestitution(cfg.restitution);
    world->addCollisionObject(o.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    terrain_objects.push_back(std::move(o));
  };
  if (t.ground_plane) {
    btTransform tr;
    tr.setIdentity();
    add(new btStaticPlaneShape(btVector3(0, 0, 1), t.ground_z), tr);
  }
  for (const auto& b : t.boxes) add(new btBoxShape(bt(0.5 * b.size)), btT(b.pose()));
  for (const auto& hm : t.heightmaps) {
    detail::TriangleMesh m;
    detail::appendHeightmap(hm, &m);
    auto mesh = std::make_unique<btTriangleMesh>(true, false);
    for (const auto& tri : m.triangles)
      mesh->addTriangle(bt(m.vertices[tri[0]]), bt(m.vertices[tri[1]]), bt(m.vertices[tri[2]]));
    btTransform tr;
    tr.setIdentity();
    add(new btBvhTriangleMeshShape(mesh.get(), true), tr);
    terrain_meshes.push_back(std::move(mesh));
  }
}

// ---------------------------------------------------------------------------------------------------

void ActuatorConfig::validate() const {
  namespace v = hexapod_description::validation;
  v::requireRange("ActuatorConfig.time_constant", time_constant, 0.0, 1.0, "s");
  v::requireRange("ActuatorConfig.delay_ticks", delay_ticks, 0, 1000, "ticks");
  v::requireRange("ActuatorConfig.coulomb_friction", coulomb_friction, 0.0, 1000.0, "N m");
  v::requireRange("ActuatorConfig.viscous_friction", viscous_friction, 0.0, 1000.0, "N m s/rad");
}

void SimConfig::validate() const {
  namespace v = hexapod_description::validation;
  v::requirePositive("SimConfig.dt", dt, "s");
  v::requireRange("SimConfig.substeps", substeps, 1, 1000);
  v::requireNonNegative("SimConfig.foot_friction", foot_friction);
  v::requireNonNegative("SimConfig.link_friction", link_friction);
  v::requireNonNegative("SimConfig.ground_friction", ground_friction);
  v::requireRange("SimConfig.restitution", restitution, 0.0, 1.0);
  v::requireNonNegative("SimConfig.linear_damping", linear_damping);
  v::requireNonNegative("SimConfig.angular_damping", angular_damping);
  v::requireRange("SimConfig.solver_iterations", solver_iterations, 1, 100000);
  v::requireNonNegative("SimConfig.solver_residual_threshold", solver_residual_threshold);
  for (int k = 0; k < 3; ++k) v::requireFinite("SimConfig.spawn_position[" + std::to_string(k) + "]", spawn_position[k], "m");
  v::requireFinite("SimConfig.spawn_yaw", spawn_yaw, "rad");
  for (int k = 0; k < spawn_q.size(); ++k) v::requireFinite("SimConfig.spawn_q[" + std::to_string(k) + "]", spawn_q[k], "rad");
  v::requireNonNegative("SimConfig.default_kp", default_kp, "N m/rad");
  v::requireNonNegative("SimConfig.default_kd", default_kd, "N m s/rad");
  v::requireNonNegative("SimConfig.max_kp", max_kp, "N m/rad");
  v::requireNonNegative("SimConfig.max_kd", max_kd, "N m s/rad");
  v::requirePositive("SimConfig.max_effort_factor", max_effort_factor);
  v::requireNonNegative("SimConfig.contact_distance", contact_distance, "m");
  actuators.validate();
}

Simulator::Simulator(const hexapod_description::RobotDescription& desc, const Terrain& terrain, const SimConfig& config)
    : impl_(std::make_unique<Impl>()), config_(config) {
  config_.validate();
  if (!desc.model) throw SimError("RobotDescription has no parsed URDF model");
  impl_->model = std::const_pointer_cast<urdf::ModelInterface>(desc.model);
  std::vector<std::string> feet;
  for (const auto& l : desc.legs) feet.push_back(l.foot_link);
  impl_->build(desc.jointNames(), feet, config_);
  init(terrain);
}

Simulator::Simulator(const std::string& urdf_path, const std::vector<std::string>& joint_names,
                     const std::vector<std::string>& foot_links, const Terrain& terrain, const SimConfig& config)
    : impl_(std::make_unique<Impl>()), config_(config) {
  config_.validate();
  impl_->model = urdf::parseURDFFile(urdf_path);
  if (!impl_->model) throw SimError("URDF '" + urdf_path + "': cannot be read or parsed");
  impl_->build(joint_names, foot_links, config_);
  init(terrain);
}

Simulator::~Simulator() = default;

void Simulator::init(const Terrain& terrain) {
  impl_->foot_friction = config_.foot_friction;
  const int n = numJoints();
  if (config_.spawn_q.size() == 0) config_.spawn_q = Eigen::VectorXd::Zero(n);
  if (config_.spawn_q.size() != n)
    throw SimError("SimConfig::spawn_q has " + std::to_string(config_.spawn_q.size()) + " values, the robot " +
                   std::to_string(n) + " joints");
  state_.q = state_.qd = state_.tau = state_.friction_tau = Eigen::VectorXd::Zero(n);
  impl_->motor_tau = Eigen::VectorXd::Zero(n);
  state_.feet.assign(impl_->feet.size(), FootContactState());
  loadTerrain(terrain);
}

const Terrain& Simulator::terrain() const { return impl_->terrain; }
const std::vector<std::string>& Simulator::jointNames() const { return impl_->joint_names; }
const std::vector<std::string>& Simulator::footLinks() const { return impl_->foot_names; }
int Simulator::numJoints() const { return static_cast<int>(impl_->joints.size()); }
int Simulator::numBodyLinks() const { return impl_->mb->getNumLinks(); }
const std::vector<RobotShape>& Simulator::robotShapes() const { return impl_->shapes; }
void* Simulator::bulletWorld() const { return impl_->world.get(); }
void* Simulator::bulletMultiBody() const { return impl_->mb.get(); }

double Simulator::totalMass() const {
  double m = 0;
  for (const auto& b : impl_->bodies) m += b.mass;
  return m;
}

namespace {
/// One field of every actuated joint, in joint order.
template <typename Joints, typename Field>
Eigen::VectorXd jointField(const Joints& joints, Field field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(joints.size()));
  for (size_t i = 0; i < joints.size(); ++i) v[static_cast<Eigen::Index>(i)] = joints[i].*field;
  return v;
}
}  // namespace

Eigen::VectorXd Simulator::jointLower() const { return jointField(impl_->joints, &Impl::Joint::lower); }
Eigen::VectorXd Simulator::jointUpper() const { return jointField(impl_->joints, &Impl::Joint::upper); }
Eigen::VectorXd Simulator::jointEffort() const { return jointField(impl_->joints, &Impl::Joint::effort); }
Eigen::MatrixXd Simulator::jointAxesWorld() const {
  Eigen::MatrixXd a(3, numJoints());
  for (int i = 0; i < numJoints(); ++i) {
    const auto& j = impl_->joints[i];
    a.col(i) = impl_->comPose(j.body).linear() * impl_->bodies[j.body].axis_com;
  }
  return a;
}

Eigen::Isometry3d Simulator::linkPose(const std::string& urdf_link) const {
  auto it = impl_->links.find(urdf_link);
  if (it == impl_->links.end()) throw SimError("linkPose: no URDF link '" + urdf_link + "'");
  return impl_->rootLinkPose(it->second.body) * it->second.root_to_link;
}

Eigen::Isometry3d Simulator::spawnPose() const {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(config_.spawn_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = config_.spawn_position;
  if (config_.spawn_above_terrain) {
    // highest surface under the robot's footprint (0.9 m square), so no foot starts inside a strip
    double h = -std::numeric_limits<double>::infinity();
    for (double dx = -0.45; dx <= 0.45; dx += 0.02)
      for (double dy = -0.45; dy <= 0.45; dy += 0.02) {
        const double z = terrainHeightAt(impl_->terrain, p.translation().x() + dx, p.translation().y() + dy);
        if (std::isfinite(z)) h = std::max(h, z);
      }
    if (std::isfinite(h)) p.translation().z() += h;
  }
  return p;
}

void Simulator::loadTerrain(const Terrain& terrain) {
  impl_->buildTerrain(terrain, config_);
  ++terrain_version_;
  resetToSpawn();
}

void Simulator::resetToSpawn() { resetRobot(spawnPose(), config_.spawn_q); }

void Simulator::resetRobot(const Eigen::Isometry3d& base_pose, const Eigen::VectorXd& q_in) {
  const Eigen::VectorXd q = q_in.size() == 0 ? config_.spawn_q : q_in;
  if (q.size() != numJoints())
    throw SimError("resetRobot: " + std::to_string(q.size()) + " joint positions for " + std::to_string(numJoints()) +
                   " joints");
  if (!q.allFinite() || !base_pose.matrix().allFinite()) throw SimError("resetRobot: non-finite pose or joints");
  auto& mb = *impl_->mb;
  Eigen::Isometry3d pose = base_pose;
  pose.linear() = Eigen::Quaterniond(base_pose.linear()).normalized().toRotationMatrix();
  mb.setBaseWorldTransform(btT(pose * impl_->bodies[0].inertial));
  mb.setBaseVel(btVector3(0, 0, 0));
  mb.setBaseOmega(btVector3(0, 0, 0));
  for (int l = 0; l < mb.getNumLinks(); ++l) {
    mb.setJointPos(l, 0.0);
    mb.setJointVel(l, 0.0);
  }
  for (int i = 0; i < numJoints(); ++i) {
    const auto& j = impl_->joints[i];
    mb.setJointPos(j.mb_link, std::clamp(q[i], j.lower, j.upper));
  }
  mb.clearForcesAndTorques();
  btAlignedObjectArray<btQuaternion> w2l;
  btAlignedObjectArray<btVector3> lo;
  mb.updateCollisionObjectWorldTransforms(w2l, lo);
  impl_->world->updateAabbs();
  // drop stale contacts
  for (auto& col : impl_->colliders)
    impl_->world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(col->getBroadphaseHandle(),
                                                                                 impl_->dispatcher.get());
  command_ = JointCommandData::hold(q, config_.default_kp, config_.default_kd);
  impl_->pending.clear();
  impl_->applied = command_;
  impl_->motor_tau.setZero();  // the hold command's PD torque at the reset pose
  impl_->friction.resetWarmStart();
  state_.tau.setZero();
  state_.friction_tau.setZero();
  error_.clear();
  updateState(true);
}

bool Simulator::setCommand(const JointCommandData& c, std::string* why) {
  const int n = numJoints();
  std::string reason;
  auto sized = [&](const Eigen::VectorXd& v) { return v.size() == n; };
  if (!sized(c.position) || !sized(c.velocity) || !sized(c.effort) || !sized(c.kp) || !sized(c.kd)) {
    reason = "every command array must have " + std::to_string(n) + " values";
  } else if (!c.position.allFinite() || !c.velocity.allFinite() || !c.effort.allFinite() || !c.kp.allFinite() ||
             !c.kd.allFinite()) {
    reason = "non-finite value";
  } else {
    for (int i = 0; i < n && reason.empty(); ++i) {
      const auto& j = impl_->joints[i];
      if (c.kp[i] < 0 || c.kp[i] > config_.max_kp)
        reason = "kp of " + j.name + " = " + std::to_string(c.kp[i]) + " outside [0, " + std::to_string(config_.max_kp) + "]";
      else if (c.kd[i] < 0 || c.kd[i] > config_.max_kd)
        reason = "kd of " + j.name + " = " + std::to_string(c.kd[i]) + " outside [0, " + std::to_string(config_.max_kd) + "]";
      else if (j.effort > 0 && std::abs(c.effort[i]) > config_.max_effort_factor * j.effort)
        reason = "effort of " + j.name + " = " + std::to_string(c.effort[i]) + " beyond " +
                 std::to_string(config_.max_effort_factor) + " x its limit " + std::to_string(j.effort);
      else if (std::abs(c.position[i]) > 100.0 || std::abs(c.velocity[i]) > 1000.0)
        reason = "position/velocity of " + j.name + " out of any sensible range";
    }
  }
  if (!reason.empty()) {
    ++rejected_commands_;
    if (why) *why = reason;
    return false;
  }
  command_ = c;
  return true;
}

const JointCommandData& Simulator::appliedCommand() const { return impl_->applied; }

void Simulator::step() {
  if (failed()) throw SimError("simulation stopped: " + error_);
  auto& mb = *impl_->mb;
  const double h = config_.dt / config_.substeps;
  const int n = numJoints();
  const ActuatorConfig& act = config_.actuators;
  // transport delay: the command set before this step acts delay_ticks steps later
  if (act.delay_ticks == 0) {
    impl_->applied = command_;
  } else {
    auto& pending = impl_->pending;
    pending.push_back(command_);
    while (static_cast<int>(pending.size()) > act.delay_ticks + 1) pending.pop_front();
    if (static_cast<int>(pending.size()) == act.delay_ticks + 1) impl_->applied = pending.front();
  }
  const JointCommandData& cmd = impl_->applied;
  // first-order torque lag, exact discretisation over one substep (alpha = 1: no lag)
  const double alpha = act.time_constant > 0 ? 1.0 - std::exp(-h / act.time_constant) : 1.0;
  Eigen::VectorXd& motor = impl_->motor_tau;
  for (int s = 0; s < config_.substeps; ++s) {
    mb.clearForcesAndTorques();
    for (int i = 0; i < n; ++i) {
      const auto& j = impl_->joints[i];
      const double q = mb.getJointPos(j.mb_link), qd = mb.getJointVel(j.mb_link);
      double tau = cmd.effort[i] + cmd.kp[i] * (cmd.position[i] - q) + cmd.kd[i] * (cmd.velocity[i] - qd);  // Eq. 23
      if (j.effort > 0) tau = std::clamp(tau, -j.effort, j.effort);
      if (alpha < 1.0) {
        motor[i] += alpha * (tau - motor[i]);
        tau = motor[i];
      } else {
        motor[i] = tau;
      }
      state_.tau[i] = tau;
      double applied = tau - j.damping * qd;
      if (act.viscous_friction > 0) applied -= act.viscous_friction * qd;
      mb.addJointTorque(j.mb_link, applied);
    }
    try {
      impl_->world->stepSimulation(h, 0, h);
    } catch (const std::domain_error& e) {  // the implicit joint friction on a broken state
      error_ = std::string(e.what()) + " at tick " + std::to_string(state_.tick);
      throw SimError(error_);
    }
  }
  if (impl_->implicit_friction) {
    state_.friction_tau = impl_->friction.impulses() / h;
  } else if (!impl_->friction_motors.empty()) {
    for (int i = 0; i < n; ++i) state_.friction_tau[i] = impl_->friction_motors[i]->getAppliedImpulse(0) / h;
  }
  ++state_.tick;
  state_.time = static_cast<double>(state_.tick) * config_.dt;
  updateState(false);
}

void Simulator::updateState(bool first) {
  auto& mb = *impl_->mb;
  const int n = numJoints();
  for (int i = 0; i < n; ++i) {
    state_.q[i] = mb.getJointPos(impl_->joints[i].mb_link);
    state_.qd[i] = mb.getJointVel(impl_->joints[i].mb_link);
  }
  const Eigen::Isometry3d com = impl_->comPose(0);
  const Eigen::Isometry3d base = com * impl_->bodies[0].inertial.inverse();
  state_.base_position = base.translation();
  state_.base_orientation = Eigen::Quaterniond(base.linear()).normalized();
  const Eigen::Vector3d w = eig(mb.getBaseOmega());
  state_.base_angular_velocity_world = w;
  state_.base_angular_velocity_body = base.linear().transpose() * w;
  state_.base_linear_velocity = eig(mb.getBaseVel()) + w.cross(base.translation() - com.translation());
  const Eigen::Vector3d acc =
      first ? Eigen::Vector3d::Zero() : Eigen::Vector3d((state_.base_linear_velocity - impl_->prev_velocity) / config_.dt);
  impl_->prev_velocity = state_.base_linear_velocity;
  state_.imu.orientation = state_.base_orientation;
  state_.imu.angular_velocity = state_.base_angular_velocity_body;
  state_.imu.linear_acceleration = base.linear().transpose() * (acc - config_.gravity);

  // contact monitor
  const int nl = mb.getNumLinks();
  std::vector<btVector3> omega(nl + 1), vel(nl + 1);
  mb.compTreeLinkVelocities(omega.data(), vel.data());
  for (auto& f : state_.feet) f = FootContactState();
  std::vector<Eigen::Vector3d> weighted(impl_->feet.size(), Eigen::Vector3d::Zero()),
      nsum(impl_->feet.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> center(impl_->feet.size());
  for (size_t f = 0; f < impl_->feet.size(); ++f) center[f] = linkPose(impl_->feet[f].link) * impl_->feet[f].center_in_link;
  auto* disp = impl_->dispatcher.get();
  const double h = config_.dt / config_.substeps;
  std::vector<double> slip_w(impl_->feet.size(), 0.0);
  for (int m = 0; m < disp->getNumManifolds(); ++m) {
    const btPersistentManifold* man = disp->getManifoldByIndexInternal(m);
    bool foot_is_a = true;
    int body = -1;
    for (size_t b = 0; b < impl_->bodies.size() && body < 0; ++b) {
      const auto* col = impl_->bodies[b].collider;
      if (!col || impl_->bodies[b].foot < 0) continue;
      if (man->getBody0() == col) body = static_cast<int>(b), foot_is_a = true;
      else if (man->getBody1() == col) body = static_cast<int>(b), foot_is_a = false;
    }
    if (body < 0) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& cp = man->getContactPoint(k);
      if (cp.getDistance() > config_.contact_distance) continue;
      const Eigen::Vector3d p_robot = eig(foot_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
      int foot = -1;  // the foot sphere of this body the point lies on (not the shank)
      for (size_t f = 0; f < impl_->feet.size(); ++f)
        if (impl_->feet[f].body == body && (p_robot - center[f]).norm() <= impl_->feet[f].radius + 0.005)
          foot = static_cast<int>(f);
      if (foot < 0) continue;
      const Eigen::Vector3d normal = foot_is_a ? eig(cp.m_normalWorldOnB) : -eig(cp.m_normalWorldOnB);
      const double fn = std::max(0.0, cp.getAppliedImpulse() / h);
      auto& fs = state_.feet[foot];
      fs.in_contact = true;
      fs.normal_force += fn;
      const double wgt = fn + 1e-9;
      weighted[foot] += wgt * p_robot;
      nsum[foot] += wgt * normal;
      slip_w[foot] += wgt;
      // velocity of the foot's material point at the contact
      const int i = impl_->bodies[body].mb_index;
      const Eigen::Isometry3d cpose = impl_->comPose(body);
      const Eigen::Vector3d om = cpose.linear() * eig(omega[i + 1]);
      const Eigen::Vector3d v = cpose.linear() * eig(vel[i + 1]) + om.cross(p_robot - cpose.translation());
      const Eigen::Vector3d vt = v - v.dot(normal) * normal;
      fs.slip_speed += wgt * vt.norm();
    }
  }
  for (size_t f = 0; f < impl_->feet.size(); ++f) {
    auto& fs = state_.feet[f];
    if (!fs.in_contact) continue;
    fs.point = weighted[f] / slip_w[f];
    fs.normal = nsum[f].normalized();
    fs.slip_speed /= slip_w[f];
  }

  const bool finite = state_.q.allFinite() && state_.qd.allFinite() && state_.base_position.allFinite() &&
                      state_.base_orientation.coeffs().allFinite() && state_.base_linear_velocity.allFinite() &&
                      w.allFinite();
  if (!finite || state_.base_linear_velocity.norm() > 1e3 || w.norm() > 1e4) {
    std::ostringstream os;
    os << "non-finite or exploding state at tick " << state_.tick << " (base position "
       << state_.base_position.transpose() << ", |v| " << state_.base_linear_velocity.norm() << ")";
    error_ = os.str();
    throw SimError(error_);
  }
}

double Simulator::rayTest(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Eigen::Vector3d* normal,
                          bool include_robot) const {
  btCollisionWorld::ClosestRayResultCallback cb(bt(from), bt(to));
  if (!include_robot) cb.m_collisionFilterMask = btBroadphaseProxy::StaticFilter;
  impl_->world->rayTest(bt(from), bt(to), cb);
  if (!cb.hasHit()) return 2.0;
  if (normal) *normal = eig(cb.m_hitNormalWorld);
  return cb.m_closestHitFraction;
}

}  // namespace hexapod_sim
