// The IK solver's templates (see ik.cpp), included twice by ik.cpp: once for the baseline CPU and
// once inside "#pragma GCC target" for AVX2 + FMA, each time within its own namespace JACO_IK_NS so
// that the two never share a symbol. Not a header: it relies on ik.cpp's includes and types.
namespace JACO_IK_NS {

// Tip pose (r, p) and geometric Jacobian (rows vx vy vz wx wy wz) at q, as ArmModel::fk_jacobian.
template <typename VecN, typename JacN>
void pose_jacobian(const std::vector<ArmModel::Step>& steps, const VecN& q, Mat3& r, Vec3& p, JacN& jac) {
  const int n = static_cast<int>(q.size());
  double s[kStackDof], c[kStackDof];
  std::vector<double> heap;
  double* sp = s;
  double* cp = c;
  if (n > kStackDof) {
    heap.resize(2 * static_cast<size_t>(n));
    sp = heap.data();
    cp = sp + n;
  }
  JACO_IK_SINCOS(q.data(), n, sp, cp);
  Eigen::Matrix<double, 3, JacN::ColsAtCompileTime> axes(3, n), origins(3, n);
  r.setIdentity();
  p.setZero();
  for (const auto& st : steps) {
    p += r * st.pos;
    r = ArmModel::times_origin(r, st);
    if (st.q_index < 0) continue;
    const int j = st.q_index;
    axes.col(j) = r * st.axis;
    origins.col(j) = p;
    if (st.z_axis) {
      const Vec3 c0 = r.col(0), c1 = r.col(1);
      r.col(0) = cp[j] * c0 + sp[j] * c1;
      r.col(1) = cp[j] * c1 - sp[j] * c0;
    } else {
      r = r * Eigen::AngleAxisd(q(j), st.axis).toRotationMatrix();
    }
  }
  jac.resize(6, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 a = axes.col(i);
    jac.template block<3, 1>(0, i) = a.cross(p - origins.col(i));
    jac.template block<3, 1>(3, i) = a;
  }
}

// Position error and rotation vector (log of R_target R^T) from the pose (r, p) to the target.
Vec6 pose_error(const Mat3& rt, const Vec3& pt, const Mat3& r, const Vec3& p) {
  Vec6 e;
  e.head<3>() = pt - p;
  const Mat3 re = rt * r.transpose();
  const Vec3 v(re(2, 1) - re(1, 2), re(0, 2) - re(2, 0), re(1, 0) - re(0, 1));  // 2 sin(a) axis
  const double cos_a = 0.5 * (re.trace() - 1.0);
  if (cos_a > -0.99) {
    const double sin2 = v.norm();  // 2 sin(a)
    const double sa = 0.5 * sin2;
    // Small angles (most iterations near a solution): a / sin(a) by its series, exact to 1e-19 here.
    const double ratio = sa < 1e-3 && cos_a > 0.0 ? 1.0 + sa * sa * (1.0 / 6.0 + sa * sa * (3.0 / 40.0))
                                                  : std::atan2(sa, cos_a) / (sa > 1e-300 ? sa : 1.0);
    e.tail<3>() = 0.5 * ratio * v;
  } else {
    // Near a half turn the skew part vanishes; the angle-axis form keeps the axis.
    const Eigen::AngleAxisd aa(re);
    e.tail<3>() = aa.axis() * aa.angle();
  }
  return e;
}

// Solves a x = b in place (b <- x) for symmetric positive definite a (only its lower triangle is
// read and it is overwritten by the Cholesky factor). Plain loops: at 6 x 6 the compiler unrolls them,
// where Eigen's LLT takes its general blocked path. False when a is not positive definite.
template <typename MatN, typename VecN>
bool cholesky_solve(MatN& a, VecN& b) {
  constexpr int kN = VecN::SizeAtCompileTime;
  const int n = kN > 0 ? kN : static_cast<int>(b.size());
#pragma GCC unroll 8
  for (int j = 0; j < n; ++j) {
    double d = a(j, j);
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    const double inv = 1.0 / d;
#pragma GCC unroll 8
    for (int i = j + 1; i < n; ++i) {
      double v = a(i, j);
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) v -= a(i, k) * a(j, k);
      a(i, j) = v * inv;
    }
  }
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) {
    double v = b(i);
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) v -= a(i, k) * b(k);
    b(i) = v / a(i, i);
  }
#pragma GCC unroll 8
  for (int i = n - 1; i >= 0; --i) {
    double v = b(i);
#pragma GCC unroll 8
    for (int k = i + 1; k < n; ++k) v -= a(k, i) * b(k);
    b(i) = v / a(i, i);
  }
  return true;
}

bool within(const Vec6& e, double tol) {
  return e.head<3>().cwiseAbs().maxCoeff() <= tol && e.tail<3>().cwiseAbs().maxCoeff() <= tol;
}

