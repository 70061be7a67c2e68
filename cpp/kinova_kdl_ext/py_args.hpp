// Argument checking for the bindings: every entry point turns its Python arguments into arrays of
// checked shape and finite values, or raises ValueError naming the argument (std::invalid_argument
// maps to ValueError in pybind11), so bad input never reaches KDL, Eigen or a kernel.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "arm_model.hpp"

namespace jaco::py_args {

namespace py = pybind11;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

[[noreturn]] void fail(const std::string& msg);
// "(3, 4)" / "(5,)".
std::string shape_str(const Arr& a);
// Raises when a holds a NaN or infinity, naming the first flat index.
void check_finite(const Arr& a, const char* name);
// obj as a C-contiguous float64 array (no copy when it is one); a null array when it cannot be.
Arr as_array(const py::handle& obj);
// A new uninitialised C-order float64 array of the given shape (at most 8 axes), made through numpy's
// C API directly: several times cheaper than pybind11's general constructor for small outputs.
Arr new_array(std::initializer_list<py::ssize_t> shape);
// An array of exactly the given shape (-1 = any length along that axis), values not inspected.
Arr checked_shape(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape);
// A finite array of exactly the given shape.
Arr checked(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape);
// Only the lower triangle of a square Cholesky factor is used, so only it must be finite.
void check_lower_finite(const Arr& a, const char* name);
void check_positive(double v, const char* name);
void check_count(long v, const char* name, long lo);
inline Eigen::VectorXd as_vec(const Arr& a) { return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size()); }
// URDF segments as dicts (jaco_teach.robot.model.SegmentSpec.as_ext_dict).
std::vector<SegmentSpec> parse_segments(const py::list& segs);

}  // namespace jaco::py_args
