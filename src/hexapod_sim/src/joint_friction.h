// Implicit Coulomb joint friction for a Bullet btMultiBody (internal to simulator.cpp; CoulombSolver::kImplicit).
#pragma once

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hexapod_sim {
namespace detail {

/// Coulomb friction of the actuated joints of one multibody, applied once per Bullet step between the
/// constraint solve and the integration of the positions.
///
/// After Bullet's solve, qd+ are the joint velocities without friction. With A = M^-1 the multibody's
/// inverse mass matrix (Bullet's generalised velocities: angular and linear velocity of the base COM in the
/// world frame, then the joints) and G the rows of the constraints that stay active (3 per contact point with
/// a positive normal impulse, 1 per joint limit that pushes), joint impulses p change the velocities by
/// dv = P S^T p with P = A - A G^T (G A G^T)^-1 G A (so G dv = 0: the contacts and limits keep the velocities
/// Bullet solved for them), and the joints' by W p, W = S P S^T. The friction impulses solve the box QP
///   min 1/2 p^T W p + qd+^T p   s.t. |p_i| <= c h,
/// whose optimality conditions are Coulomb's law with maximal dissipation: a joint whose stopping impulse
/// is within the bound ends the step at rest (stiction), one beyond it gets exactly -c h sign(qd) (kinetic
/// friction), and the kinetic energy never grows (p = 0 is feasible). A projected Gauss-Seidel solves it,
/// warm-started with the last step's impulses.
///
/// M = sum over the bodies of J_i^T diag(I_i, m_i) J_i, each J_i (angular velocity and COM velocity of body i
/// in the world) nonzero only on the base and on the joints from the base to i. A = M^-1 by blocks: joints of
/// different subtrees of the base (the legs) do not couple in M, so M_jj is block diagonal and the base enters
/// through the 6 x 6 Schur complement S = M_bb - M_bj M_jj^-1 M_jb: A_bb = S^-1, A_jb = -T A_bb,
/// A_jj = M_jj^-1 + T A_bb T^T with T = M_jj^-1 M_jb.
class ImplicitJointFriction {
 public:
  /// `dofs`: the velocity index (6 + dof offset) of every joint with friction; `limits`: each joint limit
  /// constraint with its joint's velocity index. Throws std::invalid_argument for joints that are not
  /// 1-dof revolute or prismatic.
  void setup(btMultiBody* mb, std::vector<int> dofs, double torque,
             std::vector<std::pair<btMultiBodyJointLimitConstraint*, int>> limits, btDispatcher* dispatcher) {
    mb_ = mb;
    dofs_ = std::move(dofs);
    limits_ = std::move(limits);
    limit_cols_.clear();
    for (const auto& l : limits_) limit_cols_.push_back({l.second});
    torque_ = torque;
    dispatcher_ = dispatcher;
    n_ = 6 + mb->getNumDofs();
    base0_ = mb->hasFixedBase() ? 6 : 0;
    const int nl = mb->getNumLinks();
    links_.assign(nl, Link());
    groups_.clear();
    for (int i = 0; i < nl; ++i) {
      const auto& l = mb->getLink(i);
      if (l.m_dofCount != 1 || (l.m_jointType != btMultibodyLink::eRevolute && l.m_jointType != btMultibodyLink::ePrismatic))
        throw std::invalid_argument("implicit joint friction: link " + std::to_string(i) +
                                    " is not a 1-dof revolute or prismatic joint");
      const int parent = mb->getParent(i);
      Link& lk = links_[i];
      if (parent >= 0) {
        lk.cols = links_[parent].cols;
        lk.group = links_[parent].group;
      } else {
        for (int k = base0_; k < 6; ++k) lk.cols.push_back(k);
        lk.group = static_cast<int>(groups_.size());
        groups_.emplace_back();
      }
      lk.cols.push_back(6 + l.m_dofOffset);
      if (lk.cols.size() > static_cast<size_t>(kMaxCols))
        throw std::invalid_argument("implicit joint friction: a chain of more than " + std::to_string(kMaxCols - 6) +
                                    " joints from the base");
      groups_[lk.group].push_back(6 + l.m_dofOffset);
      lk.jac.setZero();
    }
    const int nj = static_cast<int>(dofs_.size());
    m_.setZero(n_, n_);
    a_.setZero(n_, n_);
    t_.setZero(n_, 6);
    ta_.setZero(n_, 6);
    w_.setZero(nj, nj);
    p_.setZero(nj);
    b_.setZero(nj);
    v_.setZero(nj);
    dv_.setZero(n_);
    reserveRows(32);
  }

  void resetWarmStart() { p_.setZero(); }

  /// Applies the friction impulses of one Bullet step of length h to the multibody's velocities.
  void apply(double h) {
    const int nj = static_cast<int>(dofs_.size());
    computeMassMatrix();
    computeInverseMass();
    collectRows();
    const int m = rows_;
    const double* vel = mb_->getVelocityVector();
    for (int i = 0; i < nj; ++i) b_[i] = vel[dofs_[i]];
    for (int i = 0; i < nj; ++i)
      for (int k = 0; k < nj; ++k) w_(i, k) = a_(dofs_[i], dofs_[k]);
    if (m > 0 && !projectOutConstraints(m, nj)) {
      // rows so dependent that even the regularised G A G^T is not positive definite (never seen): this step
      // without holding the constraints
      for (int i = 0; i < nj; ++i)
        for (int k = 0; k < nj; ++k) w_(i, k) = a_(dofs_[i], dofs_[k]);
      rows_ = 0;
    }
    const int mc = rows_;

    // projected Gauss-Seidel; v = W p + qd+ (the joints' velocities after friction) is kept up to date. When
    // the constraints' own residual velocities (Bullet's contact error correction) cannot all be stopped, p is
    // not unique and the sweeps move it along W's null space without changing v: convergence is judged on v.
    const double bound = torque_ * h;
    for (int i = 0; i < nj; ++i) p_[i] = std::clamp(p_[i], -bound, bound);
    v_.noalias() = w_ * p_;
    v_ += b_;
    last_sweeps_ = 0;
    for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
      v_prev_ = v_;
      for (int i = 0; i < nj; ++i) {
        const double wii = w_(i, i);
        if (!(wii > kMinInverseInertia)) continue;  // the constraints hold this joint: friction does nothing
        const double pi = std::clamp(p_[i] - v_[i] / wii, -bound, bound);
        const double d = pi - p_[i];
        if (d == 0.0) continue;
        p_[i] = pi;
        v_ += w_.col(i) * d;
      }
      last_sweeps_ = sweep + 1;
      if ((v_ - v_prev_).cwiseAbs().maxCoeff() < kVelocityTolerance) break;
    }
    // the change of kinetic energy, 1/2 p^T W p + qd+^T p = 1/2 p^T (v + qd+), is never positive at the optimum;
    // should the sweeps stop early from a bad warm start, no friction beats friction that adds energy
    if (0.5 * p_.dot(v_ + b_) > 0.0) p_.setZero();

    // dv = A S^T p - A G^T lambda, lambda = (G A G^T)^-1 (G A S^T) p = L^-T Z p
    dv_.setZero();
    for (int i = 0; i < nj; ++i) dv_ += a_.col(dofs_[i]) * p_[i];
    if (mc > 0) {
      const int m = mc;
      for (int r = 0; r < m; ++r) lam_[r] = z_.row(r).dot(p_);
      for (int r = m - 1; r >= 0; --r) {  // L^T lambda = Z p
        double s = lam_[r];
        for (int k = r + 1; k < m; ++k) s -= l_(k, r) * lam_[k];
        lam_[r] = s / l_(r, r);
      }
      for (int r = 0; r < m; ++r) dv_ -= ag_.col(r) * lam_[r];
      // the contacts' share of the friction (the impulse -lambda along each row) joins Bullet's normal
      // impulses, which the contact monitor reads as the feet's loads
      for (int r = 0; r < m; ++r)
        if (g_[r].point) g_[r].point->m_appliedImpulse = std::max(0.0, g_[r].point->m_appliedImpulse - g_[r].sign * lam_[r]);
    }
    mb_->applyDeltaVeeMultiDof(dv_.data(), 1.0);
    last_rows_ = mc;
  }

  /// Friction impulses of the last step [N m s], in `dofs` order.
  const Eigen::VectorXd& impulses() const { return p_; }
  int lastRows() const { return last_rows_; }
  int lastSweeps() const { return last_sweeps_; }
  /// M and M^-1 of the last step (n x n; the base rows and columns are zero for a fixed base).
  const Eigen::MatrixXd& massMatrix() const { return m_; }
  const Eigen::MatrixXd& inverseMassMatrix() const { return a_; }

  /// Recomputes M and M^-1 for the multibody's current configuration.
  void computeInertia() {
    computeMassMatrix();
    computeInverseMass();
  }

 private:
  static constexpr int kMaxCols = 32;  ///< base + the longest chain of joints from it
  static constexpr int kMaxSweeps = 100;
  static constexpr double kVelocityTolerance = 1e-9;  ///< [rad/s] largest change of a joint velocity in a sweep
  static constexpr double kMinInverseInertia = 1e-9;  ///< [1/(kg m^2)]

  struct Link {
    std::vector<int> cols;  ///< generalised velocities the link's motion depends on: base, ancestors, own
    Eigen::Matrix<double, 6, kMaxCols> jac;  ///< (omega; v of the COM) in the world = jac * u[cols]
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  ///< link (COM principal) frame -> world
    Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< [m] world
    int group = 0;                                      ///< subtree of the base (groups_)
  };
  struct Row {
    const std::vector<int>* cols = nullptr;
    Eigen::Matrix<double, 1, kMaxCols> coef;
    btManifoldPoint* point = nullptr;  ///< the normal row of a contact point: its Bullet contact
    double sign = 0.0;                 ///< +1: the robot is the manifold's body A (the normal points at it)
  };

  static Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
  }
  static Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
  static Eigen::Matrix3d rotation(const btQuaternion& world_to_local) {
    const btQuaternion q = world_to_local.inverse();
    return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  }

  /// Adds J^T diag(R I R^T, m 1) J of one body (lower triangle of M; `cols` ascending).
  void addBody(const std::vector<int>& cols, const Eigen::Matrix<double, 6, kMaxCols>& jac, double mass,
               const Eigen::Matrix3d& rot, const btVector3& inertia) {
    const Eigen::Matrix3d iw = rot * Eigen::Vector3d(inertia.x(), inertia.y(), inertia.z()).asDiagonal() * rot.transpose();
    const int c = static_cast<int>(cols.size());
    Eigen::Matrix<double, 6, kMaxCols> k;
    for (int j = 0; j < c; ++j) {
      k.col(j).head<3>() = iw * jac.col(j).head<3>();
      k.col(j).tail<3>() = mass * jac.col(j).tail<3>();
    }
    for (int r = 0; r < c; ++r)
      for (int s = 0; s <= r; ++s) m_(cols[r], cols[s]) += jac.col(r).dot(k.col(s));
  }

  void computeMassMatrix() {
    const btMultiBody& mb = *mb_;
    m_.setZero();
    const btQuaternion base_w2l = mb.getWorldToBaseRot();
    const Eigen::Vector3d base_com = eig(mb.getBasePos());
    if (base0_ == 0) {
      Eigen::Matrix<double, 6, kMaxCols> j = Eigen::Matrix<double, 6, kMaxCols>::Zero();
      j.leftCols<6>().setIdentity();
      addBody(base_cols_, j, mb.getBaseMass(), rotation(base_w2l), mb.getBaseInertia());
    }
    const int nl = mb.getNumLinks();
    w2l_.resize(nl);
    for (int i = 0; i < nl; ++i) {
      const int parent = mb.getParent(i);
      Link& lk = links_[i];
      w2l_[i] = mb.getParentToLocalRot(i) * (parent >= 0 ? w2l_[parent] : base_w2l);
      lk.rot = rotation(w2l_[i]);
      const Eigen::Vector3d parent_com = parent >= 0 ? links_[parent].com : base_com;
      lk.com = parent_com + lk.rot * eig(mb.getRVector(i));  // getRVector: parent COM -> COM in the link frame
      const int c = static_cast<int>(lk.cols.size()) - 1;
      const Eigen::Matrix3d rx = skew(lk.com - parent_com);
      if (parent >= 0) {  // omega_i = omega_p + ..., v_i = v_p + omega_p x r + ...
        const auto& pj = links_[parent].jac;
        for (int j = 0; j < c; ++j) {
          lk.jac.col(j).head<3>() = pj.col(j).head<3>();
          lk.jac.col(j).tail<3>() = pj.col(j).tail<3>() - rx * pj.col(j).head<3>();
        }
      } else if (c > 0) {  // the floating base's own columns: omega_b, v_b
        lk.jac.leftCols<6>().setZero();
        lk.jac.block<3, 3>(0, 0).setIdentity();
        lk.jac.block<3, 3>(3, 0) = -rx;
        lk.jac.block<3, 3>(3, 3).setIdentity();
      }
      const auto& l = mb.getLink(i);
      lk.jac.col(c).head<3>() = lk.rot * eig(l.getAxisTop(0));     // rotation axis (0 for prismatic)
      lk.jac.col(c).tail<3>() = lk.rot * eig(l.getAxisBottom(0));  // COM velocity per unit joint rate
      addBody(lk.cols, lk.jac, mb.getLinkMass(i), lk.rot, mb.getLinkInertia(i));
    }
    for (int r = 0; r < n_; ++r)
      for (int s = r + 1; s < n_; ++s) m_(r, s) = m_(s, r);
  }

  /// In-place Cholesky of the k x k matrix at `a` (column-major, leading dimension ld); returns false if not
  /// positive definite.
  static bool cholesky(double* a, int k, int ld) {
    for (int j = 0; j < k; ++j) {
      double d = a[j + j * ld];
      for (int q = 0; q < j; ++q) d -= a[j + q * ld] * a[j + q * ld];
      if (!(d > 0.0)) return false;
      d = std::sqrt(d);
      a[j + j * ld] = d;
      for (int i = j + 1; i < k; ++i) {
        double s = a[i + j * ld];
        for (int q = 0; q < j; ++q) s -= a[i + q * ld] * a[j + q * ld];
        a[i + j * ld] = s / d;
      }
    }
    return true;
  }

  void computeInverseMass() {
    a_.setZero();
    Eigen::Matrix<double, 6, 6> schur = m_.topLeftCorner<6, 6>();
    const bool floating = base0_ == 0;
    for (const auto& g : groups_) {
      const int k = static_cast<int>(g.size());
      Eigen::Matrix<double, kMaxCols, kMaxCols> l;
      for (int r = 0; r < k; ++r)
        for (int s = 0; s < k; ++s) l(r, s) = m_(g[r], g[s]);
      if (!cholesky(l.data(), k, kMaxCols))
        throw std::domain_error("implicit joint friction: the mass matrix is not positive definite (non-finite state?)");
      // inverse of the block: L^-T L^-1, column by column
      Eigen::Matrix<double, kMaxCols, kMaxCols> inv;
      for (int c = 0; c < k; ++c) {
        double* x = inv.col(c).data();
        for (int r = 0; r < k; ++r) {  // L y = e_c
          double s = r == c ? 1.0 : 0.0;
          for (int q = 0; q < r; ++q) s -= l(r, q) * x[q];
          x[r] = s / l(r, r);
        }
        for (int r = k - 1; r >= 0; --r) {  // L^T x = y
          double s = x[r];
          for (int q = r + 1; q < k; ++q) s -= l(q, r) * x[q];
          x[r] = s / l(r, r);
        }
      }
      for (int r = 0; r < k; ++r)
        for (int s = 0; s < k; ++s) a_(g[r], g[s]) = inv(r, s);
      if (floating) {
        // T_g = M_gg^-1 M_gb; S -= M_bg T_g
        for (int r = 0; r < k; ++r)
          for (int b = 0; b < 6; ++b) {
            double s = 0.0;
            for (int q = 0; q < k; ++q) s += inv(r, q) * m_(g[q], b);
            t_(g[r], b) = s;
          }
        for (int b1 = 0; b1 < 6; ++b1)
          for (int b2 = 0; b2 < 6; ++b2) {
            double s = 0.0;
            for (int q = 0; q < k; ++q) s += m_(b1, g[q]) * t_(g[q], b2);
            schur(b1, b2) -= s;
          }
      }
    }
    if (!floating) return;
    Eigen::Matrix<double, 6, 6> abb = Eigen::Matrix<double, 6, 6>::Identity();
    if (!cholesky(schur.data(), 6, 6))
      throw std::domain_error("implicit joint friction: the base inertia is not positive definite (non-finite state?)");
    for (int c = 0; c < 6; ++c) {
      double* x = abb.col(c).data();
      for (int r = 0; r < 6; ++r) {
        double s = x[r];
        for (int q = 0; q < r; ++q) s -= schur(r, q) * x[q];
        x[r] = s / schur(r, r);
      }
      for (int r = 5; r >= 0; --r) {
        double s = x[r];
        for (int q = r + 1; q < 6; ++q) s -= schur(q, r) * x[q];
        x[r] = s / schur(r, r);
      }
    }
    a_.topLeftCorner<6, 6>() = abb;
    const int nj = n_ - 6;
    ta_.bottomRows(nj).noalias() = t_.bottomRows(nj).lazyProduct(abb);
    a_.bottomLeftCorner(nj, 6) = -ta_.bottomRows(nj);
    a_.topRightCorner(6, nj) = -ta_.bottomRows(nj).transpose();
    for (int c = 6; c < n_; ++c)
      for (int r = c; r < n_; ++r) {
        const double v = a_(r, c) + ta_.row(r).dot(t_.row(c));
        a_(r, c) = v;
        a_(c, r) = v;
      }
  }

  void reserveRows(int cap) {
    if (cap <= static_cast<int>(g_.size())) return;
    g_.resize(cap);
    ag_.conservativeResize(n_, cap);
    l_.resize(cap, cap);
    z_.resize(cap, static_cast<Eigen::Index>(dofs_.size()));
    lam_.resize(cap);
  }

  Row& nextRow() {
    if (rows_ == static_cast<int>(g_.size())) reserveRows(2 * rows_);
    return g_[rows_++];
  }

  void collectRows() {
    rows_ = 0;
    for (size_t l = 0; l < limits_.size(); ++l) {
      btMultiBodyJointLimitConstraint* limit = limits_[l].first;
      if (limit->getAppliedImpulse(0) == 0.0 && limit->getAppliedImpulse(1) == 0.0) continue;
      Row& row = nextRow();
      row.cols = &limit_cols_[l];
      row.coef(0) = 1.0;
      row.point = nullptr;
    }
    const int nm = dispatcher_->getNumManifolds();
    for (int k = 0; k < nm; ++k) {
      btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(k);
      const auto* c0 = btMultiBodyLinkCollider::upcast(man->getBody0());
      const auto* c1 = btMultiBodyLinkCollider::upcast(man->getBody1());
      const bool robot0 = c0 && c0->m_multiBody == mb_, robot1 = c1 && c1->m_multiBody == mb_;
      if (robot0 == robot1) continue;  // not this robot, or robot-robot (self-collision is off)
      const int link = (robot0 ? c0 : c1)->m_link;
      if (link < 0 && base0_ == 6) continue;  // a contact on a fixed base moves nothing
      for (int q = 0; q < man->getNumContacts(); ++q) {
        btManifoldPoint& cp = man->getContactPoint(q);
        if (!(cp.getAppliedImpulse() > 0.0)) continue;
        const Eigen::Vector3d point = eig(robot0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
        btVector3 t1, t2;
        btPlaneSpace1(cp.m_normalWorldOnB, t1, t2);
        const Eigen::Vector3d dirs[3] = {eig(cp.m_normalWorldOnB), eig(t1), eig(t2)};
        for (const auto& d : dirs) {
          Row& row = nextRow();
          row.point = &d == &dirs[0] ? &cp : nullptr;
          row.sign = robot0 ? 1.0 : -1.0;
          if (link >= 0) {
            const Link& lk = links_[link];
            row.cols = &lk.cols;
            // d . (v + omega x r) = d . v + (r x d) . omega
            const Eigen::Vector3d rd = (point - lk.com).cross(d);
            for (size_t j = 0; j < lk.cols.size(); ++j)
              row.coef(static_cast<Eigen::Index>(j)) = d.dot(lk.jac.col(j).tail<3>()) + rd.dot(lk.jac.col(j).head<3>());
          } else {
            row.cols = &base_cols_;
            const Eigen::Vector3d rd = (point - eig(mb_->getBasePos())).cross(d);
            row.coef.head<6>() << rd.transpose(), d.transpose();
          }
        }
      }
    }
  }

  /// W -= Z^T Z with G A G^T = L L^T and Z = L^-1 (G A S^T); keeps A G^T, L and Z for the velocity update.
  /// False if G A G^T is not positive definite even regularised.
  bool projectOutConstraints(int m, int nj) {
    for (int r = 0; r < m; ++r) {  // A G^T from G's nonzeros
      const Row& row = g_[r];
      auto col = ag_.col(r);
      col.setZero();
      for (size_t k = 0; k < row.cols->size(); ++k) col += a_.col((*row.cols)[k]) * row.coef(static_cast<Eigen::Index>(k));
    }
    // a tiny regularisation: the points of one foot, or a limit and a contact, can be dependent; more if needed
    bool factored = false;
    for (double reg : {1e-10, 1e-6, 1e-2}) {
      double dmax = 0.0;
      for (int r = 0; r < m; ++r) {
        const Row& row = g_[r];
        for (int c = 0; c <= r; ++c) {
          double v = 0.0;
          for (size_t k = 0; k < row.cols->size(); ++k)
            v += row.coef(static_cast<Eigen::Index>(k)) * ag_((*row.cols)[k], c);
          l_(r, c) = v;
        }
        dmax = std::max(dmax, l_(r, r));
      }
      for (int r = 0; r < m; ++r) l_(r, r) += reg * dmax + 1e-300;
      if ((factored = cholesky(l_.data(), m, static_cast<int>(l_.rows())))) break;
    }
    if (!factored) return false;
    for (int i = 0; i < nj; ++i) {  // Z = L^-1 (G A S^T): column i is row dofs_[i] of A G^T
      for (int r = 0; r < m; ++r) {
        double s = ag_(dofs_[i], r);
        for (int q = 0; q < r; ++q) s -= l_(r, q) * z_(q, i);
        z_(r, i) = s / l_(r, r);
      }
    }
    for (int c = 0; c < nj; ++c)
      for (int r = c; r < nj; ++r) {
        const double v = w_(r, c) - z_.col(r).head(m).dot(z_.col(c).head(m));
        w_(r, c) = v;
        w_(c, r) = v;
      }
    return true;
  }

  btMultiBody* mb_ = nullptr;
  btDispatcher* dispatcher_ = nullptr;
  std::vector<int> dofs_;  ///< velocity index of each joint with friction
  std::vector<std::pair<btMultiBodyJointLimitConstraint*, int>> limits_;  ///< limit, its velocity index
  std::vector<std::vector<int>> limit_cols_;                             ///< {velocity index} of each limit
  std::vector<Link> links_;
  std::vector<std::vector<int>> groups_;  ///< velocity indices of the joints of each subtree of the base
  std::vector<int> base_cols_ = {0, 1, 2, 3, 4, 5};
  btAlignedObjectArray<btQuaternion> w2l_;
  std::vector<Row> g_;
  double torque_ = 0.0;
  int n_ = 0, base0_ = 0, rows_ = 0, last_rows_ = 0, last_sweeps_ = 0;
  Eigen::MatrixXd m_, a_, w_, ag_, l_, z_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> t_, ta_;
  Eigen::VectorXd p_, b_, v_, v_prev_, dv_, lam_;
};

}  // namespace detail
}  // namespace hexapod_sim