template <int N>
IkResult solve(const ArmModel& model, const Mat4& target, const Vec& seed_in, double tol, double timeout_s,
               unsigned long long rng_seed, int max_iterations_per_try, long max_restarts) {
  using VecN = typename Types<N>::VecN;
  using JacN = typename Types<N>::JacN;
  using MatN = typename Types<N>::MatN;
  using clock = std::chrono::steady_clock;
  const auto deadline =
      clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(timeout_s));
  const int n = model.dof();
  const auto& steps = model.steps();
  const auto& limited = model.limited();
  const VecN lower = model.lower(), upper = model.upper(), seed = seed_in;
  std::mt19937_64 rng(rng_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Mat3 rt = target.block<3, 3>(0, 0);
  const Vec3 pt = target.block<3, 1>(0, 3);

  auto project = [&](VecN& q) {
    for (int i = 0; i < n; ++i) {
      if (limited[i]) {
        q(i) = std::min(std::max(q(i), lower(i)), upper(i));
      } else {
        // Continuous joints: any turn is the same pose; stay within pi of the seed.
        const double d = q(i) - seed(i);
        if (d > M_PI || d < -M_PI) q(i) = seed(i) + std::remainder(d, 2.0 * M_PI);
      }
    }
  };
  auto finish = [&](IkResult& res, const VecN& q, const Vec6& e) {
    res.q = q;
    res.pos_error = e.head<3>().cwiseAbs().maxCoeff();
    res.rot_error = e.tail<3>().cwiseAbs().maxCoeff();
  };

  IkResult best;
  best.q = seed_in;
  double best_norm = std::numeric_limits<double>::infinity();
  Mat3 r, r_trial;
  Vec3 p, p_trial;
  JacN jac(6, n), jac_trial(6, n);
  VecN q = seed;
  project(q);
  int total_iterations = 0;
  long restarts = 0;

  while (true) {
    pose_jacobian(steps, q, r, p, jac);
    Vec6 e = pose_error(rt, pt, r, p);
    double norm = e.squaredNorm();
    double lambda = 1e-3;
    // A try that has not halved its squared error over the last kStallWindow iterations is in a
    // local minimum or creeping along a limit: a restart is cheaper than following it (tuned on
    // poses the bench does not use: halves the 99.9th percentile of iterations from far seeds).
    double recent[kStallWindow];
    for (int it = 0; it < max_iterations_per_try; ++it) {
      ++total_iterations;
      if (it >= kStallWindow && norm > 0.5 * recent[it % kStallWindow]) break;
      recent[it % kStallWindow] = norm;
      if (within(e, tol)) {
        best.ok = true;
        best.iterations = total_iterations;
        best.restarts = static_cast<int>(restarts);
        finish(best, q, e);
        return best;
      }
      // J^T J (its lower triangle: all cholesky_solve reads) and J^T e as plain loops, which the
      // compiler unrolls at a fixed size.
      MatN a(n, n);
      VecN step(n);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j <= i; ++j) {
          double v = 0.0;
          for (int r = 0; r < 6; ++r) v += jac(r, i) * jac(r, j);
          a(i, j) = v;
        }
        double g = 0.0;
        for (int r = 0; r < 6; ++r) g += jac(r, i) * e(r);
        step(i) = g;
        a(i, i) += lambda * (1.0 + a(i, i));
      }
      if (!cholesky_solve(a, step)) {
        lambda *= 8.0;  // damping makes the system positive definite again
        if (lambda > 1e8) break;
        continue;
      }
      VecN trial = q + step;
      project(trial);
      pose_jacobian(steps, trial, r_trial, p_trial, jac_trial);
      const Vec6 trial_e = pose_error(rt, pt, r_trial, p_trial);
      const double trial_norm = trial_e.squaredNorm();
      if (trial_norm < norm) {
        q = trial;
        e = trial_e;
        norm = trial_norm;
        jac = jac_trial;
        lambda = std::max(lambda * 0.2, 1e-12);
      } else {
        lambda *= 8.0;
        if (lambda > 1e8) break;  // stuck (a limit or a local minimum): restart
      }
    }
    if (norm < best_norm) {
      best_norm = norm;
      finish(best, q, e);
    }
    if (clock::now() >= deadline || (max_restarts >= 0 && restarts >= max_restarts)) break;
    ++restarts;
    for (int i = 0; i < n; ++i) {
      q(i) = limited[i] ? lower(i) + unit(rng) * (upper(i) - lower(i)) : seed(i) + (2.0 * unit(rng) - 1.0) * M_PI;
    }
  }
  best.ok = false;
  best.iterations = total_iterations;
  best.restarts = static_cast<int>(restarts);
  return best;
}

}  // namespace JACO_IK_NS
