// Python bindings: jaco_teach.kinova_kdl_ext. Every entry point checks its arguments and raises
// ValueError naming the argument (std::invalid_argument maps to ValueError in pybind11), so bad
// input never reaches KDL or Eigen. Batch calls release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "arm_model.hpp"
#include "promp.hpp"
#include "timing.hpp"

namespace py = pybind11;
using jaco::ArmModel;
using jaco::RowMat;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace {

[[noreturn]] void fail(const std::string& msg) { throw std::invalid_argument(msg); }

std::string shape_str(const Arr& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

// x * 0 is NaN exactly when x is NaN or infinite, so one vectorisable sum screens the whole array;
// only a failing array is searched for the index to report.
bool all_finite(const double* p, py::ssize_t n) {
  return std::isfinite((Eigen::Map<const Eigen::ArrayXd>(p, n) * 0.0).sum());
}

void check_finite(const Arr& a, const char* name) {
  const double* p = a.data();
  if (all_finite(p, a.size())) return;
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(p[i])) {
      fail(std::string(name) + ": contains NaN or infinity at flat index " + std::to_string(i));
    }
  }
}

// An array of exactly the given shape (-1 = any length along that axis), values not inspected.
Arr checked_shape(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape) {
  Arr a;
  try {
    a = Arr::ensure(obj);
  } catch (...) {
    a = Arr();
  }
  if (!a) fail(std::string(name) + ": expected an array of numbers");
  const py::ssize_t nd = static_cast<py::ssize_t>(shape.size());
  bool ok = a.ndim() == nd;
  if (ok) {
    py::ssize_t i = 0;
    for (auto s : shape) {
      if (s >= 0 && a.shape(i) != s) ok = false;
      ++i;
    }
  }
  if (!ok) {
    std::ostringstream want;
    want << "(";
    py::ssize_t i = 0;
    for (auto s : shape) {
      want << (i++ ? ", " : "") << (s >= 0 ? std::to_string(s) : std::string("N"));
    }
    if (nd == 1) want << ",";
    want << ")";
    fail(std::string(name) + ": expected shape " + want.str() + ", got " + shape_str(a));
  }
  return a;
}

// A finite array of exactly the given shape.
Arr checked(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape) {
  Arr a = checked_shape(obj, name, shape);
  check_finite(a, name);
  return a;
}

// Only the lower triangle of a Cholesky factor is used, so only it must be finite.
void check_lower_finite(const Arr& a, const char* name) {
  const py::ssize_t n = a.shape(0);
  const double* p = a.data();
  bool ok = true;
  for (py::ssize_t r = 0; r < n && ok; ++r) ok = all_finite(p + r * n, r + 1);
  if (ok) return;
  for (py::ssize_t r = 0; r < n; ++r) {
    for (py::ssize_t c = 0; c <= r; ++c) {
      if (!std::isfinite(p[r * n + c])) {
        fail(std::string(name) + ": contains NaN or infinity at (" + std::to_string(r) + ", " + std::to_string(c) + ")");
      }
    }
  }
}

Eigen::VectorXd as_vec(const Arr& a) { return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size()); }

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(std::string(name) + ": must be a finite number > 0, got " + std::to_string(v));
}

void check_count(long v, const char* name, long lo) {
  if (v < lo) fail(std::string(name) + ": must be at least " + std::to_string(lo) + ", got " + std::to_string(v));
}

template <typename T>
T get_item(const py::dict& d, const char* key, int index) {
  if (!d.contains(key)) fail("segments[" + std::to_string(index) + "]: missing key '" + key + "'");
  return d[key].cast<T>();
}

