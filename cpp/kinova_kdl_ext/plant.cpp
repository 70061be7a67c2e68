// See plant.hpp. Every step mirrors a line of the numpy reference (tests/plant_reference.py) in the same
// order, so the two agree to rounding; np.sign and the masks' semantics are spelled out where they matter.
#include "plant.hpp"

#include <algorithm>
#include <cmath>

namespace jaco {

namespace {
inline double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }  // np.sign, 0 at 0
inline double clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }
}  // namespace

Plant::Plant(const ArmModel* model, const PlantParams& params, const std::array<double, 6>& q0)
    : model_(model), p_(params) {
  for (int j = 0; j < kDof; ++j) {
    q[j] = q0[j];
    q_target[j] = q0[j];
  }
  refresh();
}

void Plant::refresh() {
  Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(q, kDof);
  Eigen::VectorXd qdv = Eigen::Map<const Eigen::VectorXd>(qd, kDof);
  M_ = model_->mass_matrix(qv);
  const Eigen::VectorXd gv = model_->gravity(qv);
  const Eigen::VectorXd cv = model_->coriolis(qv, qdv);
  for (int j = 0; j < kDof; ++j) {
    g[j] = gv[j];
    bias_[j] = gv[j] + cv[j];
  }
}

std::vector<int> Plant::step(int n_steps) {
  std::vector<int> hits;
  const double dt = p_.dt;
  for (int s = 0; s < n_steps; ++s) {
    if (n % p_.model_every == 0) refresh();
    ++n;
    t += dt;
    double qd_old[kDof], qdd[kDof] = {0, 0, 0, 0, 0, 0};
    bool any_pos = false, any_torque = false;
    for (int j = 0; j < kDof; ++j) {
      qd_old[j] = qd[j];
      any_pos |= !torque_joint[j];
      any_torque |= torque_joint[j];
    }
    if (any_pos) {
      // position loop: feedforward of the command stream's speed plus a correction on the error whose
      // braking-distance bound sqrt(2 a |e|) keeps the acceleration limit from overshooting
      for (int j = 0; j < kDof; ++j) {
        if (torque_joint[j]) continue;
        const double e = q_target[j] - q[j];
        const double ff = t < ff_until[j] ? ff_velocity[j] : 0.0;
        const double corr = std::min(p_.kpos * std::abs(e), std::sqrt(2.0 * p_.amax[j] * std::abs(e)));
        const double v_des = clamp(ff + sgn(e) * corr, -p_.vmax[j], p_.vmax[j]);
        const double amax_dt = p_.amax[j] * dt;
        const double dv = clamp(v_des - qd[j], -amax_dt, amax_dt);
        qdd[j] = dv / dt;
      }
    }
    if (any_torque) {
      double tau[kDof];
      bool resting[kDof], stuck[kDof], moving[kDof];
      int idx[kDof], m = 0;
      for (int i = 0; i < kDof; ++i) {
        tau[i] = tau_motor[i] + tau_ext[i] - bias_[i] - p_.f_viscous[i] * qd[i];
        // coupling from accelerating position joints
        double c = 0.0;
        for (int k = 0; k < kDof; ++k) {
          if (!torque_joint[k]) c += M_(i, k) * qdd[k];
        }
        tau[i] -= c;
        resting[i] = std::abs(qd[i]) < p_.stick_velocity;
        stuck[i] = torque_joint[i] && resting[i] && std::abs(tau[i]) <= p_.f_static[i];
        moving[i] = torque_joint[i] && !stuck[i];
        if (moving[i]) idx[m++] = i;
      }
      if (m > 0) {
        // viscous friction implicit: (M + dt B) qdd = f stays stable for the light wrist
        Eigen::MatrixXd A(m, m);
        Eigen::VectorXd f(m);
        for (int a = 0; a < m; ++a) {
          const int i = idx[a];
          const double direction = resting[i] ? sgn(tau[i]) : sgn(qd[i]);
          f[a] = tau[i] - p_.f_coulomb[i] * direction;
          for (int b = 0; b < m; ++b) A(a, b) = M_(i, idx[b]);
          A(a, a) += p_.f_viscous[i] * dt;
        }
        const Eigen::VectorXd x = A.partialPivLu().solve(f);
        for (int a = 0; a < m; ++a) qdd[idx[a]] = x[a];
      }
      for (int i = 0; i < kDof; ++i) {
        if (stuck[i]) {
          qdd[i] = 0.0;
          qd[i] = 0.0;
        }
      }
    }
    bool any_out = false;
    for (int j = 0; j < kDof; ++j) {
      qd[j] += qdd[j] * dt;
      // friction cannot reverse a torque joint's motion within one step: stop at zero instead
      if (torque_joint[j] && qd_old[j] != 0.0 && sgn(qd[j]) != sgn(qd_old[j])) qd[j] = 0.0;
      q[j] += qd[j] * dt;
      any_out |= q[j] < p_.lower[j] || q[j] > p_.upper[j];
    }
    if (any_out) {
      for (int j = 0; j < kDof; ++j) {
        if (q[j] < p_.lower[j] || q[j] > p_.upper[j]) {
          q[j] = clamp(q[j], p_.lower[j], p_.upper[j]);
          qd[j] = 0.0;
          if (std::find(hits.begin(), hits.end(), j) == hits.end()) hits.push_back(j);
        }
      }
    }
  }
  // joint torque sensors: in torque mode the motor torque, in position mode what the position loop must
  // give to hold and move the arm
  for (int j = 0; j < kDof; ++j) tau_joint[j] = torque_joint[j] ? tau_motor[j] : g[j];
  return hits;
}

}  // namespace jaco
