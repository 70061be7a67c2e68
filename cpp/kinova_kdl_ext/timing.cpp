// See timing.hpp. The streamed acceleration at inner sample i between segments i-1 (phase rate x,
// nominal duration Dp, path slope Pp = dq/dt at rate 1) and i (rate y, Dn, Pn) is
//   a(x, y) = 2 x y (Pn y - Pp x) / (Dp y + Dn x),
// the change of segment velocity over half the two segments' time. min(factor, rate) keeps every
// limit for every factor when, per inner sample, (1) the constant rate s is fine up to the smaller of
// the two rates (s^2 |Pn - Pp| / ((Dp + Dn) / 2) <= A), and (2) holding the smaller rate fixed, every
// value of the other between the two is fine. Each condition bounds one rate given the other by the
// first root of a quadratic, which the forward (accelerating) and backward (braking) passes apply
// until nothing changes.
#include "timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jaco {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kShade = 1e-9;

// Smallest root r >= lo (1 - 1e-9) of a2 s^2 + a1 s + a0 beyond which |g| passes a (checked just past
// r), clamped to lo; inf when there is none.
template <class G>
double first_crossing(double a2, double a1, double a0, double lo, double a, const G& g) {
  double c[2];
  int n = 0;
  if (a2 == 0.0) {
    if (a1 != 0.0) c[n++] = -a0 / a1;
  } else {
    const double disc = a1 * a1 - 4.0 * a2 * a0;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      const double qq = -0.5 * (a1 + std::copysign(sq, a1));
      if (qq != 0.0) {
        c[n++] = qq / a2;
        c[n++] = a0 / qq;
      } else {
        c[n++] = 0.0;
      }
    }
  }
  if (n == 2 && c[1] < c[0]) std::swap(c[0], c[1]);
  for (int k = 0; k < n; ++k) {
    if (c[k] >= lo * (1.0 - 1e-9)) {
      const double r = std::max(c[k], lo);
      if (std::abs(g(r * (1.0 + 1e-7))) > a) return r;
    }
  }
  return kInf;
}

}  // namespace

