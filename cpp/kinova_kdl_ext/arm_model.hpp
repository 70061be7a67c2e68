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
  // Tip position and rotation for q[0..dof) (no allocation; the batch kernels' scalar path).
  void fk_tip(const double* q, Mat3& r, Vec3& p) const { fk_raw(q, static_cast<int>(steps_.size()), r, p); }
  // True when every one of the n x dof angles q is within the vector sincos's range (so finite: a
  // NaN or infinity is not); the batch kernels' vector path needs it. One branch-free pass.
  bool batch_in_range(const double* q, long n) const;
  // Batch FK over n configurations q (n x dof, row-major), SIMD across configurations where the CPU
  // allows (fk_batch.cpp): tip positions pos (n x 3) m and rotations rot (n x 3 x 3), both row-major.
  // in_range is batch_in_range(q, n), for a caller that has it already (the bindings screen with it).
  void fk_batch(const double* q, long n, double* pos, double* rot) const { fk_batch(q, n, pos, rot, batch_in_range(q, n)); }
  void fk_batch(const double* q, long n, double* pos, double* rot, bool in_range) const;
  // Base-frame positions out (n x 3) m of a point (m) fixed in the tip frame.
  void point_batch(const double* q, long n, const Vec3& point, double* out) const {
    point_batch(q, n, point, out, batch_in_range(q, n));
  }
  void point_batch(const double* q, long n, const Vec3& point, double* out, bool in_range) const;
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

  // IK to a pose (ik.cpp): from seed, then seeded random restarts until the error is within tol
  // (m and rad, each component), timeout_s passes, or max_restarts restarts were made (< 0: no limit).
  IkResult ik(const Mat4& target, const Vec& seed, double tol, double timeout_s, unsigned long long rng_seed,
              int max_iterations_per_try, long max_restarts = -1) const;

  // The fast paths' view of one segment: T = origin * Rot(axis, q). An origin rotation by multiples
  // of 90 degrees is a signed permutation, whose other entries are the rounding of sin(k pi / 2)
  // (1.2e-16 for k = 2) and zero in the exact model: the fast paths then take it as exact
  // (R * rot moves and negates columns, no products), which changes a pose by under 1e-15 from KDL's.
  struct Step {
    Mat3 rot;              // origin rotation (exactly the signed permutation when perm >= 0)
    Vec3 pos;              // origin translation
    Vec3 axis;
    bool z_axis = false;   // axis == +z: rotate two columns instead of a full matrix product
    int q_index = -1;      // -1 for fixed segments
    int perm = -1;         // row i of rot is perm_sign[i] at column kPerms[perm][i]; -1: dense
    double perm_sign[3] = {1.0, 1.0, 1.0};
  };
  // The six permutations of (0, 1, 2), as Step::perm numbers them.
  static constexpr int kPerms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  // R * rot for a step's origin rotation (the permutation when there is one).
  static Mat3 times_origin(const Mat3& r, const Step& s) {
    if (s.perm < 0) return r * s.rot;
    Mat3 out;
    for (int i = 0; i < 3; ++i) out.col(kPerms[s.perm][i]) = s.perm_sign[i] * r.col(i);
    return out;
  }
  const std::vector<Step>& steps() const { return steps_; }
  // A segment as the batch kernels read it (fk_batch.cpp): x <- origin.R (Rot(axis, q) x) + origin.p.
  // Rot(a, q) = a0 + cos(q) ac + sin(q) as (a0 = a a^T, ac = I - a a^T, as = [a]x) unless the axis is
  // z. origin.R is held as P Ra(alpha): a signed permutation P (row r picks entry perm_cols[r], times
  // perm_sign[r]) after a rotation about coordinate axis elem_axis by alpha (cos, sin in elem_cs), or
  // none (elem_axis = -1); when it has no such form, as the dense rot (row-major, dense = true).
  struct BatchOp {
    double rot[9];
    double pos[3];
    double a0[9], ac[9], as[9];
    int perm_cols[3];
    double perm_sign[3];
    int elem_axis;
    double elem_cs[2];
    bool dense;
    int q_index;
    bool z_axis;
  };

 private:
  // Pose of the frame after the first `upto` segments.
  void fk_raw(const double* q, int upto, Mat3& r, Vec3& p) const;
  static std::vector<BatchOp> make_batch_ops(const std::vector<Step>& steps);
  // Step::perm and perm_sign of an origin rotation whose entries are all within 1e-15 of 0 or +-1.
  static int signed_permutation(const Mat3& rot, double sign[3]);

  KDL::Chain chain_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_solver_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_solver_;
  std::unique_ptr<KDL::ChainDynParam> dyn_solver_;
  std::vector<Step> steps_;
  std::vector<BatchOp> batch_ops_;  // from steps_, made once (make_batch_ops)
  std::map<std::string, int> link_index_;  // link -> number of segments up to and including it
  std::vector<std::string> joint_names_, link_names_;
  std::vector<bool> limited_;
  Vec lower_, upper_;
  int dof_ = 0;
};

}  // namespace jaco
