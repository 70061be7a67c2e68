#include "arm_model.hpp"

#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <stdexcept>

namespace jaco {
namespace {

KDL::Frame to_kdl(const Vec3& xyz, const Vec3& rpy) {
  return KDL::Frame(KDL::Rotation::RPY(rpy.x(), rpy.y(), rpy.z()), KDL::Vector(xyz.x(), xyz.y(), xyz.z()));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

Mat4 to_mat4(const KDL::Frame& f) { return to_eigen(f).matrix(); }

KDL::JntArray to_jnt(const Vec& q) {
  KDL::JntArray j(q.size());
  j.data = q;
  return j;
}

}  // namespace

ArmModel::ArmModel(const std::vector<SegmentSpec>& segments, double payload_kg, const Vec3& gravity) {
  if (segments.empty()) throw std::invalid_argument("segments: the chain has no segment");
  if (!(payload_kg >= 0.0) || !std::isfinite(payload_kg)) {
    throw std::invalid_argument("payload: must be a finite mass >= 0 kg");
  }
  for (const auto& s : segments) {
    KDL::Frame origin = to_kdl(s.xyz, s.rpy);
    // URDF inertia is about the COM in the child frame, which is also KDL's segment tip frame here.
    KDL::RotationalInertia rot_inertia(s.inertia[0], s.inertia[3], s.inertia[5], s.inertia[1], s.inertia[2],
                                       s.inertia[4]);
    KDL::RigidBodyInertia inertia(s.mass, KDL::Vector(s.com.x(), s.com.y(), s.com.z()), rot_inertia);
    Step step;
    const Eigen::Isometry3d o = to_eigen(origin);
    step.rot = o.linear();
    step.pos = o.translation();
    step.axis = s.axis.normalized();
    step.z_axis = (step.axis - Vec3::UnitZ()).norm() < 1e-15;
    step.perm = signed_permutation(step.rot, step.perm_sign);
    if (step.perm >= 0) {
      step.rot.setZero();
      for (int i = 0; i < 3; ++i) step.rot(i, kPerms[step.perm][i]) = step.perm_sign[i];
    }
    if (s.movable) {
      // As kdl_parser does: the joint sits at the origin with its axis expressed in the parent frame,
      // so that the segment's pose is origin * Rot(axis, q) and its tip frame is the child link frame.
      KDL::Vector ax(step.axis.x(), step.axis.y(), step.axis.z());
      KDL::Joint joint(s.joint, origin.p, origin.M * ax, KDL::Joint::RotAxis);
      chain_.addSegment(KDL::Segment(s.link, joint, origin, inertia));
      step.q_index = dof_++;
      joint_names_.push_back(s.joint);
      limited_.push_back(s.limited);
      lower_.conservativeResize(dof_);
      upper_.conservativeResize(dof_);
      lower_(dof_ - 1) = s.limited ? s.lower : -std::numeric_limits<double>::infinity();
      upper_(dof_ - 1) = s.limited ? s.upper : std::numeric_limits<double>::infinity();
      if (s.limited && !(s.lower < s.upper)) {
        throw std::invalid_argument("segments: joint " + s.joint + " has lower >= upper");
      }
    } else {
      chain_.addSegment(KDL::Segment(s.link, KDL::Joint(s.joint, KDL::Joint::None), origin, inertia));
      step.q_index = -1;
    }
    steps_.push_back(step);
    link_names_.push_back(s.link);
    link_index_[s.link] = static_cast<int>(chain_.getNrOfSegments());
  }
  if (dof_ == 0) throw std::invalid_argument("segments: the chain has no movable joint");
  if (payload_kg > 0.0) {
    // A point mass at the tip frame's origin; a fixed segment so that M, C and g all see it.
    KDL::RigidBodyInertia pay(payload_kg, KDL::Vector::Zero(), KDL::RotationalInertia::Zero());
    chain_.addSegment(KDL::Segment("payload", KDL::Joint("payload_fixed", KDL::Joint::None), KDL::Frame::Identity(), pay));
  }
  batch_ops_ = make_batch_ops(steps_);
  fk_solver_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_);
  jac_solver_ = std::make_unique<KDL::ChainJntToJacSolver>(chain_);
  dyn_solver_ = std::make_unique<KDL::ChainDynParam>(chain_, KDL::Vector(gravity.x(), gravity.y(), gravity.z()));
}

namespace {

// R <- R * Rot(axis, angle); for the z axis only two columns change.
inline void rotate_by(Mat3& r, const Vec3& axis, bool z_axis, double angle) {
  double s, c;
  sincos(angle, &s, &c);
  if (z_axis) {
    const Vec3 c0 = r.col(0), c1 = r.col(1);
    r.col(0) = c * c0 + s * c1;
    r.col(1) = c * c1 - s * c0;
  } else {
    r = r * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  }
}

Mat4 compose(const Mat3& r, const Vec3& p) {
  Mat4 t = Mat4::Identity();
  t.block<3, 3>(0, 0) = r;
  t.block<3, 1>(0, 3) = p;
  return t;
}

}  // namespace

void ArmModel::fk_raw(const double* q, int upto, Mat3& r, Vec3& p) const {
  r.setIdentity();
  p.setZero();
  for (int i = 0; i < upto; ++i) {
    const Step& s = steps_[i];
    p += r * s.pos;
    r = times_origin(r, s);
    if (s.q_index >= 0) rotate_by(r, s.axis, s.z_axis, q[s.q_index]);
  }
}

Mat4 ArmModel::fk(const Vec& q) const {
  Mat3 r;
  Vec3 p;
  fk_raw(q.data(), static_cast<int>(steps_.size()), r, p);
  return compose(r, p);
}

Mat4 ArmModel::fk_link(const Vec& q, const std::string& link) const {
  auto it = link_index_.find(link);
  if (it == link_index_.end()) throw std::invalid_argument("link: unknown link '" + link + "'");
  Mat3 r;
  Vec3 p;
  fk_raw(q.data(), it->second, r, p);
  return compose(r, p);
}

void ArmModel::fk_jacobian(const Vec& q, Mat4& pose, Eigen::Matrix<double, 6, Eigen::Dynamic>& jac) const {
  // One forward pass keeps every joint's axis and origin in the base frame; the geometric Jacobian
  // column of a revolute joint is [a x (p_tip - o); a].
  Mat3 r = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes(3, dof_), origins(3, dof_);
  for (const Step& s : steps_) {
    p += r * s.pos;
    r = times_origin(r, s);
    if (s.q_index >= 0) {
      axes.col(s.q_index) = r * s.axis;
      origins.col(s.q_index) = p;
      rotate_by(r, s.axis, s.z_axis, q(s.q_index));
    }
  }
  pose = compose(r, p);
  jac.resize(6, dof_);
  for (int i = 0; i < dof_; ++i) {
    const Vec3 a = axes.col(i);
    jac.block<3, 1>(0, i) = a.cross(p - origins.col(i));
    jac.block<3, 1>(3, i) = a;
  }
}

int ArmModel::signed_permutation(const Mat3& rot, double sign[3]) {
  constexpr double kSnap = 1e-15;
  int col[3];
  for (int r = 0; r < 3; ++r) {
    col[r] = -1;
    for (int c = 0; c < 3; ++c) {
      const double a = std::fabs(rot(r, c));
      if (std::fabs(a - 1.0) < kSnap) {
        if (col[r] >= 0) return -1;
        col[r] = c;
        sign[r] = rot(r, c) < 0 ? -1.0 : 1.0;
      } else if (a >= kSnap) {
        return -1;
      }
    }
    if (col[r] < 0) return -1;
  }
  for (int p = 0; p < 6; ++p) {
    if (kPerms[p][0] == col[0] && kPerms[p][1] == col[1] && kPerms[p][2] == col[2]) return p;
  }
  return -1;  // two rows pick the same column: not a rotation
}

Mat4 ArmModel::fk_kdl(const Vec& q) const {
  KDL::Frame f;
  // Up to the last arm segment: a payload segment adds no motion.
  if (fk_solver_->JntToCart(to_jnt(q), f, static_cast<int>(steps_.size())) < 0) {
    throw std::runtime_error("KDL forward kinematics failed");
  }
  return to_mat4(f);
}

Mat ArmModel::jacobian_kdl(const Vec& q) const {
  KDL::Jacobian j(dof_);
  if (jac_solver_->JntToJac(to_jnt(q), j) < 0) throw std::runtime_error("KDL Jacobian failed");
  return j.data;
}

Vec ArmModel::gravity(const Vec& q) const {
  KDL::JntArray g(dof_);
  if (dyn_solver_->JntToGravity(to_jnt(q), g) < 0) throw std::runtime_error("KDL gravity failed");
  return g.data;
}

Mat ArmModel::mass_matrix(const Vec& q) const {
  KDL::JntSpaceInertiaMatrix m(dof_);
  if (dyn_solver_->JntToMass(to_jnt(q), m) < 0) throw std::runtime_error("KDL mass matrix failed");
  return m.data;
}

Vec ArmModel::coriolis(const Vec& q, const Vec& qd) const {
  KDL::JntArray c(dof_);
  if (dyn_solver_->JntToCoriolis(to_jnt(q), to_jnt(qd), c) < 0) throw std::runtime_error("KDL Coriolis failed");
  return c.data;
}

Vec ArmModel::forward_dynamics(const Vec& q, const Vec& qd, const Vec& tau) const {
  const Mat m = mass_matrix(q);
  const Vec rhs = tau - coriolis(q, qd) - gravity(q);
  return m.ldlt().solve(rhs);
}

}  // namespace jaco
