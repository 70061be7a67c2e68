// Python bindings of jaco_teach.kinova_kdl_ext: argument checks (py_args.hpp) and the calls into the
// kernels, nothing else. The kernels live beside: arm_model.cpp (FK, Jacobian, dynamics), fk_batch.cpp
// (SIMD batch FK), ik.cpp, promp.cpp (basis, evaluation, sampling, fit). Every entry point raises
// ValueError naming the argument on bad input. Calls with enough work release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "arm_model.hpp"
#include "plant.hpp"
#include "promp.hpp"
#include "py_args.hpp"
#include "simd.hpp"
#include "timing.hpp"
#include "vec_math.hpp"

namespace py = pybind11;
using jaco::ArmModel;
using jaco::Plant;
using jaco::PrompKernel;
using jaco::RowMat;
using namespace jaco::py_args;

namespace {

// Below this many output values a call takes about as long as releasing and retaking the GIL.
constexpr py::ssize_t kReleaseGil = 20000;

void check_promp_args(long n_dof, long n_steps, double duration, double sigma, py::ssize_t w_size) {
  check_count(n_dof, "n_dof", 1);
  check_count(n_steps, "n_steps", 2);
  check_positive(duration, "duration");
  check_positive(sigma, "sigma");
  if (w_size % n_dof != 0 || w_size == 0) {
    fail("weights: length " + std::to_string(w_size) + " is not a positive multiple of n_dof = " + std::to_string(n_dof));
  }
}

Arr time_grid(const Eigen::VectorXd& t) {
  Arr out = new_array({static_cast<py::ssize_t>(t.size())});
  std::copy(t.data(), t.data() + t.size(), out.mutable_data());
  return out;
}

// The sampling arguments of a kernel with dk weights: (mean, chol, eps) checked, eps as (S, dk).
std::tuple<Arr, Arr, Arr> checked_sample_args(const py::object& mean, const py::object& chol, const py::object& eps,
                                              py::ssize_t dk) {
  Arr ma = checked(mean, "mean", {dk});
  Arr ca = checked_shape(chol, "chol", {dk, dk});
  check_lower_finite(ca, "chol");
  Arr ea = checked(eps, "eps", {-1, dk});
  return {ma, ca, ea};
}

// Samples and their trajectories from a kernel; returns (w, pos, vel or None).
py::tuple run_sample(const PrompKernel& k, const Arr& ma, const Arr& ca, const Arr& ea, bool with_velocity) {
  const py::ssize_t s = ea.shape(0), dk = k.n_weights(), n = k.n_steps(), d = k.n_dof();
  Arr w = new_array({s, dk});
  Arr pos = new_array({s, n, d});
  std::optional<Arr> vel;
  if (with_velocity) vel.emplace(new_array({s, n, d}));
  double* velp = vel ? vel->mutable_data() : nullptr;
  {
    std::optional<py::gil_scoped_release> release;
    if (s * n * d >= kReleaseGil) release.emplace();
    k.sample(ma.data(), ca.data(), ea.data(), s, w.mutable_data(), pos.mutable_data(), velp);
  }
  if (!vel) return py::make_tuple(w, pos, py::none());
  return py::make_tuple(w, pos, *vel);
}

py::tuple run_mean(const PrompKernel& k, const Arr& wa, bool with_velocity) {
  const py::ssize_t n = k.n_steps(), d = k.n_dof();
  Arr pos = new_array({n, d});
  if (!with_velocity) {
    k.mean(wa.data(), pos.mutable_data(), nullptr);
    return py::make_tuple(pos, py::none());
  }
  Arr vel = new_array({n, d});
  k.mean(wa.data(), pos.mutable_data(), vel.mutable_data());
  return py::make_tuple(pos, vel);
}

void bind_arm(py::module_& m) {
  py::class_<jaco::IkResult>(m, "IkResult", "Outcome of one IK solve: q (rad), ok, iterations, restarts, errors.")
      .def_readonly("q", &jaco::IkResult::q)
      .def_readonly("ok", &jaco::IkResult::ok)
      .def_readonly("iterations", &jaco::IkResult::iterations)
      .def_readonly("restarts", &jaco::IkResult::restarts)
      .def_readonly("pos_error", &jaco::IkResult::pos_error)
      .def_readonly("rot_error", &jaco::IkResult::rot_error);

  py::class_<ArmModel>(m, "ArmModel",
                       "Serial arm built from URDF segments (see jaco_teach.robot.model). Metres, radians, "
                       "kg, N m; poses in the chain's base frame.")
      .def(py::init([](const py::list& segments, double payload, const py::object& gravity) {
             const Arr g = checked(gravity, "gravity", {3});
             return std::make_unique<ArmModel>(parse_segments(segments), payload,
                                               jaco::Vec3(g.data()[0], g.data()[1], g.data()[2]));
           }),
           py::arg("segments"), py::arg("payload") = 0.0,
           py::arg("gravity") = std::vector<double>{0.0, 0.0, -9.81})
      .def_property_readonly("dof", &ArmModel::dof)
      .def_property_readonly("joint_names", &ArmModel::joint_names)
      .def_property_readonly("link_names", &ArmModel::link_names)
      .def_property_readonly("lower", &ArmModel::lower)
      .def_property_readonly("upper", &ArmModel::upper)
      .def("fk",
           [](const ArmModel& a, const py::object& q) { return a.fk(as_vec(checked(q, "q", {a.dof()}))); },
           py::arg("q"), "End-effector pose (4, 4) for joints q (dof,) rad.")
      .def("fk_link",
           [](const ArmModel& a, const py::object& q, const std::string& link) {
             return a.fk_link(as_vec(checked(q, "q", {a.dof()})), link);
           },
           py::arg("q"), py::arg("link"), "Pose (4, 4) of the named link's frame.")
      .def("fk_kdl",
           [](const ArmModel& a, const py::object& q) { return a.fk_kdl(as_vec(checked(q, "q", {a.dof()}))); },
           py::arg("q"), "End-effector pose through KDL's recursive solver (reference path).")
      .def("jacobian",
           [](const ArmModel& a, const py::object& q) {
             jaco::Mat4 pose;
             Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, a.dof());
             a.fk_jacobian(as_vec(checked(q, "q", {a.dof()})), pose, j);
             return jaco::Mat(j);
           },
           py::arg("q"), "Geometric Jacobian (6, dof), rows vx vy vz wx wy wz, base frame.")
      .def("jacobian_kdl",
           [](const ArmModel& a, const py::object& q) { return a.jacobian_kdl(as_vec(checked(q, "q", {a.dof()}))); },
           py::arg("q"))
      .def("fk_batch",
           [](const ArmModel& a, const py::object& qs) {
             // One pass screens q: the vector path's range check fails on any NaN or infinity, and
             // only then is q searched for the index to report.
             const Arr q = checked_shape(qs, "q", {-1, a.dof()});
             const py::ssize_t n = q.shape(0);
             const bool in_range = a.batch_in_range(q.data(), n);
             if (!in_range) check_finite(q, "q");
             Arr pos = new_array({n, 3});
             Arr rot = new_array({n, 3, 3});
             const double* qp = q.data();
             double* pp = pos.mutable_data();
             double* rp = rot.mutable_data();
             {
               std::optional<py::gil_scoped_release> release;
               if (n * 12 >= kReleaseGil) release.emplace();
               a.fk_batch(qp, n, pp, rp, in_range);
             }
             return py::make_tuple(pos, rot);
           },
           py::arg("q"), "Batch FK: q (N, dof) rad -> positions (N, 3) m, rotations (N, 3, 3), base frame.")
      .def("point_batch",
           [](const ArmModel& a, const py::object& qs, const py::object& point) {
             const Arr q = checked_shape(qs, "q", {-1, a.dof()});
             const py::ssize_t n = q.shape(0);
             const bool in_range = a.batch_in_range(q.data(), n);
             if (!in_range) check_finite(q, "q");
             const Arr pt = checked(point, "point", {3});
             const jaco::Vec3 p(pt.data()[0], pt.data()[1], pt.data()[2]);
             Arr out = new_array({n, 3});
             const double* qp = q.data();
             double* op = out.mutable_data();
             {
               std::optional<py::gil_scoped_release> release;
               if (n * 3 >= kReleaseGil) release.emplace();
               a.point_batch(qp, n, p, op, in_range);
             }
             return out;
           },
           py::arg("q"), py::arg("point"),
           "Base-frame positions (N, 3) m of a point (3,) m fixed in the end-effector frame, for q (N, dof) rad.")
      .def("gravity",
           [](const ArmModel& a, const py::object& q) { return a.gravity(as_vec(checked(q, "q", {a.dof()}))); },
           py::arg("q"), "Holding torques g(q) (dof,) N m.")
      .def("mass_matrix",
           [](const ArmModel& a, const py::object& q) { return a.mass_matrix(as_vec(checked(q, "q", {a.dof()}))); },
           py::arg("q"), "Joint-space inertia M(q) (dof, dof) kg m^2.")
      .def("coriolis",
           [](const ArmModel& a, const py::object& q, const py::object& qd) {
             return a.coriolis(as_vec(checked(q, "q", {a.dof()})), as_vec(checked(qd, "qd", {a.dof()})));
           },
           py::arg("q"), py::arg("qd"), "Coriolis and centrifugal torques C(q, qd) qd (dof,) N m.")
      .def("forward_dynamics",
           [](const ArmModel& a, const py::object& q, const py::object& qd, const py::object& tau) {
             return a.forward_dynamics(as_vec(checked(q, "q", {a.dof()})), as_vec(checked(qd, "qd", {a.dof()})),
                                       as_vec(checked(tau, "tau", {a.dof()})));
           },
           py::arg("q"), py::arg("qd"), py::arg("tau"),
           "Joint accelerations (dof,) rad/s^2 from M qdd + C qd + g = tau.")
      .def("ik",
           [](const ArmModel& a, const py::object& target, const py::object& seed, double tol, double timeout,
              unsigned long long rng_seed, int max_iterations, long max_restarts) {
             const Arr t = checked(target, "target", {4, 4});
             const Arr s = checked(seed, "seed", {a.dof()});
             check_positive(tol, "tol");
             check_positive(timeout, "timeout");
             check_count(max_iterations, "max_iterations", 1);
             const jaco::Mat4 tm = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(t.data());
             const Eigen::VectorXd sv = as_vec(s);
             py::gil_scoped_release release;
             return a.ik(tm, sv, tol, timeout, rng_seed, max_iterations, max_restarts);
           },
           py::arg("target"), py::arg("seed"), py::arg("tol") = 1e-5, py::arg("timeout") = 0.005,
           py::arg("rng_seed") = 0, py::arg("max_iterations") = 60, py::arg("max_restarts") = -1,
           "IK to a full pose target (4, 4): position and angle-axis error each within tol (m, rad), "
           "joint limits respected, seeded restarts until timeout (s) or max_restarts restarts (< 0: no "
           "limit; a budget in restarts gives the same answer however busy the machine is).");
}

