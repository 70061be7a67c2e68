// Batch forward kinematics across configurations. The AVX2 path computes four configurations per
// vector lane set ("block"), with the segment constants broadcast and each joint's sin and cos from
// one vectorised call (vec_math.hpp). Without AVX2 (or for angles beyond the vector sincos's range)
// the scalar path, ArmModel::fk_raw, is used.
//
// The vector path multiplies the chain T = A_1 Z_1 ... A_n Z_n (A origin, Z joint rotation) from the
// tip towards the base: x <- A_k (Z_k x) for two columns of the rotation and the position (for
// point_batch, the point alone), each a 3-vector; the third column is the cross product of the two.
// It works on 16 blocks at a time, segment by segment, with their state in a small buffer: a
// segment's kind is looked at once per chunk, and the loops over blocks are branch-free. A chunk's
// angles are transposed once (a vector per joint and block), and a joint's sines and cosines are
// taken for all its blocks before any is used, so the CPU overlaps their long FMA chains. An origin by
// multiples of 90 degrees (a signed permutation) moves no data at all: the chunk keeps which buffer
// slot holds which coordinate, and with which sign, so only a joint's rotation (two coordinates) and
// an origin's translation touch memory.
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

JACO_AVX2_INLINE V bc(double x) { return _mm256_set1_pd(x); }

constexpr int kChunk = 16;  // blocks of four configurations per pass: the state stays in L1
// Joints of a chain whose angles a chunk holds transposed (one vector per joint and block); longer
// chains gather each joint's four angles as they need them.
constexpr int kMaxDof = 8;

// 4x4 transpose: out[l] holds entry l of each of a, b, c, d.
JACO_AVX2_INLINE void transpose4(V a, V b, V c, V d, V out[4]) {
  const V t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const V t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}


// Chunk state: NV 3-vectors per block, vector NV - 1 the position (it alone gets translations).
// Coordinate r of every vector lives in slot slot[r], negated when neg[r]: shared by all vectors and
// blocks, so signed permutations are bookkeeping.
template <int NV>
struct Chunk {
  const double* rows[kChunk][4];
  int blocks = 0;
  int slot[3] = {0, 1, 2};
  bool neg[3] = {false, false, false};
  bool transposed = false;  // qt holds the angles (dof <= kMaxDof)
  alignas(32) V x[kChunk][NV][3];
  alignas(32) V sn[kChunk], cs[kChunk];  // one joint's sin and cos per block (sincos_joint)
  alignas(32) V qt[kMaxDof][kChunk];     // joint j of block b's four configurations

  JACO_AVX2_INLINE V gather(int b, int j) const {
    return _mm256_set_pd(rows[b][3][j], rows[b][2][j], rows[b][1][j], rows[b][0][j]);
  }
  JACO_AVX2_INLINE V joint(int b, int j) const { return transposed ? qt[j][b] : gather(b, j); }
  // qt from the rows: four joints at a time by one 4x4 transpose of four row loads (a quarter of
  // the loads and inserts of gathering them one by one), the rest gathered.
  JACO_AVX2_INLINE void transpose_angles(int dof) {
    transposed = dof <= kMaxDof;
    if (!transposed) return;
    for (int b = 0; b < blocks; ++b) {
      int j = 0;
      for (; j + 4 <= dof; j += 4) {
        V t[4];
        transpose4(_mm256_loadu_pd(rows[b][0] + j), _mm256_loadu_pd(rows[b][1] + j), _mm256_loadu_pd(rows[b][2] + j),
                   _mm256_loadu_pd(rows[b][3] + j), t);
        for (int k = 0; k < 4; ++k) qt[j + k][b] = t[k];
      }
      for (; j < dof; ++j) qt[j][b] = gather(b, j);
    }
  }
  double sign(int r) const { return neg[r] ? -1.0 : 1.0; }
};

// sin and cos of joint j for every block of the chunk, before any block uses them: each sincos is a
// long chain of dependent FMAs, and in a loop of nothing else the CPU overlaps those of several blocks
// (interleaved with the rotation that uses them, about three fit in the reorder window).
template <int NV>
JACO_AVX2_INLINE void sincos_joint(Chunk<NV>& ch, int j) {
  for (int b = 0; b < ch.blocks; ++b) avx2::sincos4(ch.joint(b, j), &ch.sn[b], &ch.cs[b]);
}