jaco::Vec3 get_vec3(const py::dict& d, const char* key, int index) {
  const Arr a = checked(d[key], (std::string("segments[") + std::to_string(index) + "]." + key).c_str(), {3});
  return jaco::Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

std::vector<jaco::SegmentSpec> parse_segments(const py::list& segs) {
  std::vector<jaco::SegmentSpec> out;
  int i = 0;
  for (const auto& item : segs) {
    const py::dict d = item.cast<py::dict>();
    jaco::SegmentSpec s;
    s.link = get_item<std::string>(d, "link", i);
    s.joint = get_item<std::string>(d, "joint", i);
    s.movable = get_item<bool>(d, "movable", i);
    s.xyz = get_vec3(d, "xyz", i);
    s.rpy = get_vec3(d, "rpy", i);
    s.axis = get_vec3(d, "axis", i);
    if (s.movable && s.axis.norm() < 1e-9) fail("segments[" + std::to_string(i) + "].axis: zero axis");
    s.mass = get_item<double>(d, "mass", i);
    if (!std::isfinite(s.mass) || s.mass < 0) fail("segments[" + std::to_string(i) + "].mass: must be >= 0");
    s.com = get_vec3(d, "com", i);
    const Arr in = checked(d["inertia"], ("segments[" + std::to_string(i) + "].inertia").c_str(), {6});
    for (int k = 0; k < 6; ++k) s.inertia[k] = in.data()[k];
    s.limited = get_item<bool>(d, "limited", i);
    if (s.limited) {
      s.lower = get_item<double>(d, "lower", i);
      s.upper = get_item<double>(d, "upper", i);
    }
    out.push_back(s);
    ++i;
  }
  return out;
}

// Bases are cached by (K, N, sigma): a trajectory evaluation is then one small matrix product.
std::shared_ptr<const jaco::Basis> cached_basis(int n_basis, int n_steps, double sigma) {
  static std::mutex mu;
  static std::map<std::tuple<int, int, double>, std::shared_ptr<const jaco::Basis>> cache;
  std::lock_guard<std::mutex> lock(mu);
  const auto key = std::make_tuple(n_basis, n_steps, sigma);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  if (cache.size() >= 32) cache.clear();
  auto b = std::make_shared<const jaco::Basis>(jaco::make_basis(jaco::phase_grid(n_steps), n_basis, sigma));
  cache[key] = b;
  return b;
}

void check_promp_args(long n_dof, long n_steps, double duration, double sigma, py::ssize_t w_size) {
  check_count(n_dof, "n_dof", 1);
  check_count(n_steps, "n_steps", 2);
  check_positive(duration, "duration");
  check_positive(sigma, "sigma");
  if (w_size % n_dof != 0 || w_size == 0) {
    fail("weights: length " + std::to_string(w_size) + " is not a positive multiple of n_dof = " + std::to_string(n_dof));
  }
}

Arr time_grid(long n_steps, double duration) {
  Arr t(n_steps);
  double* p = t.mutable_data();
  for (long i = 0; i < n_steps; ++i) p[i] = duration * static_cast<double>(i) / (n_steps - 1);
  return t;
}

}  // namespace