void bind_promp(py::module_& m) {
  m.def("basis",
        [](const py::object& z, long n_basis, double sigma) {
          const Arr za = checked(z, "z", {-1});
          check_count(n_basis, "n_basis", 1);
          check_positive(sigma, "sigma");
          const jaco::Basis b = jaco::make_basis(as_vec(za), static_cast<int>(n_basis), sigma);
          return py::make_tuple(b.phi, b.dphi, b.ddphi);
        },
        py::arg("z"), py::arg("n_basis"), py::arg("sigma"),
        "Normalised Gaussian basis at phases z (N,): (phi, dphi/dz, d2phi/dz2), each (N, K).");

  py::class_<PrompKernel, std::shared_ptr<PrompKernel>>(
      m, "Promp",
      "A ProMP of fixed size (n_dof joints, n_basis Gaussians per joint, n_steps samples over duration s, width "
      "sigma in phase units) whose basis is made once: each call is the arithmetic alone. Weights (D*K,) are "
      "joint-major; trajectories (N, D) rad and rad/s. Same results as promp_mean and promp_sample.")
      .def(py::init([](long n_dof, long n_basis, long n_steps, double duration, double sigma) {
             check_count(n_dof, "n_dof", 1);
             check_count(n_basis, "n_basis", 1);
             check_count(n_steps, "n_steps", 2);
             check_positive(duration, "duration");
             check_positive(sigma, "sigma");
             return std::make_shared<PrompKernel>(static_cast<int>(n_dof), static_cast<int>(n_basis),
                                                  static_cast<int>(n_steps), duration, sigma);
           }),
           py::arg("n_dof"), py::arg("n_basis"), py::arg("n_steps"), py::arg("duration"), py::arg("sigma"))
      .def_property_readonly("n_dof", &PrompKernel::n_dof)
      .def_property_readonly("n_basis", &PrompKernel::n_basis)
      .def_property_readonly("n_steps", &PrompKernel::n_steps)
      .def_property_readonly("n_weights", &PrompKernel::n_weights)
      .def_property_readonly("duration", &PrompKernel::duration)
      .def_property_readonly("sigma", &PrompKernel::sigma)
      .def_property_readonly("t", [](const PrompKernel& k) { return time_grid(k.t()); },
                             "Sample times (N,) s: t_i = duration * i / (N - 1) (a new array each time).")
      .def("mean",
           [](const PrompKernel& k, const py::object& w, bool with_velocity) {
             return run_mean(k, checked(w, "weights", {k.n_weights()}), with_velocity);
           },
           py::arg("weights"), py::arg("with_velocity") = true,
           "Mean trajectory of weights (D*K,): (pos (N, D) rad, vel (N, D) rad/s or None).")
      .def("sample",
           [](const PrompKernel& k, const py::object& mean, const py::object& chol, const py::object& eps,
              bool with_velocity) {
             auto [ma, ca, ea] = checked_sample_args(mean, chol, eps, k.n_weights());
             return run_sample(k, ma, ca, ea, with_velocity);
           },
           py::arg("mean"), py::arg("chol"), py::arg("eps"), py::arg("with_velocity") = true,
           "w = mean + L eps for eps (S, D*K) (L lower-triangular (D*K, D*K), only its lower triangle read) and "
           "their trajectories: (w (S, D*K), pos (S, N, D) rad, vel (S, N, D) rad/s or None).");

  m.def("promp_mean",
        [](const py::object& w, long n_dof, long n_steps, double duration, double sigma, bool with_velocity) {
          const Arr wa = checked(w, "weights", {-1});
          check_promp_args(n_dof, n_steps, duration, sigma, wa.size());
          const PrompKernel k(static_cast<int>(n_dof), static_cast<int>(wa.size() / n_dof), static_cast<int>(n_steps),
                              duration, sigma);
          const py::tuple pv = run_mean(k, wa, with_velocity);
          return py::make_tuple(time_grid(k.t()), pv[0], pv[1]);
        },
        py::arg("weights"), py::arg("n_dof"), py::arg("n_steps"), py::arg("duration"), py::arg("sigma"),
        py::arg("with_velocity") = true,
        "Mean trajectory of joint-major weights (D*K,): (t (N,) s, pos (N, D) rad, vel (N, D) rad/s or None "
        "when with_velocity is False). For repeated calls at one size, Promp is faster.");

  m.def("promp_sample",
        [](const py::object& mean, const py::object& chol, const py::object& eps, long n_dof, long n_steps,
           double duration, double sigma, bool with_velocity) {
          const Arr ma0 = checked(mean, "mean", {-1});
          const py::ssize_t dk = ma0.size();
          auto [ma, ca, ea] = checked_sample_args(ma0, chol, eps, dk);
          check_promp_args(n_dof, n_steps, duration, sigma, dk);
          const PrompKernel k(static_cast<int>(n_dof), static_cast<int>(dk / n_dof), static_cast<int>(n_steps),
                              duration, sigma);
          return run_sample(k, ma, ca, ea, with_velocity);
        },
        py::arg("mean"), py::arg("chol"), py::arg("eps"), py::arg("n_dof"), py::arg("n_steps"), py::arg("duration"),
        py::arg("sigma"), py::arg("with_velocity") = true,
        "Samples w = mean + L eps (eps (S, D*K) standard normal draws, L lower-triangular (D*K, D*K)) and their "
        "trajectories: (w (S, D*K), pos (S, N, D) rad, vel (S, N, D) rad/s).");

  m.def("promp_fit",
        [](const py::object& t, const py::object& pos, long n_basis, double sigma, double ridge) {
          const Arr ta = checked(t, "t", {-1});
          const Arr pa = checked(pos, "pos", {ta.shape(0), -1});
          check_count(n_basis, "n_basis", 1);
          check_positive(sigma, "sigma");
          if (!std::isfinite(ridge) || ridge < 0) fail("ridge: must be a finite number >= 0");
          if (ta.size() < 2) fail("t: a demonstration needs at least 2 samples");
          if (pa.shape(1) < 1) fail("pos: needs at least one joint column");
          const double* tp = ta.data();
          for (py::ssize_t i = 1; i < ta.size(); ++i) {
            if (!(tp[i] > tp[i - 1])) fail("t: times must be strictly increasing (index " + std::to_string(i) + ")");
          }
          if (ridge == 0 && ta.size() < n_basis) {
            fail("pos: " + std::to_string(ta.size()) + " samples cannot determine " + std::to_string(n_basis) +
                 " basis weights without ridge > 0");
          }
          const Eigen::VectorXd tv = as_vec(ta);
          const RowMat pm = Eigen::Map<const RowMat>(pa.data(), pa.shape(0), pa.shape(1));
          py::gil_scoped_release release;
          return jaco::promp_fit(tv, pm, static_cast<int>(n_basis), sigma, ridge);
        },
        py::arg("t"), py::arg("pos"), py::arg("n_basis"), py::arg("sigma"), py::arg("ridge"),
        "Ridge fit of joint-major weights (D*K,) to a recording: t (M,) s strictly increasing, pos (M, D) rad.");

  m.def("rate_ceiling",
        [](const py::object& t, const py::object& q, const py::object& qd, const py::object& vmax,
           const py::object& vseg, const py::object& amax, double s_max) {
          const Arr ta = checked(t, "t", {-1});
          const py::ssize_t n = ta.size();
          if (n < 2) fail("t: a path needs at least 2 samples");
          const double* tp = ta.data();
          for (py::ssize_t i = 1; i < n; ++i) {
            if (!(tp[i] > tp[i - 1])) fail("t: times must be strictly increasing (index " + std::to_string(i) + ")");
          }
          const Arr qa = checked(q, "q", {n, -1});
          const py::ssize_t nj = qa.shape(1);
          const Arr qda = checked(qd, "qd", {n, nj});
          const Arr va = checked(vmax, "vmax", {nj});
          const Arr sa = checked(vseg, "vseg", {nj});
          Eigen::VectorXd av;
          if (!amax.is_none()) {
            const Arr aa = checked(amax, "amax", {nj});
            av = as_vec(aa);
            for (py::ssize_t j = 0; j < nj; ++j) check_positive(av(j), "amax");
          }
          for (py::ssize_t j = 0; j < nj; ++j) {
            check_positive(va.data()[j], "vmax");
            check_positive(sa.data()[j], "vseg");
          }
          check_positive(s_max, "s_max");
          const Eigen::VectorXd tv = as_vec(ta);
          const RowMat qm = Eigen::Map<const RowMat>(qa.data(), n, nj);
          const RowMat qdm = Eigen::Map<const RowMat>(qda.data(), n, nj);
          jaco::RateCeiling r;
          {
            py::gil_scoped_release release;
            r = jaco::rate_ceiling(tv, qm, qdm, as_vec(va), as_vec(sa), av, s_max);
          }
          return py::make_tuple(r.rate, r.cause, r.joint, r.sweeps, r.converged);
        },
        py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("vmax"), py::arg("vseg"), py::arg("amax"), py::arg("s_max"),
        "Fastest phase rate per segment of the path q (N, D) rad at times t (N,) s (velocity qd (N, D) rad/s at "
        "rate 1) such that min(factor, rate) keeps the sample velocity limits vmax (D,), the segment limits vseg "
        "(D,) and the streamed accelerations within amax (D,) rad/s^2 (None: no acceleration limit) for every "
        "factor up to s_max: (rate (N-1,), cause (N-1,) 0 cap / 1 velocity / 2 acceleration, joint (N-1,) "
        "0-based or -1, sweeps, converged).");
}


