#include "py_args.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace jaco::py_args {

[[noreturn]] void fail(const std::string& msg) { throw std::invalid_argument(msg); }

std::string shape_str(const Arr& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

namespace {

// x * 0 is NaN exactly when x is NaN or infinite, so one vectorisable sum screens the whole array;
// only a failing array is searched for the index to report.
bool all_finite(const double* p, py::ssize_t n) {
  return std::isfinite((Eigen::Map<const Eigen::ArrayXd>(p, n) * 0.0).sum());
}

template <typename T>
T get_item(const py::dict& d, const char* key, int index) {
  if (!d.contains(key)) fail("segments[" + std::to_string(index) + "]: missing key '" + key + "'");
  return d[key].cast<T>();
}

}  // namespace

void check_finite(const Arr& a, const char* name) {
  const double* p = a.data();
  if (all_finite(p, a.size())) return;
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(p[i])) {
      fail(std::string(name) + ": contains NaN or infinity at flat index " + std::to_string(i));
    }
  }
}

Arr as_array(const py::handle& obj) {
  // A C-contiguous float64 array (the common case) is taken as it is: numpy's general conversion
  // costs about as much as a small kernel.
  if (Arr::check_(obj)) return py::reinterpret_borrow<Arr>(obj);
  return Arr::ensure(obj);
}

Arr new_array(std::initializer_list<py::ssize_t> shape) {
  const auto& api = py::detail::npy_api::get();
  // One float64 descriptor for the module's life; each array takes a reference to it.
  static PyObject* const descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  Py_intptr_t dims[8];
  int nd = 0;
  for (auto s : shape) dims[nd++] = s;
  Py_INCREF(descr);
  PyObject* out = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, nd, dims, nullptr, nullptr, 0, nullptr);
  if (!out) throw py::error_already_set();
  return py::reinterpret_steal<Arr>(out);
}

Arr checked_shape(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape) {
  Arr a = as_array(obj);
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

Arr checked(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape) {
  Arr a = checked_shape(obj, name, shape);
  check_finite(a, name);
  return a;
}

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

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(std::string(name) + ": must be a finite number > 0, got " + std::to_string(v));
}

void check_count(long v, const char* name, long lo) {
  if (v < lo) fail(std::string(name) + ": must be at least " + std::to_string(lo) + ", got " + std::to_string(v));
}

namespace {
jaco::Vec3 get_vec3(const py::dict& d, const char* key, int index) {
  const Arr a = checked(d[key], (std::string("segments[") + std::to_string(index) + "]." + key).c_str(), {3});
  return jaco::Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

}  // namespace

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

}  // namespace jaco::py_args