PYBIND11_MODULE(kinova_kdl_ext, m) {
  m.doc() = "Jaco2 kinematics and dynamics (KDL + Eigen) and ProMP kernels for jaco_teach.";

  py::class_<jaco::IkResult>(m, "IkResult", "Outcome of one IK solve: q (rad), ok, iterations, restarts, errors.")
      .def_readonly("q", &jaco::IkResult::q)
      .def_readonly("ok", &jaco::IkResult::ok)
      .def_readonly("iterations", &jaco::IkResult::iterations)
      .def_readonly("restarts", &jaco::IkResult::restarts)
      .def_readonly("pos_error", &jaco::IkResult::pos_error)
      .def_readonly("rot_error", &jaco::IkResult::rot_error);

  py::class_<ArmModel>(m, "ArmModel",
                       "Serial arm built from URDF segments (see jaco_teach.kinova.model). Metres, radians, "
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
             const Arr q = checked(qs, "q", {-1, a.dof()});
             const py::ssize_t n = q.shape(0);
             Arr pos({n, py::ssize_t(3)});
             Arr rot({n, py::ssize_t(3), py::ssize_t(3)});
             const double* qp = q.data();
             double* pp = pos.mutable_data();
             double* rp = rot.mutable_data();
             const int dof = a.dof();
             {
               py::gil_scoped_release release;
               jaco::Mat3 rm;
               jaco::Vec3 pv;
               for (py::ssize_t i = 0; i < n; ++i) {
                 a.fk_tip(qp + i * dof, rm, pv);
                 for (int r = 0; r < 3; ++r) {
                   pp[i * 3 + r] = pv(r);
                   for (int c = 0; c < 3; ++c) rp[i * 9 + r * 3 + c] = rm(r, c);
                 }
               }
             }
             return py::make_tuple(pos, rot);
           },
           py::arg("q"), "Batch FK: q (N, dof) -> positions (N, 3) m, rotations (N, 3, 3).")
      .def("point_batch",
           [](const ArmModel& a, const py::object& qs, const py::object& point) {
             const Arr q = checked(qs, "q", {-1, a.dof()});
             const Arr pt = checked(point, "point", {3});
             const Eigen::Vector3d p(pt.data()[0], pt.data()[1], pt.data()[2]);
             const py::ssize_t n = q.shape(0);
             Arr out({n, py::ssize_t(3)});
             const double* qp = q.data();
             double* op = out.mutable_data();
             const int dof = a.dof();
             {
               py::gil_scoped_release release;
               jaco::Mat3 rm;
               jaco::Vec3 pv;
               for (py::ssize_t i = 0; i < n; ++i) {
                 a.fk_tip(qp + i * dof, rm, pv);
                 const Eigen::Vector3d w = rm * p + pv;
                 for (int r = 0; r < 3; ++r) op[i * 3 + r] = w(r);
               }
             }
             return out;
           },
           py::arg("q"), py::arg("point"),
           "Base-frame positions (N, 3) of a point (3,) fixed in the end-effector frame, for q (N, dof).")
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
              unsigned long long rng_seed, int max_iterations) {
             const Arr t = checked(target, "target", {4, 4});
             const Arr s = checked(seed, "seed", {a.dof()});
             check_positive(tol, "tol");
             check_positive(timeout, "timeout");
             check_count(max_iterations, "max_iterations", 1);
             const jaco::Mat4 tm = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(t.data());
             const Eigen::VectorXd sv = as_vec(s);
             py::gil_scoped_release release;
             return a.ik(tm, sv, tol, timeout, rng_seed, max_iterations);
           },
           py::arg("target"), py::arg("seed"), py::arg("tol") = 1e-5, py::arg("timeout") = 0.005,
           py::arg("rng_seed") = 0, py::arg("max_iterations") = 60,
           "IK to a full pose target (4, 4): position and angle-axis error each within tol (m, rad), "
           "joint limits respected, seeded restarts until timeout (s).");

  m.def("simd_level", &jaco::simd_level,
        "Trajectory evaluation path in use: 0 portable C++, 1 AVX2+FMA, 2 AVX-512F.");
  m.def("_set_simd_level", &jaco::set_simd_level, py::arg("level"),
        "Testing aid: cap the evaluation path (0, 1 or 2); the CPU's best path below the cap is used.");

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

  m.def("promp_mean",
        [](const py::object& w, long n_dof, long n_steps, double duration, double sigma, bool with_velocity) {
          const Arr wa = checked(w, "weights", {-1});
          check_promp_args(n_dof, n_steps, duration, sigma, wa.size());
          const int k = static_cast<int>(wa.size() / n_dof);
          const auto b = cached_basis(k, static_cast<int>(n_steps), sigma);
          Arr pos({py::ssize_t(n_steps), py::ssize_t(n_dof)});
          if (!with_velocity) {
            jaco::promp_eval(*b, wa.data(), static_cast<int>(n_dof), duration, pos.mutable_data(), nullptr);
            return py::make_tuple(time_grid(n_steps, duration), pos, py::none());
          }
          Arr vel({py::ssize_t(n_steps), py::ssize_t(n_dof)});
          jaco::promp_eval(*b, wa.data(), static_cast<int>(n_dof), duration, pos.mutable_data(), vel.mutable_data());
          return py::make_tuple(time_grid(n_steps, duration), pos, vel);
        },
        py::arg("weights"), py::arg("n_dof"), py::arg("n_steps"), py::arg("duration"), py::arg("sigma"),
        py::arg("with_velocity") = true,
        "Mean trajectory of joint-major weights (D*K,): (t (N,) s, pos (N, D) rad, vel (N, D) rad/s or None "
        "when with_velocity is False).");

  m.def("promp_sample",
        [](const py::object& mean, const py::object& chol, const py::object& eps, long n_dof, long n_steps,
           double duration, double sigma, bool with_velocity) {
          const Arr ma = checked(mean, "mean", {-1});
          const py::ssize_t dk = ma.size();
          const Arr ca = checked_shape(chol, "chol", {dk, dk});
          check_lower_finite(ca, "chol");
          const Arr ea = checked(eps, "eps", {-1, dk});
          check_promp_args(n_dof, n_steps, duration, sigma, dk);
          const int k = static_cast<int>(dk / n_dof);
          const py::ssize_t s = ea.shape(0);
          const auto b = cached_basis(k, static_cast<int>(n_steps), sigma);
          Arr w({s, dk});
          Arr pos({s, py::ssize_t(n_steps), py::ssize_t(n_dof)});
          Arr vel = with_velocity ? Arr({s, py::ssize_t(n_steps), py::ssize_t(n_dof)}) : Arr();
          double* velp = with_velocity ? vel.mutable_data() : nullptr;
          {
            py::gil_scoped_release release;
            // w_s = mean + L eps_s with only L's lower triangle read: row r of L against eps_s is one
            // contiguous dot product (a triangular Eigen product is several times slower here).
            const double* c = ca.data();
            const double* e = ea.data();
            const double* mu = ma.data();
            double* wm = w.mutable_data();
            for (py::ssize_t si = 0; si < s; ++si) {
              const double* es = e + si * dk;
              double* ws = wm + si * dk;
              for (py::ssize_t r = 0; r < dk; ++r) {
                // Eigen's dot keeps several partial sums (a plain loop is one serial FMA chain).
                ws[r] = mu[r] + Eigen::Map<const Eigen::VectorXd>(c + r * dk, r + 1)
                                    .dot(Eigen::Map<const Eigen::VectorXd>(es, r + 1));
              }
            }
            for (py::ssize_t i = 0; i < s; ++i) {
              jaco::promp_eval(*b, w.data() + i * dk, static_cast<int>(n_dof), duration,
                               pos.mutable_data() + i * n_steps * n_dof, velp ? velp + i * n_steps * n_dof : nullptr);
            }
          }
          if (!with_velocity) return py::make_tuple(w, pos, py::none());
          return py::make_tuple(w, pos, vel);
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
