// The bond loops of one force evaluation of pair gpd/bond, written for speed (doc/theory.rst
// §2.11; doc/architecture.rst "The bond kernel"): the sums of the reference passes of
// corrected_sph.h (eqs. 6, 11-13) over compact rows of the active bonds, with F_i and A_i
// of the particle itself held in registers:
//   pass 1   F_i = sum_j x_ij (x) g_ij L_i^T                                   (eq. 6)
//   pass 2   e_ij = x_ij - (F_i + F_j) X_ij / 2,  Q_i = sum_j k e (x) X,
//            f_hg,i = sum_j k e                                                (eqs. 12-13)
//   pass 3   f_i = V_i sum_j (A_i + A_j) g_ij                                  (eq. 11)
// Each bond's hourglass force is computed from (F_i + F_j) and x_ij, X_ij, which change sign
// exactly from the other end: the two ends get exactly opposite forces, as in the reference.
// Each particle gathers its own bonds and writes only its own results, so the loops can run
// on any number of threads (or a GPU execution space) with the same result, bit for bit.
//
// Data: compact rows of the active bonds (intact, partner known) of each local particle,
// in the order of the bond slots, flat arrays (no pointers to chase, no virtual calls).
// X_ij is not stored in the rows: it is x0_j - x0_i from the reference positions x0 of the
// particles in the frame of their current positions (the same periodic image as x: the
// pair shifts them as LAMMPS shifts x). Nor is g_ij: the rows hold the scalar
// w_ij = V_j W'(r) / r, and g_ij = w_ij X_ij is formed in the loops (8 bytes per bond
// instead of 8 D: the loops stream the rows, and gather x0_j from the caches).
// The loops are written once over a small vector type P ("pack"): D doubles as plain
// scalars, or a hardware vector (2 lanes of SSE2 in 2D, 4 of AVX2 in 3D, the fourth lane
// zero). The matrices gathered from the partners (F_j, A_j) are kept as columns padded to
// kColumnLanes doubles. Only additions and multiplications, lane by lane, in one fixed order
// (no fused multiply-add): every pack gives the same bits, so the choice of instruction set
// (bond_loops.cpp, chosen at run time) never changes a result.
#ifndef GPD_CORE_BOND_LOOPS_H
#define GPD_CORE_BOND_LOOPS_H

#include "bond_table.h"

#include <cstddef>
#include <type_traits>