// Coordinates u, v <- (a u + b v, c u + d v) of every vector, with a..d per block (a joint about z)
// or constant (an origin about a coordinate axis). The slots' signs are folded into the coefficients
// by the caller; the results are stored with positive sign.
template <int NV>
JACO_AVX2_INLINE void turn(V x[][3], int iu, int iv, V a, V b, V c, V d) {
  for (int v = 0; v < NV; ++v) {
    const V u0 = x[v][iu], v0 = x[v][iv];
    x[v][iu] = _mm256_fmadd_pd(a, u0, _mm256_mul_pd(b, v0));
    x[v][iv] = _mm256_fmadd_pd(c, u0, _mm256_mul_pd(d, v0));
  }
}

// Joint about z: coordinates 0 and 1 turn by q. With stored values m0 = f0 x0, m1 = f1 x1 (f = -1
// where the slot is negated) the stored values after the turn keep their signs: for f0 = f1 they are
// the stored ones turned by q, for f0 != f1 turned by -q (x0' = c x0 - s x1 gives f0 x0' = c m0 -
// (f0 f1 s) m1, and alike for x1'). So no sign is applied here, and s enters through fmadd or fnmadd.
template <int NV, bool kBack>
JACO_AVX2_INLINE void turn_z(V x[][3], int i0, int i1, V s, V c) {
  for (int v = 0; v < NV; ++v) {
    const V m0 = x[v][i0], m1 = x[v][i1];
    if (kBack) {
      x[v][i0] = _mm256_fmadd_pd(s, m1, _mm256_mul_pd(c, m0));
      x[v][i1] = _mm256_fnmadd_pd(s, m0, _mm256_mul_pd(c, m1));
    } else {
      x[v][i0] = _mm256_fnmadd_pd(s, m1, _mm256_mul_pd(c, m0));
      x[v][i1] = _mm256_fmadd_pd(s, m0, _mm256_mul_pd(c, m1));
    }
  }
}

template <int NV>
JACO_AVX2 void joint_z(Chunk<NV>& ch, int j) {
  const int i0 = ch.slot[0], i1 = ch.slot[1];
  sincos_joint(ch, j);
  if (ch.neg[0] == ch.neg[1]) {
    for (int b = 0; b < ch.blocks; ++b) turn_z<NV, false>(ch.x[b], i0, i1, ch.sn[b], ch.cs[b]);
  } else {
    for (int b = 0; b < ch.blocks; ++b) turn_z<NV, true>(ch.x[b], i0, i1, ch.sn[b], ch.cs[b]);
  }
}

// Joint about any axis: x <- (a0 + c ac + s as) x, the slots' signs folded into the matrix columns.
template <int NV>
JACO_AVX2 void joint_general(Chunk<NV>& ch, const Op& op) {
  double k0[9], kc[9], ks[9];
  for (int e = 0; e < 9; ++e) {
    const double f = ch.sign(e % 3);
    k0[e] = op.a0[e] * f;
    kc[e] = op.ac[e] * f;
    ks[e] = op.as[e] * f;
  }
  const int* sl = ch.slot;
  sincos_joint(ch, op.q_index);
  for (int b = 0; b < ch.blocks; ++b) {
    const V s = ch.sn[b], c = ch.cs[b];
    V m[9];
    for (int e = 0; e < 9; ++e) m[e] = _mm256_fmadd_pd(c, bc(kc[e]), _mm256_fmadd_pd(s, bc(ks[e]), bc(k0[e])));
    for (int v = 0; v < NV; ++v) {
      const V x0 = ch.x[b][v][sl[0]], x1 = ch.x[b][v][sl[1]], x2 = ch.x[b][v][sl[2]];
      for (int r = 0; r < 3; ++r) {
        ch.x[b][v][sl[r]] = _mm256_fmadd_pd(m[r * 3], x0, _mm256_fmadd_pd(m[r * 3 + 1], x1, _mm256_mul_pd(m[r * 3 + 2], x2)));
      }
    }
  }
  ch.neg[0] = ch.neg[1] = ch.neg[2] = false;
}