// A (6,) view of one of the plant's state arrays, alive as long as the plant object.
template <typename T>
py::array_t<T> state_view(const py::object& self, T* data) {
  return py::array_t<T>({static_cast<py::ssize_t>(Plant::kDof)}, {static_cast<py::ssize_t>(sizeof(T))}, data, self);
}

std::array<double, 6> six(const py::object& obj, const char* name, bool finite = true) {
  const Arr a = finite ? checked(obj, name, {6}) : checked_shape(obj, name, {6});
  std::array<double, 6> out{};
  std::copy(a.data(), a.data() + 6, out.begin());
  return out;
}

void bind_plant(py::module_& m) {
  py::class_<Plant>(m, "Plant",
                    "The fake arm's plant (jaco_teach.kinova.plant.ArmPlant's kernel): six joints, rad, rad/s, N m, "
                    "s. The state arrays are (6,) views into the plant, written in place by step().")
      .def(py::init([](const ArmModel& model, const py::object& q0, const py::object& lower, const py::object& upper,
                       const py::object& vmax, const py::object& amax, const py::object& f_static,
                       const py::object& f_coulomb, const py::object& f_viscous, double stick_velocity, double kpos,
                       double dt, long model_every) {
             if (model.dof() != Plant::kDof) fail("model: the plant needs a 6-joint chain, got " + std::to_string(model.dof()));
             jaco::PlantParams p;
             p.lower = six(lower, "lower", false);  // +-inf where a joint has no hard stop
             p.upper = six(upper, "upper", false);
             for (int j = 0; j < 6; ++j) {
               if (!(p.lower[j] < p.upper[j])) {  // also NaN, and +inf..+inf
                 fail("lower/upper: joint " + std::to_string(j + 1) + " has no valid range");
               }
             }
             p.vmax = six(vmax, "vmax");
             p.amax = six(amax, "amax");
             p.f_static = six(f_static, "f_static");
             p.f_coulomb = six(f_coulomb, "f_coulomb");
             p.f_viscous = six(f_viscous, "f_viscous");
             check_positive(dt, "dt");
             check_positive(kpos, "kpos");
             check_positive(stick_velocity, "stick_velocity");
             check_count(model_every, "model_every", 1);
             p.stick_velocity = stick_velocity;
             p.kpos = kpos;
             p.dt = dt;
             p.model_every = static_cast<int>(model_every);
             return std::make_unique<Plant>(&model, p, six(q0, "q0"));
           }),
           py::keep_alive<1, 2>(), py::arg("model"), py::arg("q0"), py::arg("lower"), py::arg("upper"),
           py::arg("vmax"), py::arg("amax"), py::arg("f_static"), py::arg("f_coulomb"), py::arg("f_viscous"),
           py::arg("stick_velocity"), py::arg("kpos"), py::arg("dt"), py::arg("model_every"))
      .def("step", &Plant::step, py::arg("n") = 1,
           "Advance n substeps of dt; the joints (0-based) that hit a hard stop meanwhile.")
      .def("refresh", &Plant::refresh, "Re-evaluate M(q), g(q) and g + C(q, qd) qd at the current state now.")
      .def_readwrite("t", &Plant::t, "plant time, s")
      .def_readwrite("n", &Plant::n, "substeps taken")
#define JACO_VIEW(name, doc) \
  .def_property_readonly(#name, [](py::object self) { return state_view(self, self.cast<Plant&>().name); }, doc)
      JACO_VIEW(q, "(6,) rad")
      JACO_VIEW(qd, "(6,) rad/s")
      JACO_VIEW(q_target, "(6,) rad, the position loops' targets")
      JACO_VIEW(ff_velocity, "(6,) rad/s, the command stream's speed fed forward")
      JACO_VIEW(ff_until, "(6,) s of plant time until which ff_velocity applies")
      JACO_VIEW(tau_motor, "(6,) N m, torque-mode motor torques")
      JACO_VIEW(tau_ext, "(6,) N m, external torques (a hand on the arm)")
      JACO_VIEW(tau_joint, "(6,) N m, what the joint torque sensors read (set by step)")
      JACO_VIEW(g, "(6,) N m, the held gravity torques")
      JACO_VIEW(torque_joint, "(6,) bool, joints in torque mode");
#undef JACO_VIEW
}
}  // namespace