namespace gpd {

// Doubles per column of a gathered matrix (F_j, A_j): 2 in 2D, 3 padded to 4 in 3D.
template <int D> constexpr int kColumnLanes = D == 3 ? 4 : 2;
template <int D> constexpr int kColumnBlock = D * kColumnLanes<D>;

// Doubles per particle of the reference positions x0 of the loops (x, y, z, 0): one aligned
// four-lane load per partner.
constexpr int kReferenceStride = 4;

// Row constants of a particle: s_i = sum_j g_ij (D values; the surface vector is L_i s_i).
template <int D> constexpr int kRowConstants = D;

// The rows are the bond store's slots: entry m of particle i is its bond slot m, whose partner
// index (the store's, bond_table.h encode_partner) is negative when the bond is not active;
// the loops skip those entries (w_ij and k_ij are zero there). In slot order, as the store
// keeps the bonds, so the sums have the order of the reference passes.
struct ActiveBonds {
  int slots = 0;                   // row length (the bond store's slots per particle)
  const int *count = nullptr;      // bond slots in use of particle i (the bond table's count)
  const int *partner = nullptr;    // per row entry: local or ghost index of the partner, < 0: skip
  const double *w = nullptr;       // per row entry: w_ij, g_ij = V_j grad W(X_ij) = w_ij X_ij
  const float *k = nullptr;        // per row entry: k_ij / k_scale, the hourglass stiffness
                                   // without the 2D thickness, in single precision (decisions,
                                   // "One copy of each per-particle field")
  const double *constants = nullptr;    // per particle: kRowConstants<D> values
  const double *x0 = nullptr;      // per particle (local and ghost): reference position in the
                                   // frame of x, kReferenceStride values (the last zero);
                                   // X_ij = x0_j - x0_i
  double k_scale = 1.0;            // k_ij = k_scale k[entry]: the 2D thickness t (1 in 3D), in
                                   // double precision so the forces stay proportional to t
  std::size_t row(int i) const { return (std::size_t) i * slots; }
};

// Writable view of the same arrays, for building rows (x0 as in ActiveBonds; the slot counts
// and partner indices are the bond table's).
struct ActiveBondRows {
  int slots = 0;
  double *w = nullptr;
  float *k = nullptr;
  double *constants = nullptr;
  const double *x0 = nullptr;
};

// X_ij = x0_j - x0_i (D values) from reference positions in the loops' layout
template <int D> inline void reference_difference(const double *x0, int i, int j, double *X)
{
  const double *x0i = x0 + kReferenceStride * (std::size_t) i, *x0j = x0 + kReferenceStride * (std::size_t) j;
  for (int p = 0; p < D; p++) X[p] = x0j[p] - x0i[p];
}

// Fill particle i's row from the bond table (w_ij and k_ij of its active bonds, zero for the
// others) and compute its row constants; weights(k, j, w, kw) gives w_ij and k_ij of bond
// slot k.
template <int D, class Weights>
inline void build_row(const BondTable &t, int i, const ActiveBondRows &r, Weights weights)
{
  const std::size_t base = (std::size_t) i * r.slots;
  double *s = r.constants + (std::size_t) kRowConstants<D> * i;
  for (int q = 0; q < kRowConstants<D>; q++) s[q] = 0.0;
  for (int kk = 0; kk < t.bonds(i); kk++) {
    const std::size_t to = base + kk;
    r.w[to] = 0.0;
    r.k[to] = 0.0f;
    if (!t.active(i, kk)) continue;
    const int j = t.partner_of(i, kk);
    double w = 0.0, kw = 0.0;
    weights(kk, j, w, kw);
    double X[D];
    reference_difference<D>(r.x0, i, j, X);
    for (int a = 0; a < D; a++) s[a] += w * X[a];
    r.w[to] = w;
    r.k[to] = (float) kw;
  }
}

// row entry m of particle i is an active bond
inline bool row_active(const ActiveBonds &a, int i, int m)
{
  return a.partner[a.row(i) + m] >= 0;
}

// A D x D row-major block as padded columns (column c at c * kColumnLanes).
template <int D> inline void to_columns(const double *block, double *columns)
{
  constexpr int L = kColumnLanes<D>;
  for (int c = 0; c < D; c++)
    for (int l = 0; l < L; l++) columns[L * c + l] = l < D ? block[D * l + c] : 0.0;
}

// The D x D matrix held as padded columns by to_columns.
template <int D> inline Mat<D> from_columns(const double *columns)
{
  constexpr int L = kColumnLanes<D>;
  Mat<D> m;
  for (int c = 0; c < D; c++)
    for (int l = 0; l < D; l++) m(l, c) = columns[L * c + l];
  return m;
}

// X_ij of row entry m of particle i (D values): x0_j - x0_i (an active entry)
template <int D> inline void row_reference_vector(const ActiveBonds &a, int i, int m, double *X)
{
  reference_difference<D>(a.x0, i, a.partner[a.row(i) + m], X);
}

// g_ij of row entry m of particle i (D values): w_ij X_ij
template <int D> inline void row_gradient(const ActiveBonds &a, int i, int m, double *g)
{
  double X[D];
  row_reference_vector<D>(a, i, m, X);
  for (int p = 0; p < D; p++) g[p] = a.w[a.row(i) + m] * X[p];
}

// Shape matrix M_i = sum_j g_ij (x) X_ij of eq. 4 (row-major D x D).
template <int D> inline void row_shape_matrix(const ActiveBonds &a, int i, double *M)
{
  double acc[D * D] = {};
  const std::size_t r = a.row(i);
  for (int m = 0; m < a.count[i]; m++) {
    if (!row_active(a, i, m)) continue;
    double X[D];
    row_reference_vector<D>(a, i, m, X);
    for (int p = 0; p < D; p++) {
      const double gp = a.w[r + m] * X[p];
      for (int q = 0; q < D; q++) acc[D * p + q] += gp * X[q];
    }
  }
  for (int c = 0; c < D * D; c++) M[c] = acc[c];
}

// s_i = sum_j g_ij (row constant; the surface vector is L_i s_i, theory §2.4).
template <int D> inline const double *row_gradient_sum(const ActiveBonds &a, int i)
{
  return a.constants + (std::size_t) kRowConstants<D> * i;
}

// ---------------------------------------------------------------------------------------
// Packs: N doubles holding a D-vector, lanes D..N-1 zero.
// ---------------------------------------------------------------------------------------

// the packs are always inlined, so the ABI of passing a wide vector never applies
#pragma GCC diagnostic ignored "-Wpsabi"
#define GPD_ALWAYS_INLINE __attribute__((always_inline)) inline

template <int N> struct ScalarPack {
  double v[N];
  GPD_ALWAYS_INLINE double operator[](int l) const { return v[l]; }
  GPD_ALWAYS_INLINE double &operator[](int l) { return v[l]; }
};
template <int N> GPD_ALWAYS_INLINE ScalarPack<N> operator+(ScalarPack<N> a, const ScalarPack<N> &b)
{
  for (int l = 0; l < N; l++) a.v[l] = a.v[l] + b.v[l];
  return a;
}
template <int N> GPD_ALWAYS_INLINE ScalarPack<N> operator-(ScalarPack<N> a, const ScalarPack<N> &b)
{
  for (int l = 0; l < N; l++) a.v[l] = a.v[l] - b.v[l];
  return a;
}
template <int N> GPD_ALWAYS_INLINE ScalarPack<N> operator*(double s, ScalarPack<N> a)
{
  for (int l = 0; l < N; l++) a.v[l] = s * a.v[l];
  return a;
}
template <int N> GPD_ALWAYS_INLINE ScalarPack<N> operator*(ScalarPack<N> a, const ScalarPack<N> &b)
{
  for (int l = 0; l < N; l++) a.v[l] = a.v[l] * b.v[l];
  return a;
}
template <int N> GPD_ALWAYS_INLINE ScalarPack<N> &operator+=(ScalarPack<N> &a, const ScalarPack<N> &b)
{
  for (int l = 0; l < N; l++) a.v[l] = a.v[l] + b.v[l];
  return a;
}

typedef double HardwarePack2 __attribute__((vector_size(16)));
typedef double HardwarePack4 __attribute__((vector_size(32)));

template <class P> struct PackTraits;
template <int N> struct PackTraits<ScalarPack<N>> {
  static constexpr int lanes = N;
};
template <> struct PackTraits<HardwarePack2> {
  static constexpr int lanes = 2;
};
template <> struct PackTraits<HardwarePack4> {
  static constexpr int lanes = 4;
};

template <class P> GPD_ALWAYS_INLINE P pack_zero()
{
  P v;
  for (int l = 0; l < PackTraits<P>::lanes; l++) v[l] = 0.0;
  return v;
}

// D values from p, zero beyond: for a hardware pack wider than D, the lanes beyond D are
// read (p must have them) and then cleared.
template <class P, int D> GPD_ALWAYS_INLINE P pack_load(const double *p)
{
  constexpr int N = PackTraits<P>::lanes;
  P v;
  if constexpr (N == D) {
    __builtin_memcpy(&v, p, sizeof(v));
  } else if constexpr (sizeof(P) == N * sizeof(double) && !std::is_class<P>::value) {
    __builtin_memcpy(&v, p, sizeof(v));
    for (int l = D; l < N; l++) v[l] = 0.0;
  } else {
    for (int l = 0; l < N; l++) v[l] = l < D ? p[l] : 0.0;
  }
  return v;
}

// D values from p, zero beyond, without reading past p[D-1] (atom positions)
template <class P, int D> GPD_ALWAYS_INLINE P pack_point(const double *p)
{
  P v = pack_zero<P>();
  for (int l = 0; l < D; l++) v[l] = p[l];
  return v;
}

// a padded column (lanes beyond D are stored zero)
template <class P> GPD_ALWAYS_INLINE P pack_column(const double *p)
{
  P v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}

// ---------------------------------------------------------------------------------------
// The three loops for one particle, over pack type P
// ---------------------------------------------------------------------------------------

// Pass 1: G_i = sum_j x_ij (x) g_ij (row-major D x D); F_i = G_i L_i^T. x: 3 per particle.
// (The pair's reference rows: g_ij = w_ij X_ij.)
template <int D, class P> GPD_ALWAYS_INLINE void deformation_sum_with(const ActiveBonds &a, const double *x, int i, double *G)
{
  P acc[D];
  for (int p = 0; p < D; p++) acc[p] = pack_zero<P>();
  const double *xi = x + 3 * (std::size_t) i;
  const std::size_t r = a.row(i);
  const int n = a.count[i];
  const int *jj = a.partner + r;
  const double *w = a.w + r;
  const P x0iv = pack_column<P>(a.x0 + kReferenceStride * (std::size_t) i);
  for (int m = 0; m < n; m++) {
    const int j = jj[m];
    if (j < 0) continue;    // not an active bond
    const double *xj = x + 3 * (std::size_t) j;
    const P gm = w[m] * (pack_column<P>(a.x0 + kReferenceStride * (std::size_t) j) - x0iv);    // g_ij
    for (int p = 0; p < D; p++) acc[p] += (xj[p] - xi[p]) * gm;
  }
  for (int p = 0; p < D; p++)
    for (int q = 0; q < D; q++) G[D * p + q] = acc[p][q];
}

// Pass 2: hourglass sums of particle i (eqs. 12-13) over its active bonds whose partner is
// not a fragment. Fc: every particle's F as padded columns (kColumnBlock<D> doubles).
// Out: Q (row-major D x D), force (D); returns the particle's share of the energy
// sum_j k |e|^2 / 4 when Energy (each bond is seen from both ends).
// With Virial: W (row-major D x D) = sum_j x_ij (x) k e_ij, the hourglass bonds' part of
// the particle's virial sum (theory §2.8).
template <int D, class P, bool Energy, bool Virial = false>
GPD_ALWAYS_INLINE double hourglass_pass_with(const ActiveBonds &a, const double *x, const double *Fc,
                                             const int *fragment, int i, double *Q, double *force,
                                             double *W = nullptr)
{
  constexpr int L = kColumnLanes<D>;
  constexpr int B = kColumnBlock<D>;
  P q[D], Fi[D], w[D];
  for (int c = 0; c < D; c++) q[c] = w[c] = pack_zero<P>();
  P fe = pack_zero<P>(), ee = pack_zero<P>();    // ee: k e (x) e lane by lane, summed at the end
  const double *xi = x + 3 * (std::size_t) i;
  const P xiv = pack_point<P, D>(xi);
  const P x0iv = pack_column<P>(a.x0 + kReferenceStride * (std::size_t) i);
  for (int c = 0; c < D; c++) Fi[c] = pack_column<P>(Fc + (std::size_t) B * i + L * c);
  const std::size_t r = a.row(i);
  const int n = a.count[i];
  const int *jj = a.partner + r;
  const float *k = a.k + r;
  const double k_scale = a.k_scale;
  for (int m = 0; m < n; m++) {
    const int j = jj[m];
    if (j < 0 || fragment[j]) continue;    // not active; no hourglass term across a free fragment
    const double kw = k_scale * k[m];
    const P Xm = pack_column<P>(a.x0 + kReferenceStride * (std::size_t) j) - x0iv;    // X_ij
    const double *Fj = Fc + (std::size_t) B * j;
    P fx = Xm[0] * (Fi[0] + pack_column<P>(Fj));
    for (int c = 1; c < D; c++) fx += Xm[c] * (Fi[c] + pack_column<P>(Fj + L * c));
    const P xij = pack_point<P, D>(x + 3 * (std::size_t) j) - xiv;
    const P e = xij - 0.5 * fx;
    const P ke = kw * e;
    if constexpr (Energy) ee += ke * e;
    fe += ke;
    for (int c = 0; c < D; c++) q[c] += Xm[c] * ke;    // column c of k e (x) X
    if constexpr (Virial)
      for (int c = 0; c < D; c++) w[c] += xij[c] * ke;    // row c of x (x) k e
  }
  for (int p = 0; p < D; p++) {
    force[p] = fe[p];
    for (int c = 0; c < D; c++) Q[D * p + c] = q[c][p];
  }
  if constexpr (Virial)
    for (int p = 0; p < D; p++)
      for (int c = 0; c < D; c++) W[D * p + c] = w[p][c];
  double energy = 0.0;
  if constexpr (Energy)
    for (int p = 0; p < D; p++) energy += ee[p];
  return 0.25 * energy;
}

// Pass 3: f_i = V_i sum_j (A_i + A_j) g_ij (eq. 11). Ac: every particle's A as padded
// columns.
// With Virial: W (row-major D x D) = V_i sum_j x_ij (x) (A_i + A_j) g_ij, the stress part of
// the particle's virial sum (theory §2.8); x: positions, 3 per particle.
template <int D, class P, bool Virial = false>
GPD_ALWAYS_INLINE void stress_force_with(const ActiveBonds &a, const double *Ac, int i, double Vi, double *f,
                                         const double *x = nullptr, double *W = nullptr)
{
  constexpr int L = kColumnLanes<D>;
  constexpr int B = kColumnBlock<D>;
  P Ai[D], acc = pack_zero<P>(), w[D];
  for (int c = 0; c < D; c++) {
    Ai[c] = pack_column<P>(Ac + (std::size_t) B * i + L * c);
    w[c] = pack_zero<P>();
  }
  const std::size_t r = a.row(i);
  const int n = a.count[i];
  const int *jj = a.partner + r;
  const double *wr = a.w + r;
  const double *x0i = a.x0 + kReferenceStride * (std::size_t) i;
  for (int m = 0; m < n; m++) {
    const int j = jj[m];
    if (j < 0) continue;    // not an active bond
    const double *Aj = Ac + (std::size_t) B * j;
    const double *x0j = a.x0 + kReferenceStride * (std::size_t) j;
    double gm[D];    // g_ij
    for (int c = 0; c < D; c++) gm[c] = wr[m] * (x0j[c] - x0i[c]);
    P fij = gm[0] * (Ai[0] + pack_column<P>(Aj));
    for (int c = 1; c < D; c++) fij += gm[c] * (Ai[c] + pack_column<P>(Aj + L * c));
    acc += fij;
    if constexpr (Virial) {
      const double *xi = x + 3 * (std::size_t) i, *xj = x + 3 * (std::size_t) j;
      for (int c = 0; c < D; c++) w[c] += (xj[c] - xi[c]) * fij;    // row c of x (x) f
    }
  }
  for (int p = 0; p < D; p++) f[p] = Vi * acc[p];
  if constexpr (Virial)
    for (int p = 0; p < D; p++)
      for (int c = 0; c < D; c++) W[D * p + c] = Vi * w[p][c];
}

// ---------------------------------------------------------------------------------------
// The loops as called by the pair: one set of functions per instruction set, chosen once
// (bond_loops.cpp). Plain function pointers: a later Kokkos/GPU port replaces the table by
// kernels over the same flat arrays.
// ---------------------------------------------------------------------------------------

template <int D> struct BondLoops {
  void (*deformation_sum)(const ActiveBonds &, const double *x, int i, double *G) = nullptr;
  double (*hourglass)(const ActiveBonds &, const double *x, const double *Fc, const int *fragment, int i, double *Q,
                      double *force) = nullptr;
  double (*hourglass_energy)(const ActiveBonds &, const double *x, const double *Fc, const int *fragment, int i,
                             double *Q, double *force) = nullptr;
  void (*stress_force)(const ActiveBonds &, const double *Ac, int i, double Vi, double *f) = nullptr;
  // the same passes that also sum the particle's virial parts W (row-major D x D; pass 2 with
  // the energy): sum_j x_ij (x) f_ij of the hourglass and of the stress bond forces
  double (*hourglass_virial)(const ActiveBonds &, const double *x, const double *Fc, const int *fragment, int i,
                             double *Q, double *force, double *W) = nullptr;
  void (*stress_force_virial)(const ActiveBonds &, const double *Ac, int i, double Vi, double *f, const double *x,
                              double *W) = nullptr;
  const char *name = "";
};

// The fastest loops this CPU runs (wide = false: the portable ones); the same results.
template <int D> BondLoops<D> bond_loops(bool wide);
bool wide_vectors_available();

// Pass 1 with the portable loops (also used by fixes for other fields, e.g. velocities).
template <int D> inline void deformation_sum(const ActiveBonds &a, const double *x, int i, double *G)
{
  deformation_sum_with<D, ScalarPack<D>>(a, x, i, G);
}

// The force of one bond on i, stress part and hourglass part (for the virial, eqs. 11-12):
// f_ij = V_i (A_i + A_j) g_ij + k e_ij, the hourglass part only between two particles that
// are not fragments. Fc, Ac as padded columns. Entry m must be active (row_active).
template <int D>
inline void bond_force(const ActiveBonds &a, const double *x, const double *Fc, const double *Ac, const int *fragment,
                       int i, int m, double Vi, double *xij, double *fij)
{
  constexpr int L = kColumnLanes<D>;
  constexpr int B = kColumnBlock<D>;
  const std::size_t s = a.row(i) + m;
  const int j = a.partner[s];
  double X[D], g[D];
  row_reference_vector<D>(a, i, m, X);
  row_gradient<D>(a, i, m, g);
  const double *Ai = Ac + (std::size_t) B * i, *Aj = Ac + (std::size_t) B * j;
  const double *Fi = Fc + (std::size_t) B * i, *Fj = Fc + (std::size_t) B * j;
  const bool hg = !fragment[i] && !fragment[j] && a.k[s] != 0.0;    // as in pass 2
  for (int p = 0; p < D; p++) {
    xij[p] = x[3 * (std::size_t) j + p] - x[3 * (std::size_t) i + p];
    double fs = 0.0, fx = 0.0;
    for (int c = 0; c < D; c++) {
      fs += (Ai[L * c + p] + Aj[L * c + p]) * g[c];
      fx += (Fi[L * c + p] + Fj[L * c + p]) * X[c];
    }
    fij[p] = Vi * fs + (hg ? a.k_scale * a.k[s] * (xij[p] - 0.5 * fx) : 0.0);
  }
}

}    // namespace gpd

#endif