// Origin: rotation about coordinate axis a by alpha, then the signed permutation, then the translation.
template <int NV>
JACO_AVX2 void origin(Chunk<NV>& ch, const Op& op) {
  if (op.dense) {
    double m[9];
    for (int e = 0; e < 9; ++e) m[e] = op.rot[e] * ch.sign(e % 3);
    const int* sl = ch.slot;
    for (int b = 0; b < ch.blocks; ++b) {
      for (int v = 0; v < NV; ++v) {
        const V x0 = ch.x[b][v][sl[0]], x1 = ch.x[b][v][sl[1]], x2 = ch.x[b][v][sl[2]];
        for (int r = 0; r < 3; ++r) {
          V y = _mm256_fmadd_pd(bc(m[r * 3]), x0, _mm256_fmadd_pd(bc(m[r * 3 + 1]), x1, _mm256_mul_pd(bc(m[r * 3 + 2]), x2)));
          if (v == NV - 1) y = _mm256_add_pd(y, bc(op.pos[r]));
          ch.x[b][v][sl[r]] = y;
        }
      }
    }
    ch.neg[0] = ch.neg[1] = ch.neg[2] = false;
    return;
  }
  if (op.elem_axis >= 0) {
    const int u = (op.elem_axis + 1) % 3, w = (op.elem_axis + 2) % 3;
    const double ca = op.elem_cs[0], sa = op.elem_cs[1], fu = ch.sign(u), fw = ch.sign(w);
    const V a = bc(ca * fu), b2 = bc(-sa * fw), c = bc(sa * fu), d = bc(ca * fw);
    for (int b = 0; b < ch.blocks; ++b) turn<NV>(ch.x[b], ch.slot[u], ch.slot[w], a, b2, c, d);
    ch.neg[u] = ch.neg[w] = false;
  }
  // Row r of the permutation picks coordinate perm_cols[r]: relabel, no data moves.
  int slot[3];
  bool neg[3];
  for (int r = 0; r < 3; ++r) {
    slot[r] = ch.slot[op.perm_cols[r]];
    neg[r] = ch.neg[op.perm_cols[r]] != (op.perm_sign[r] < 0);
  }
  for (int r = 0; r < 3; ++r) {
    ch.slot[r] = slot[r];
    ch.neg[r] = neg[r];
  }
  for (int r = 0; r < 3; ++r) {
    if (op.pos[r] == 0.0) continue;
    const V add = bc(ch.neg[r] ? -op.pos[r] : op.pos[r]);
    const int sr = ch.slot[r];
    for (int b = 0; b < ch.blocks; ++b) ch.x[b][NV - 1][sr] = _mm256_add_pd(ch.x[b][NV - 1][sr], add);
  }
}

template <int NV>
JACO_AVX2_INLINE void apply(const Op& op, Chunk<NV>& ch) {
  if (op.q_index >= 0) {
    if (op.z_axis) {
      joint_z(ch, op.q_index);
    } else {
      joint_general(ch, op);
    }
  }
  origin(ch, op);
}

// Chunk of configurations [i, i + 4 kChunk) clipped to n; lanes past n repeat the last configuration.
template <int NV>
JACO_AVX2_INLINE void start_chunk(Chunk<NV>& ch, const double* q, long i, long n, int dof) {
  ch.blocks = static_cast<int>(std::min<long>(kChunk, (n - i + 3) / 4));
  for (int b = 0; b < ch.blocks; ++b) {
    const long first = i + 4 * b, last = std::min<long>(first + 3, n - 1);
    for (int l = 0; l < 4; ++l) ch.rows[b][l] = q + static_cast<size_t>(std::min<long>(first + l, last)) * dof;
  }
  ch.transpose_angles(dof);
  for (int r = 0; r < 3; ++r) {
    ch.slot[r] = r;
    ch.neg[r] = false;
  }
}

// Coordinate r of vector v of block b, its sign applied.
template <int NV>
JACO_AVX2_INLINE V coord(const Chunk<NV>& ch, int b, int v, int r) {
  const V x = ch.x[b][v][ch.slot[r]];
  return ch.neg[r] ? _mm256_xor_pd(x, bc(-0.0)) : x;
}

// Four lanes' 3-vectors to rows out[l * 3 + 0..2], l < lanes. With room behind the block (`spare`)
// each row is one 4-wide store whose fourth value the next row overwrites.
JACO_AVX2_INLINE void store_rows3(V x, V y, V z, double* out, int lanes, bool spare) {
  if (lanes == 4 && spare) {
    V t[4];
    transpose4(x, y, z, z, t);
    for (int l = 0; l < 4; ++l) _mm256_storeu_pd(out + l * 3, t[l]);
    return;
  }
  alignas(32) double buf[3][4];
  _mm256_store_pd(buf[0], x);
  _mm256_store_pd(buf[1], y);
  _mm256_store_pd(buf[2], z);
  for (int l = 0; l < lanes; ++l) {
    for (int r = 0; r < 3; ++r) out[l * 3 + r] = buf[r][l];
  }
}

