// The fake arm's rigid-body plant (jaco_teach.kinova.plant.ArmPlant): the 1 kHz substep loop of the
// lockstep simulation, which in numpy cost a third of every simulated second. Same equations, same
// order of operations as the numpy reference kept in tests/plant_reference.py (held to it in
// tests/test_ext_plant.py): position joints follow their actuator's bounded position loop, torque joints
// integrate M(q) qdd + C(q, qd) qd + g(q) = tau_motor + tau_ext - friction (semi-implicit Euler, viscous
// friction implicit, stick-slip Coulomb friction), model terms held for model_every substeps.
// Units: rad, rad/s, rad/s^2, N m, s; joint space of the chain.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <vector>

#include "arm_model.hpp"

namespace jaco {

struct PlantParams {
  std::array<double, 6> lower{}, upper{};        // hard stops, rad (+-inf where there is none)
  std::array<double, 6> vmax{}, amax{};          // position loop bounds, rad/s and rad/s^2
  std::array<double, 6> f_static{}, f_coulomb{};  // break-away and Coulomb friction, N m
  std::array<double, 6> f_viscous{};             // N m s/rad
  double stick_velocity = 1e-3;                  // rad/s below which a joint is at rest for stiction
  double kpos = 50.0;                            // position loop bandwidth, 1/s
  double dt = 1e-3;                              // substep, s
  int model_every = 1;                           // substeps between model evaluations
};

// Six joints; the state is public and laid out as plain arrays so that Python can view it in place.
class Plant {
 public:
  static constexpr int kDof = 6;
  // model must outlive the plant (the binding keeps it alive).
  Plant(const ArmModel* model, const PlantParams& params, const std::array<double, 6>& q0);

  // Advance n substeps; returns the joints (0-based, each once) that hit a hard stop meanwhile.
  std::vector<int> step(int n);
  // Re-evaluate M(q), g(q) and g + C(q, qd) qd now.
  void refresh();

  double q[kDof]{}, qd[kDof]{}, q_target[kDof]{}, ff_velocity[kDof]{}, ff_until[kDof]{};
  double tau_motor[kDof]{}, tau_ext[kDof]{}, tau_joint[kDof]{}, g[kDof]{};
  bool torque_joint[kDof]{};
  double t = 0.0;   // plant time, s
  long n = 0;       // substeps taken

  const PlantParams& params() const { return p_; }

 private:
  const ArmModel* model_;
  PlantParams p_;
  Eigen::Matrix<double, 6, 6> M_;
  double bias_[kDof]{};
};

}  // namespace jaco