RateCeiling rate_ceiling(const Eigen::VectorXd& t, const RowMat& q, const RowMat& qd, const Eigen::VectorXd& vmax,
                         const Eigen::VectorXd& vseg, const Eigen::VectorXd& amax, double s_max) {
  const int n = static_cast<int>(t.size()), nj = static_cast<int>(q.cols());
  RateCeiling out;
  out.rate.resize(n - 1);
  out.cause.resize(n - 1);
  out.joint.resize(n - 1);
  std::vector<double> d(n - 1), p(static_cast<size_t>(n - 1) * nj);
  for (int i = 0; i + 1 < n; ++i) {
    d[i] = t(i + 1) - t(i);
    for (int j = 0; j < nj; ++j) p[i * nj + j] = (q(i + 1, j) - q(i, j)) / d[i];
  }
  // Velocity: both end samples (the 0.98 margin) and the straight segment itself (the arm's limit).
  for (int i = 0; i + 1 < n; ++i) {
    double best = kInf;
    int bj = -1;
    for (int j = 0; j < nj; ++j) {
      const double m0 = std::abs(qd(i, j)), m1 = std::abs(qd(i + 1, j)), ms = std::abs(p[i * nj + j]);
      double c = kInf;
      if (m0 > 0) c = std::min(c, vmax(j) * (1.0 - kShade) / m0);
      if (m1 > 0) c = std::min(c, vmax(j) * (1.0 - kShade) / m1);
      if (ms > 0) c = std::min(c, vseg(j) * (1.0 - kShade) / ms);
      if (c < best) {
        best = c;
        bj = j;
      }
    }
    if (best < s_max) {
      out.rate(i) = best;
      out.cause(i) = 1;
      out.joint(i) = bj;
    } else {
      out.rate(i) = s_max;
      out.cause(i) = 0;
      out.joint(i) = -1;
    }
  }
  if (amax.size() == 0 || n < 3) {
    out.sweeps = 0;
    return out;
  }
  std::vector<double> A(nj);
  for (int j = 0; j < nj; ++j) A[j] = amax(j) * (1.0 - kShade);
  double* R = out.rate.data();
  // (1) the constant-rate bound at each inner sample: the smaller of its two rates stays below it.
  for (int i = 1; i + 1 < n; ++i) {
    double kc = kInf;
    int kj = -1;
    const double half = 0.5 * (d[i] + d[i - 1]);
    for (int j = 0; j < nj; ++j) {
      const double dp = std::abs(p[i * nj + j] - p[(i - 1) * nj + j]);
      if (dp > 0) {
        const double v = A[j] * half / dp;
        if (v < kc) {
          kc = v;
          kj = j;
        }
      }
    }
    kc = std::sqrt(kc);
    if (R[i - 1] > kc && R[i] > kc) {
      const int s = R[i - 1] < R[i] ? i - 1 : i;
      R[s] = kc;
      out.cause(s) = 2;
      out.joint(s) = kj;
    }
  }
  // (2) the passes: y <= first crossing of the pair (x, s), s from x up; x likewise, braking.
  auto y_max = [&](int i, double x, int& bj) {
    double best = kInf;
    const double Dp = d[i - 1], Dn = d[i];
    for (int j = 0; j < nj; ++j) {
      const double Pn = p[i * nj + j], Pp = p[(i - 1) * nj + j], a = A[j];
      auto g = [&](double s) { return 2.0 * x * s * (Pn * s - Pp * x) / (Dp * s + Dn * x); };
      for (double sg : {1.0, -1.0}) {
        const double r = first_crossing(2.0 * x * Pn, -(2.0 * x * x * Pp + sg * a * Dp), -sg * a * Dn * x, x, a, g);
        if (r < best) {
          best = r;
          bj = j;
        }
      }
    }
    return best;
  };
  auto x_max = [&](int i, double y, int& bj) {
    double best = kInf;
    const double Dp = d[i - 1], Dn = d[i];
    for (int j = 0; j < nj; ++j) {
      const double Pn = p[i * nj + j], Pp = p[(i - 1) * nj + j], a = A[j];
      auto g = [&](double s) { return 2.0 * s * y * (Pn * y - Pp * s) / (Dp * y + Dn * s); };
      for (double sg : {1.0, -1.0}) {
        const double r = first_crossing(-2.0 * y * Pp, 2.0 * y * y * Pn - sg * a * Dn, -sg * a * Dp * y, y, a, g);
        if (r < best) {
          best = r;
          bj = j;
        }
      }
    }
    return best;
  };
  constexpr int kMaxSweeps = 100;
  bool changed = true;
  int sweeps = 0;
  while (changed && sweeps < kMaxSweeps) {
    changed = false;
    ++sweeps;
    for (int i = 1; i + 1 < n; ++i) {
      if (R[i] > R[i - 1]) {
        int bj = -1;
        const double ym = y_max(i, R[i - 1], bj);
        if (R[i] > ym) {
          R[i] = ym;
          out.cause(i) = 2;
          out.joint(i) = bj;
          changed = true;
        }
      }
    }
    for (int i = n - 2; i >= 1; --i) {
      if (R[i - 1] > R[i]) {
        int bj = -1;
        const double xm = x_max(i, R[i], bj);
        if (R[i - 1] > xm) {
          R[i - 1] = xm;
          out.cause(i - 1) = 2;
          out.joint(i - 1) = bj;
          changed = true;
        }
      }
    }
  }
  out.sweeps = sweeps;
  if (changed) {
    // Not settled (never seen): one constant rate is safe for every factor, the lowest found.
    out.converged = false;
    const double lo = out.rate.minCoeff();
    out.rate.setConstant(lo);
  }
  return out;
}

}  // namespace jaco