PYBIND11_MODULE(kinova_kdl_ext, m) {
  m.doc() = "Jaco2 kinematics and dynamics (KDL + Eigen) and ProMP kernels for jaco_teach.";
  bind_arm(m);
  m.def("simd_level", &jaco::simd_level,
        "Kernel path in use: 0 portable C++, 1 AVX2+FMA, 2 AVX-512F (ProMP evaluation; batch FK uses AVX2 at 1 "
        "and above).");
  m.def("_sincos",
        [](const py::object& x) {
          const Arr a = checked(x, "x", {-1});
          if (a.shape(0) > std::numeric_limits<int>::max()) fail("x: too long");
          const int n = static_cast<int>(a.shape(0));
          Arr s = new_array({n}), c = new_array({n});
          jaco::sincos_n(a.data(), n, s.mutable_data(), c.mutable_data());
          return py::make_tuple(s, c);
        },
        py::arg("x"),
        "Testing aid: (sin, cos) of x (N,) rad through the kernels' sincos (vector path at simd_level >= 1 "
        "within 1e6 rad).");
  m.def("_set_simd_level", &jaco::set_simd_level, py::arg("level"),
        "Testing aid: cap the kernel path (0, 1 or 2); the CPU's best path below the cap is used.");
  bind_promp(m);
  bind_plant(m);
}
