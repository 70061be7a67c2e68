// Kinematics and dynamics of a serial arm given as URDF segments (the Jaco2 j2n6s300 in practice).
// Units: metres, radians, kilograms, N m; every pose is in the chain's base frame.
#pragma once

#include <Eigen/Dense>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace jaco {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// One URDF joint and the link it carries, as parsed on the Python side.
struct SegmentSpec {
  std::string link;         // child link name
  std::string joint;        // joint name
  bool movable = false;     // revolute/continuous (true) or fixed (false)
  Vec3 xyz = Vec3::Zero();  // joint origin in the parent link frame, m
  Vec3 rpy = Vec3::Zero();  // joint origin rotation (URDF roll-pitch-yaw), rad
  Vec3 axis = Vec3::UnitZ();
  double mass = 0.0;        // kg
  Vec3 com = Vec3::Zero();  // centre of mass in the child link frame, m
  std::array<double, 6> inertia{};  // ixx ixy ixz iyy iyz izz about the COM, kg m^2
  bool limited = false;
  double lower = 0.0, upper = 0.0;  // rad, when limited
};

struct IkResult {
  Vec q;
  bool ok = false;
  int iterations = 0;
  int restarts = 0;
  double pos_error = 0.0;  // m, infinity norm
  double rot_error = 0.0;  // rad, infinity norm of the angle-axis error
};

// Owns the KDL chain together with its solvers (KDL solvers keep a reference to the chain, so the
// chain must live exactly as long as they do and never move): hence the non-copyable class.
class ArmModel {
 public:
  ArmModel(const std::vector<SegmentSpec>& segments, double payload_kg, const Vec3& gravity);
  ArmModel(const ArmModel&) = delete;
  ArmModel& operator=(const ArmModel&) = delete;

  int dof() const { return dof_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<std::string>& link_names() const { return link_names_; }
  const Vec& lower() const { return lower_; }
  const Vec& upper() const { return upper_; }
  const std::vector<bool>& limited() const { return limited_; }

  // Pose of the chain tip (end effector), or of the named link's frame.
  Mat4 fk(const Vec& q) const;
  // Tip position and rotation for q[0..dof) (no allocation: the batch path's kernel).
  void fk_tip(const double* q, Mat3& r, Vec3& p) const { fk_raw(q, static_cast<int>(steps_.size()), r, p); }
  Mat4 fk_link(const Vec& q, const std::string& link) const;
  // Tip pose and 6xdof geometric Jacobian (rows vx vy vz wx wy wz) in one pass, own Eigen code.
  void fk_jacobian(const Vec& q, Mat4& pose, Eigen::Matrix<double, 6, Eigen::Dynamic>& jac) const;
  // Same quantities through KDL's solvers (kept as the reference the fast path is tested against).
  Mat4 fk_kdl(const Vec& q) const;
  Mat jacobian_kdl(const Vec& q) const;

  Vec gravity(const Vec& q) const;
  Mat mass_matrix(const Vec& q) const;
  Vec coriolis(const Vec& q, const Vec& qd) const;
  Vec forward_dynamics(const Vec& q, const Vec& qd, const Vec& tau) const;

  IkResult ik(const Mat4& target, const Vec& seed, double tol, double timeout_s,
              unsigned long long rng_seed, int max_iterations_per_try) const;

 private:
  struct Step {            // the fast path's view of one segment: T = origin * Rot(axis, q)
    Mat3 rot;              // origin rotation
    Vec3 pos;              // origin translation
    Vec3 axis;
    bool z_axis = false;   // axis == +z: rotate two columns instead of a full matrix product
    int q_index = -1;      // -1 for fixed segments
  };
  // Pose of the frame after the first `upto` segments.
  void fk_raw(const double* q, int upto, Mat3& r, Vec3& p) const;

  KDL::Chain chain_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_solver_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_solver_;
  std::unique_ptr<KDL::ChainDynParam> dyn_solver_;
  std::vector<Step> steps_;
  std::map<std::string, int> link_index_;  // link -> number of segments up to and including it
  std::vector<std::string> joint_names_, link_names_;
  std::vector<bool> limited_;
  Vec lower_, upper_;
  int dof_ = 0;
};

}  // namespace jaco