JACO_AVX2 void fk_batch_avx2(const std::vector<Op>& ops, const double* q, long n, int dof, double* pos, double* rot) {
  Chunk<3> ch;
  for (long i = 0; i < n; i += 4 * kChunk) {
    start_chunk(ch, q, i, n, dof);
    for (int b = 0; b < ch.blocks; ++b) {
      for (int r = 0; r < 3; ++r) {
        ch.x[b][0][r] = bc(r == 0 ? 1.0 : 0.0);
        ch.x[b][1][r] = bc(r == 1 ? 1.0 : 0.0);
        ch.x[b][2][r] = _mm256_setzero_pd();
      }
    }
    for (size_t k = ops.size(); k-- > 0;) apply(ops[k], ch);
    for (int b = 0; b < ch.blocks; ++b) {
      const long first = i + 4 * b;
      const int lanes = static_cast<int>(std::min<long>(4, n - first));
      V c0[3], c1[3], p[3];
      for (int r = 0; r < 3; ++r) {
        c0[r] = coord(ch, b, 0, r);
        c1[r] = coord(ch, b, 1, r);
        p[r] = coord(ch, b, 2, r);
      }
      // Row-major rotation: entry (r, c) is coordinate r of column c; column 2 = column 0 x column 1.
      const V e[9] = {c0[0], c1[0], _mm256_fmsub_pd(c0[1], c1[2], _mm256_mul_pd(c0[2], c1[1])),
                      c0[1], c1[1], _mm256_fmsub_pd(c0[2], c1[0], _mm256_mul_pd(c0[0], c1[2])),
                      c0[2], c1[2], _mm256_fmsub_pd(c0[0], c1[1], _mm256_mul_pd(c0[1], c1[0]))};
      store_rows3(p[0], p[1], p[2], pos + static_cast<size_t>(first) * 3, lanes, first + 4 < n);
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
      for (int r = 0; r < 3; ++r) ch.x[b][0][r] = bc(pt[r]);
    }
    for (size_t k = ops.size(); k-- > 0;) apply(ops[k], ch);
    for (int b = 0; b < ch.blocks; ++b) {
      const long first = i + 4 * b;
      store_rows3(coord(ch, b, 0, 0), coord(ch, b, 0, 1), coord(ch, b, 0, 2), out + static_cast<size_t>(first) * 3,
                  static_cast<int>(std::min<long>(4, n - first)), first + 4 < n);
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

// rot = P Ra(alpha) with P a proper signed permutation and Ra a rotation about a coordinate axis, to
// within 1e-15 per entry (as Step::perm, an exact structure the URDF's rounding hides).
bool elementary_form(const Mat3& rot, Op& op) {
  constexpr double kSnap = 1e-15;
  for (int p = 0; p < 6; ++p) {
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 pm = Mat3::Zero();
      for (int r = 0; r < 3; ++r) pm(r, ArmModel::kPerms[p][r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (pm.determinant() < 0) continue;
      const Mat3 m = pm.transpose() * rot;  // should be Ra(alpha)
      for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        const bool fits = std::fabs(m(a, a) - 1.0) < kSnap && std::fabs(m(a, u)) < kSnap && std::fabs(m(a, w)) < kSnap &&
                          std::fabs(m(u, a)) < kSnap && std::fabs(m(w, a)) < kSnap &&
                          std::fabs(m(u, u) - m(w, w)) < kSnap && std::fabs(m(u, w) + m(w, u)) < kSnap;
        if (!fits) continue;
        op.elem_axis = a;
        op.elem_cs[0] = m(u, u);
        op.elem_cs[1] = m(w, u);
        for (int r = 0; r < 3; ++r) {
          op.perm_cols[r] = ArmModel::kPerms[p][r];
          op.perm_sign[r] = pm(r, op.perm_cols[r]);
        }
        return true;
      }
    }
  }
  return false;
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
    op.elem_axis = -1;
    if (s.perm >= 0) {
      for (int r = 0; r < 3; ++r) {
        op.perm_cols[r] = kPerms[s.perm][r];
        op.perm_sign[r] = s.perm_sign[r];
      }
    } else if (!elementary_form(s.rot, op)) {
      op.dense = true;
    }
    op.q_index = s.q_index;
    op.z_axis = s.z_axis;
    ops.push_back(op);
  }
  return ops;
}

bool ArmModel::batch_in_range(const double* q, long n) const { return in_sincos_range(q, n * dof_); }

void ArmModel::fk_batch(const double* q, long n, double* pos, double* rot, bool in_range) const {
#if JACO_X86
  if (simd_level() >= 1 && in_range) {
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

void ArmModel::point_batch(const double* q, long n, const Vec3& point, double* out, bool in_range) const {
#if JACO_X86
  if (simd_level() >= 1 && in_range) {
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
