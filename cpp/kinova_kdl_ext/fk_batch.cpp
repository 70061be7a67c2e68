// Batch forward kinematics across configurations. The AVX2 path computes four configurations per
// block, one per vector lane, with the segment constants broadcast and each joint's sin and cos from
// one vectorised call (vec_math.hpp). Without AVX2 the scalar path (ArmModel::fk_raw) is used.
//
// The vector path multiplies the chain T = A_1 Z_1 ... A_n Z_n (A origin, Z joint rotation) from the
// tip towards the base: x <- A_k (Z_k x) for two columns of the rotation and the position (or, for
// point_batch, the point alone), each a 3-vector, so a segment costs a few FMAs per quantity.
#include <algorithm>
#include <cmath>

#include "arm_model.hpp"
#include "simd.hpp"
#include "vec_math.hpp"

namespace jaco {
namespace {

using Op = ArmModel::BatchOp;

#if JACO_X86
using V = __m256d;

JACO_AVX2_INLINE V bc(const double* x) { return _mm256_broadcast_sd(x); }

// Lanes of one block: the four configurations' joint j; lanes beyond `lanes` repeat the last one.
struct Rows {
  const double* row[4];
  JACO_AVX2_INLINE V joint(int j) const { return _mm256_set_pd(row[3][j], row[2][j], row[1][j], row[0][j]); }
};

// A pass over the chain works on kChunk blocks (64 configurations) at a time, segment by segment:
// each segment's kind is decided once per chunk, the loop over blocks is branch-free and its blocks
// are independent, so the CPU overlaps them; the chunk's state (NV 3-vectors per block) stays in L1.
constexpr int kChunk = 16;

template <int NV>
struct Chunk {
  Rows rows[kChunk];
  int blocks = 0;
  V x[kChunk][NV][3];  // x[.][NV - 1] is the position (affine); the others are directions
};

constexpr auto& kPerms = ArmModel::kPerms;

// x <- origin.R (Rot(axis, q) x) + origin.p (the last vector only) over a chunk. JOINT: 0 fixed,
// 1 z axis, 2 any axis. PERM: -1 a dense origin.R, else the signed permutation kPerms[PERM].
template <int NV, int JOINT, int PERM>
JACO_AVX2 void step(const Op& op, Chunk<NV>& ch) {
  const V p[3] = {bc(&op.pos[0]), bc(&op.pos[1]), bc(&op.pos[2])};
  for (int b = 0; b < ch.blocks; ++b) {
    V(&x)[NV][3] = ch.x[b];
    if constexpr (JOINT != 0) {
      V s, c;
      avx2::sincos4(ch.rows[b].joint(op.q_index), &s, &c);
      if constexpr (JOINT == 1) {
        for (int v = 0; v < NV; ++v) {
          const V x0 = x[v][0], x1 = x[v][1];
          x[v][0] = _mm256_fmsub_pd(c, x0, _mm256_mul_pd(s, x1));
          x[v][1] = _mm256_fmadd_pd(s, x0, _mm256_mul_pd(c, x1));
        }
      } else {
        V m[9];
        for (int e = 0; e < 9; ++e) m[e] = _mm256_fmadd_pd(c, bc(&op.ac[e]), _mm256_fmadd_pd(s, bc(&op.as[e]), bc(&op.a0[e])));
        for (int v = 0; v < NV; ++v) {
          V y[3];
          for (int r = 0; r < 3; ++r) {
            y[r] = _mm256_fmadd_pd(m[r * 3], x[v][0], _mm256_fmadd_pd(m[r * 3 + 1], x[v][1], _mm256_mul_pd(m[r * 3 + 2], x[v][2])));
          }
          for (int r = 0; r < 3; ++r) x[v][r] = y[r];
        }
      }
    }
    for (int v = 0; v < NV; ++v) {
      V y[3];
      if constexpr (PERM >= 0) {
        // Row r picks entry kPerms[PERM][r], its sign flipped by XOR with sign[r] (0.0 or -0.0).
        for (int r = 0; r < 3; ++r) y[r] = _mm256_xor_pd(x[v][kPerms[PERM][r]], bc(&op.sign[r]));
        if (v == NV - 1) {
          for (int r = 0; r < 3; ++r) y[r] = _mm256_add_pd(y[r], p[r]);
        }
      } else {
        for (int r = 0; r < 3; ++r) {
          const V t = v == NV - 1 ? _mm256_fmadd_pd(bc(&op.rot[r * 3 + 2]), x[v][2], p[r])
                                  : _mm256_mul_pd(bc(&op.rot[r * 3 + 2]), x[v][2]);
          y[r] = _mm256_fmadd_pd(bc(&op.rot[r * 3]), x[v][0], _mm256_fmadd_pd(bc(&op.rot[r * 3 + 1]), x[v][1], t));
        }
      }
      for (int r = 0; r < 3; ++r) x[v][r] = y[r];
    }
  }
}

template <int NV, int JOINT>
JACO_AVX2_INLINE void step_perm(const Op& op, Chunk<NV>& ch) {
  switch (op.perm) {
    case 0: step<NV, JOINT, 0>(op, ch); break;
    case 1: step<NV, JOINT, 1>(op, ch); break;
    case 2: step<NV, JOINT, 2>(op, ch); break;
    case 3: step<NV, JOINT, 3>(op, ch); break;
    case 4: step<NV, JOINT, 4>(op, ch); break;
    case 5: step<NV, JOINT, 5>(op, ch); break;
    default: step<NV, JOINT, -1>(op, ch); break;
  }
}

template <int NV>
JACO_AVX2_INLINE void apply(const Op& op, Chunk<NV>& ch) {
  if (op.q_index < 0) {
    step_perm<NV, 0>(op, ch);
  } else if (op.z_axis) {
    step_perm<NV, 1>(op, ch);
  } else {
    step_perm<NV, 2>(op, ch);
  }
}

// The chunk of configurations [i, i + 4 * kChunk) clipped to n: block row pointers.
template <int NV>
JACO_AVX2_INLINE void start_chunk(Chunk<NV>& ch, const double* q, long i, long n, int dof) {
  ch.blocks = static_cast<int>(std::min<long>(kChunk, (n - i + 3) / 4));
  for (int b = 0; b < ch.blocks; ++b) {
    const long first = i + 4 * b;
    const long last = std::min<long>(first + 3, n - 1);
    for (int l = 0; l < 4; ++l) ch.rows[b].row[l] = q + static_cast<size_t>(std::min<long>(first + l, last)) * dof;
  }
}

// 4x4 transpose: out[l] holds entry l of each of a, b, c, d.
JACO_AVX2_INLINE void transpose4(V a, V b, V c, V d, V out[4]) {
  const V t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const V t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Four lanes' 3-vectors v[0..2] to rows out[l * 3 + 0..2], l < lanes. With room behind the block
// (`spare`) each row is one 4-wide store whose fourth value the next row overwrites.
JACO_AVX2_INLINE void store_rows3(const V v[3], double* out, int lanes, bool spare) {
  if (lanes == 4 && spare) {
    V t[4];
    transpose4(v[0], v[1], v[2], v[2], t);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(out + l * 3, t[l]);
    return;
  }
  alignas(32) double buf[3][4];
  for (int r = 0; r < 3; ++r) _mm256_store_pd(buf[r], v[r]);
  for (int l = 0; l < lanes; ++l) {
    for (int r = 0; r < 3; ++r) out[l * 3 + r] = buf[r][l];
  }
}

// Pose: x[0], x[1] the rotation's first two columns and x[2] the position, carried from the tip; the
// third column is their cross product (a rotation's columns are orthonormal), cheaper than carrying
// it through the chain.
JACO_AVX2 void fk_batch_avx2(const std::vector<Op>& ops, const double* q, long n, int dof, double* pos, double* rot) {
  Chunk<3> ch;
  const Op& tip = ops.back();
  const bool fixed_tip = tip.q_index < 0;
  for (long i = 0; i < n; i += 4 * kChunk) {
    start_chunk(ch, q, i, n, dof);
    for (int b = 0; b < ch.blocks; ++b) {
      for (int r = 0; r < 3; ++r) {
        // A fixed tip segment applied to the identity is its own constants.
        ch.x[b][0][r] = fixed_tip ? bc(&tip.rot[r * 3]) : _mm256_set1_pd(r == 0 ? 1.0 : 0.0);
        ch.x[b][1][r] = fixed_tip ? bc(&tip.rot[r * 3 + 1]) : _mm256_set1_pd(r == 1 ? 1.0 : 0.0);
        ch.x[b][2][r] = fixed_tip ? bc(&tip.pos[r]) : _mm256_setzero_pd();
      }
    }
    for (size_t k = ops.size() - (fixed_tip ? 1 : 0); k-- > 0;) apply(ops[k], ch);
    for (int b = 0; b < ch.blocks; ++b) {
      const long first = i + 4 * b;
      const int lanes = static_cast<int>(std::min<long>(4, n - first));
      const V(&x)[3][3] = ch.x[b];
      const V e[9] = {x[0][0], x[1][0], _mm256_fmsub_pd(x[0][1], x[1][2], _mm256_mul_pd(x[0][2], x[1][1])),
                      x[0][1], x[1][1], _mm256_fmsub_pd(x[0][2], x[1][0], _mm256_mul_pd(x[0][0], x[1][2])),
                      x[0][2], x[1][2], _mm256_fmsub_pd(x[0][0], x[1][1], _mm256_mul_pd(x[0][1], x[1][0]))};
      store_rows3(x[2], pos + static_cast<size_t>(first) * 3, lanes, first + 4 < n);
      double* ro = rot + static_cast<size_t>(first) * 9;
      if (lanes == 4) {
        V t[4], u[4];
        transpose4(e[0], e[1], e[2], e[3], t);
        transpose4(e[4], e[5], e[6], e[7], u);
        alignas(32) double last[4];
        _mm256_store_pd(last, e[8]);
        for (int l = 0; l < 4; ++l) {
          _mm256_storeu_pd(ro + l * 9, t[l]);
          _mm256_storeu_pd(ro + l * 9 + 4, u[l]);
          ro[l * 9 + 8] = last[l];
        }
      } else {
        alignas(32) double buf[9][4];
        for (int k = 0; k < 9; ++k) _mm256_store_pd(buf[k], e[k]);
        for (int l = 0; l < lanes; ++l) {
          for (int k = 0; k < 9; ++k) ro[l * 9 + k] = buf[k][l];
        }
      }
    }
  }
}

JACO_AVX2 void point_batch_avx2(const std::vector<Op>& ops, const double* q, long n, int dof, const double pt[3],
                                double* out) {
  Chunk<1> ch;
  for (long i = 0; i < n; i += 4 * kChunk) {
    start_chunk(ch, q, i, n, dof);
    for (int b = 0; b < ch.blocks; ++b) {
      for (int r = 0; r < 3; ++r) ch.x[b][0][r] = bc(&pt[r]);
    }
    for (size_t k = ops.size(); k-- > 0;) apply(ops[k], ch);
    for (int b = 0; b < ch.blocks; ++b) {
      const long first = i + 4 * b;
      store_rows3(ch.x[b][0], out + static_cast<size_t>(first) * 3, static_cast<int>(std::min<long>(4, n - first)),
                  first + 4 < n);
    }
  }
}

JACO_AVX2 bool in_range_avx2(const double* q, long count) {
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const __m256d range = _mm256_set1_pd(kSincosRange);
  __m256d bad = _mm256_setzero_pd();
  long i = 0;
  for (; i + 4 <= count; i += 4) {
    bad = _mm256_or_pd(bad, _mm256_cmp_pd(_mm256_and_pd(_mm256_loadu_pd(q + i), abs_mask), range, _CMP_NLT_UQ));
  }
  bool ok = _mm256_movemask_pd(bad) == 0;
  for (; i < count; ++i) ok &= std::fabs(q[i]) < kSincosRange;
  return ok;
}
#endif

// True when every angle is within the vector sincos's range (a NaN is not).
bool in_sincos_range(const double* q, long count) {
#if JACO_X86
  if (simd_level() >= 1) return in_range_avx2(q, count);
#endif
  bool ok = true;
  for (long i = 0; i < count; ++i) ok &= std::fabs(q[i]) < kSincosRange;
  return ok;
}

}  // namespace

std::vector<ArmModel::BatchOp> ArmModel::make_batch_ops(const std::vector<Step>& steps) {
  std::vector<BatchOp> ops;
  ops.reserve(steps.size());
  for (const auto& s : steps) {
    BatchOp op{};
    const Mat3 aat = s.axis * s.axis.transpose();
    Mat3 ax;
    ax << 0, -s.axis.z(), s.axis.y(), s.axis.z(), 0, -s.axis.x(), -s.axis.y(), s.axis.x(), 0;
    const Mat3 ac = Mat3::Identity() - aat;
    for (int r = 0; r < 3; ++r) {
      op.pos[r] = s.pos(r);
      for (int c = 0; c < 3; ++c) {
        op.rot[r * 3 + c] = s.rot(r, c);
        op.a0[r * 3 + c] = aat(r, c);
        op.ac[r * 3 + c] = ac(r, c);
        op.as[r * 3 + c] = ax(r, c);
      }
    }
    // XOR masks for the permuted rows (Step: an origin by multiples of 90 degrees taken as exact).
    op.perm = s.perm;
    for (int r = 0; r < 3; ++r) op.sign[r] = s.perm_sign[r] < 0 ? -0.0 : 0.0;
    op.q_index = s.q_index;
    op.z_axis = s.z_axis;
    ops.push_back(op);
  }
  return ops;
}

void ArmModel::fk_batch(const double* q, long n, double* pos, double* rot) const {
#if JACO_X86
  if (simd_level() >= 1 && in_sincos_range(q, n * dof_)) {
    fk_batch_avx2(batch_ops_, q, n, dof_, pos, rot);
    return;
  }
#endif
  Mat3 rm;
  Vec3 pv;
  for (long i = 0; i < n; ++i) {
    fk_tip(q + static_cast<size_t>(i) * dof_, rm, pv);
    for (int r = 0; r < 3; ++r) {
      pos[i * 3 + r] = pv(r);
      for (int c = 0; c < 3; ++c) rot[i * 9 + r * 3 + c] = rm(r, c);
    }
  }
}

void ArmModel::point_batch(const double* q, long n, const Vec3& point, double* out) const {
#if JACO_X86
  if (simd_level() >= 1 && in_sincos_range(q, n * dof_)) {
    const double pt[3] = {point.x(), point.y(), point.z()};
    point_batch_avx2(batch_ops_, q, n, dof_, pt, out);
    return;
  }
#endif
  Mat3 rm;
  Vec3 pv;
  for (long i = 0; i < n; ++i) {
    fk_tip(q + static_cast<size_t>(i) * dof_, rm, pv);
    const Vec3 w = rm * point + pv;
    for (int r = 0; r < 3; ++r) out[i * 3 + r] = w(r);
  }
}

}  // namespace jaco
