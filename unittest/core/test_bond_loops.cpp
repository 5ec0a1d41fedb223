// The bond loops over rows of active bonds (core/bond_loops.h, theory section 2.11) against
// the reference passes of corrected_sph.h on an irregular cloud with broken bonds and fragments, and the
// portable loops against the wide-vector ones (the same bits).
#include "bond_cloud.h"
#include "bond_loops.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using gpd::Mat;
using gpd::Vec;

namespace {

template <int D> struct Scene {
  std::vector<Vec<D>> pts;
  std::vector<double> V;
  gpd::Kernel W{gpd::KernelType::CubicSpline, D, 1.3};
  std::unique_ptr<gpd_test::BondCloud<D>> cloud;
  std::vector<double> k_slot;                 // symmetric hourglass stiffness per slot
  std::vector<double> x;                      // current positions (3 per particle)
  std::vector<double> F9, A9;                 // row-major blocks in rows of 9
  std::vector<double> Fc, Ac;                 // padded columns
  std::vector<int> fragment;
  std::vector<double> w, constants, x0;
  std::vector<float> k;                       // the rows keep k_ij in single precision
  gpd::ActiveBonds rows;

  explicit Scene(unsigned seed, double k_scale = 1.0)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    const int n = D == 2 ? 8 : 5;
    for (int a = 0; a < n; a++)
      for (int b = 0; b < n; b++)
        for (int c = 0; c < (D == 3 ? n : 1); c++) {
          Vec<D> p;
          p[0] = a + 0.2 * u(rng);
          p[1] = b + 0.2 * u(rng);
          if constexpr (D == 3) p[2] = c + 0.2 * u(rng);
          pts.push_back(p);
          V.push_back(1.0 + 0.1 * u(rng));
        }
    // bonds broken by a symmetric pseudo-random rule
    cloud = std::make_unique<gpd_test::BondCloud<D>>(pts, V, W, [](int i, int j) { return (i * 7 + j * 7) % 11 == 0; });
    const int np = (int) pts.size();
    const gpd::BondTable t = cloud->table();
    k_slot.assign((size_t) np * t.slots, 0.0);
    for (int i = 0; i < np; i++)
      for (int q = 0; q < t.bonds(i); q++) {
        const int j = t.partner_of(i, q);
        // the same from both ends, and a float (the rows' precision), so the reference sees the same k
        k_slot[t.slot(i, q)] = (double) (float) (k_scale * (1.0 + 0.01 * ((i + j) % 5)));
      }
    Mat<D> Aff = Mat<D>::Identity();
    Aff(0, 1) = 0.03;
    Aff(1, 0) = -0.02;
    x = cloud->mapped(Aff, Vec<D>::Constant(0.7));
    for (int i = 0; i < np; i++)
      for (int d = 0; d < D; d++) x[3 * i + d] += 0.01 * u(rng);    // not affine
    F9.assign((size_t) 9 * np, 0.0);
    A9.assign((size_t) 9 * np, 0.0);
    fragment.assign(np, 0);
    for (int i = 0; i < np; i++) {
      for (int c = 0; c < D * D; c++) {
        F9[9 * i + c] = (c % (D + 1) == 0 ? 1.0 : 0.0) + 0.05 * u(rng);
        A9[9 * i + c] = u(rng);
      }
      fragment[i] = i % 13 == 5;
      if (fragment[i])
        for (int c = 0; c < D * D; c++) A9[9 * i + c] = 0.0;
    }
    constexpr int B = gpd::kColumnBlock<D>;
    Fc.assign((size_t) B * np, 0.0);
    Ac.assign((size_t) B * np, 0.0);
    for (int i = 0; i < np; i++) {
      gpd::to_columns<D>(&F9[9 * i], &Fc[B * i]);
      gpd::to_columns<D>(&A9[9 * i], &Ac[B * i]);
    }
    const size_t entries = (size_t) np * t.slots;
    w.assign(entries, 0.0);
    k.assign(entries, 0.0f);
    constants.assign((size_t) np * gpd::kRowConstants<D>, 0.0);
    x0.assign((size_t) gpd::kReferenceStride * np, 0.0);    // the loops' layout: x, y, z, 0
    for (int i = 0; i < np; i++)
      for (int d = 0; d < 3; d++) x0[gpd::kReferenceStride * i + d] = cloud->x0[3 * i + d];
    gpd::ActiveBondRows out{t.slots, w.data(), k.data(), constants.data(), x0.data()};
    for (int i = 0; i < np; i++)
      gpd::build_row<D>(t, i, out, [&](int q, int j, double &wi, double &kw) {
        wi = gpd::kernel_gradient_weight(W, V[j], t.ref_length(i, q));
        kw = k_slot[t.slot(i, q)];
      });
    rows = gpd::ActiveBonds{t.slots, t.count, t.partner, w.data(), k.data(), constants.data(), x0.data()};
  }
  int size() const { return (int) pts.size(); }
};

template <int D> double rel(const Mat<D> &a, const Mat<D> &b)
{
  return (a - b).norm() / std::max(1.0, b.norm());
}

template <int D> void compare_with_reference(bool wide)
{
  Scene<D> s(11 + D);
  const gpd::BondTable t = s.cloud->table();
  const gpd::BondLoops<D> loops = gpd::bond_loops<D>(wide);
  auto none = [](int, const Vec<D> &, const Vec<D> &) {};
  int active_to_fragment = 0;
  for (int i = 0; i < s.size(); i++) {
    // pass 1 (with L = I the deformation gradient is the sum G itself)
    double G[D * D];
    loops.deformation_sum(s.rows, s.x.data(), i, G);
    const Mat<D> Gref = gpd::particle_deformation_gradient<D>(t, s.cloud->g.data(), s.x.data(), i, Mat<D>::Identity());
    EXPECT_LT(rel<D>(gpd::load_block<D>(G), Gref), 1e-13) << i;
    // the shape matrix from the row
    double M[D * D];
    gpd::row_shape_matrix<D>(s.rows, i, M);
    EXPECT_LT(rel<D>(gpd::load_block<D>(M), gpd::shape_matrix<D>(t, s.cloud->g.data(), i)), 1e-14);
    // pass 2
    if (s.fragment[i]) continue;
    double Q[D * D], fh[D];
    const double e = loops.hourglass_energy(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q, fh);
    const gpd::HourglassSums<D> h = gpd::hourglass_sums<D>(t, s.k_slot.data(), s.x.data(), s.F9.data(), 9,
                                                           s.fragment.data(), i, gpd::load_block<D>(&s.F9[9 * i]), none);
    EXPECT_LT(rel<D>(gpd::load_block<D>(Q), h.Q), 1e-12) << i;
    EXPECT_LT((Eigen::Map<Vec<D>>(fh) - h.force).norm() / std::max(1.0, h.force.norm()), 1e-12) << i;
    EXPECT_NEAR(e, h.energy, 1e-13 * std::max(1.0, h.energy)) << i;
    double Q2[D * D], fh2[D];
    loops.hourglass(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q2, fh2);
    for (int c = 0; c < D * D; c++) EXPECT_EQ(Q2[c], Q[c]);    // the energy does not change the sums
    // pass 3
    double f[D];
    const double Vi = s.V[i];
    loops.stress_force(s.rows, s.Ac.data(), i, Vi, f);
    const Vec<D> fref = gpd::particle_bond_forces<D>(
        t, s.cloud->g.data(), s.x.data(), s.A9.data(), 9, i, Vi, [](int, const Vec<D> &, const Vec<D> &, Vec<D> &) {},
        none);
    EXPECT_LT((Eigen::Map<Vec<D>>(f) - fref).norm() / std::max(1.0, fref.norm()), 1e-12) << i;
    for (int m = 0; m < s.rows.count[i]; m++)
      if (gpd::row_active(s.rows, i, m)) active_to_fragment += s.fragment[s.rows.partner[s.rows.row(i) + m]];
  }
  EXPECT_GT(active_to_fragment, 0);    // the fragment branch was exercised
}

}    // namespace

TEST(BondLoops, EqualTheReferencePasses2D) { compare_with_reference<2>(false); }
TEST(BondLoops, EqualTheReferencePasses3D) { compare_with_reference<3>(false); }
TEST(BondLoops, WideEqualTheReferencePasses3D) { compare_with_reference<3>(true); }

// The virial parts summed in passes 2 and 3 (W = sum_j x_ij (x) f_ij) against the forces of
// the single bonds (bond_force, the reference of the virial before 22 Dec), and the forces of
// the virial variants are the plain passes' to the bit.
template <int D> void virial_in_passes(bool wide)
{
  Scene<D> s(17 + D);
  const gpd::BondLoops<D> loops = gpd::bond_loops<D>(wide);
  int checked = 0;
  for (int i = 0; i < s.size(); i++) {
    const double Vi = s.V[i];
    double W[D * D] = {}, Whg[D * D] = {}, Ws[D * D], Q[D * D], Q2[D * D], fh[D], fh2[D], f[D], f2[D];
    if (!s.fragment[i]) {    // the pair runs pass 2 for particles that are not fragments
      const double e = loops.hourglass_virial(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q, fh, Whg);
      EXPECT_EQ(e, loops.hourglass_energy(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q2, fh2));
      for (int c = 0; c < D * D; c++) EXPECT_EQ(Q[c], Q2[c]);
      for (int d = 0; d < D; d++) EXPECT_EQ(fh[d], fh2[d]);
    }
    loops.stress_force_virial(s.rows, s.Ac.data(), i, Vi, f, s.x.data(), Ws);
    loops.stress_force(s.rows, s.Ac.data(), i, Vi, f2);
    for (int d = 0; d < D; d++) EXPECT_EQ(f[d], f2[d]);
    for (int c = 0; c < D * D; c++) W[c] = Whg[c] + Ws[c];
    Mat<D> ref = Mat<D>::Zero();
    for (int m = 0; m < s.rows.count[i]; m++) {
      if (!gpd::row_active(s.rows, i, m)) continue;
      double xij[D], fij[D];
      gpd::bond_force<D>(s.rows, s.x.data(), s.Fc.data(), s.Ac.data(), s.fragment.data(), i, m, Vi, xij, fij);
      ref += Eigen::Map<Vec<D>>(xij) * Eigen::Map<Vec<D>>(fij).transpose();
    }
    EXPECT_LT(rel<D>(gpd::load_block<D>(W), ref), 1e-12) << i;
    checked += ref.norm() > 0.0;
  }
  EXPECT_GT(checked, s.size() / 2);
}

TEST(BondLoops, VirialInThePasses2D) { virial_in_passes<2>(false); }
TEST(BondLoops, VirialInThePasses3D) { virial_in_passes<3>(false); }
TEST(BondLoops, WideVirialInThePasses3D) { virial_in_passes<3>(true); }

// The portable and the wide loops give the same bits (no fused multiply-add, same order).
TEST(BondLoops, WideVectorsGiveTheSameBits)
{
  if (!gpd::wide_vectors_available()) GTEST_SKIP() << "this CPU has no AVX2: only the portable loops exist";
  Scene<3> s(5);
  const gpd::BondLoops<3> narrow = gpd::bond_loops<3>(false), wide = gpd::bond_loops<3>(true);
  EXPECT_STRNE(narrow.name, wide.name);
  for (int i = 0; i < s.size(); i++) {
    double G1[9], G2[9], Q1[9], Q2[9], f1[3], f2[3], h1[3], h2[3];
    narrow.deformation_sum(s.rows, s.x.data(), i, G1);
    wide.deformation_sum(s.rows, s.x.data(), i, G2);
    const double e1 = narrow.hourglass_energy(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q1, h1);
    const double e2 = wide.hourglass_energy(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q2, h2);
    narrow.stress_force(s.rows, s.Ac.data(), i, 1.3, f1);
    wide.stress_force(s.rows, s.Ac.data(), i, 1.3, f2);
    EXPECT_EQ(e1, e2);
    for (int c = 0; c < 9; c++) {
      EXPECT_EQ(G1[c], G2[c]);
      EXPECT_EQ(Q1[c], Q2[c]);
    }
    for (int d = 0; d < 3; d++) {
      EXPECT_EQ(h1[d], h2[d]);
      EXPECT_EQ(f1[d], f2[d]);
    }
  }
}

// Without hourglass stiffness the hourglass sums vanish exactly (the pair then skips the pass).
TEST(BondLoops, NoHourglassStiffnessNoHourglassTerm)
{
  Scene<3> s(3, 0.0);
  const gpd::BondLoops<3> loops = gpd::bond_loops<3>(true);
  for (int i = 0; i < s.size(); i++) {
    double Q[9], fh[3];
    EXPECT_EQ(loops.hourglass_energy(s.rows, s.x.data(), s.Fc.data(), s.fragment.data(), i, Q, fh), 0.0);
    for (int c = 0; c < 9; c++) EXPECT_EQ(Q[c], 0.0);
    for (int d = 0; d < 3; d++) EXPECT_EQ(fh[d], 0.0);
  }
}

// An affine motion: the hourglass error vanishes and pass 1 gives F = A exactly (patch test).
TEST(BondLoops, AffineMotionIsExact)
{
  Scene<3> s(9);
  Mat<3> A;
  A << 1.01, 0.02, -0.01, 0.0, 0.99, 0.03, 0.01, -0.02, 1.02;
  const std::vector<double> x = s.cloud->mapped(A, Vec<3>(0.3, -0.2, 0.1));
  const gpd::BondTable t = s.cloud->table();
  const gpd::BondLoops<3> loops = gpd::bond_loops<3>(true);
  std::vector<double> Fc(gpd::kColumnBlock<3> * (size_t) s.size());
  std::vector<int> none(s.size(), 0);
  double A9[9];
  gpd::store_block<3>(A, A9);
  for (int i = 0; i < s.size(); i++) gpd::to_columns<3>(A9, &Fc[gpd::kColumnBlock<3> * (size_t) i]);
  for (int i = 0; i < s.size(); i++) {
    double G[9], M[9];
    loops.deformation_sum(s.rows, x.data(), i, G);
    gpd::row_shape_matrix<3>(s.rows, i, M);
    Mat<3> L;
    if (!gpd::correction_from_shape<3>(gpd::load_block<3>(M), L)) continue;
    EXPECT_LT((gpd::deformation_gradient<3>(gpd::load_block<3>(G), L) - A).norm(), 1e-13);
    double Q[9], fh[3];
    const double e = loops.hourglass_energy(s.rows, x.data(), Fc.data(), none.data(), i, Q, fh);
    EXPECT_LT(e, 1e-26);
    EXPECT_LT(Eigen::Map<Vec<3>>(fh).norm(), 1e-12);
  }
  (void) t;
}
