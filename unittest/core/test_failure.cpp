// Bond failure of fix gpd/damage (core/failure.h, covering_cone.h, heterogeneity.h, flaw.h):
// plane traction, onset decision with the Weibull factor, the deterministic pair random
// numbers, and the flaw geometry.
#include "covering_cone.h"
#include "failure.h"
#include "flaw.h"
#include "heterogeneity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

using gpd::Onset;
using gpd::PlaneTraction;

namespace {

// Onset of a plane from the code under test: the failure ratio of eq. 22a reaches 1.
Onset onset(const gpd::HoekBrown &hb, double sigma_t, double lambda, const PlaneTraction &tr)
{
  const gpd::PlaneFailure pf = gpd::plane_failure(hb, sigma_t, lambda, tr);
  return pf.ratio >= 1.0 ? pf.mode : Onset::None;
}

// Onset written from its definition (theory §3.3): tension when sigma_n / lambda >= sigma_t;
// beyond the tip of the envelope only the cut-off; shear when tau / lambda reaches the
// envelope at the plane's normal stress.
Onset reference_onset(const gpd::HoekBrown &hb, double sigma_t, double lambda, const PlaneTraction &tr)
{
  const double sn = tr.sigma_n / lambda, tau = tr.tau / lambda;
  if (sn >= sigma_t) return Onset::Tension;
  if (sn >= hb.tensile_limit()) return Onset::None;
  if (tau > 0.0 && tau >= hb.shear_strength(-sn)) return Onset::Shear;
  return Onset::None;
}

}    // namespace

namespace {

using gpd::Mat3;
using gpd::Onset;
using gpd::PlaneTraction;
using gpd::Vec3;

gpd::HoekBrown make_hb(double sigma_c, double m_b, double s, double a)
{
  gpd::HoekBrown hb;
  hb.sigma_c = sigma_c;
  hb.m_b = m_b;
  hb.s = s;
  hb.a = a;
  return hb;
}

}    // namespace

// ---- plane traction ---------------------------------------------------------------

TEST(BondFailure, PlaneTractionUniaxialTension)
{
  const double s = 3.5e6;
  Mat3 sig = Mat3::Zero();
  sig(0, 0) = s;
  PlaneTraction tr = gpd::plane_traction(sig, Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(tr.sigma_n, s);
  EXPECT_EQ(tr.tau, 0.0);
  tr = gpd::plane_traction(sig, Vec3(-1, 0, 0));    // the other end of the bond
  EXPECT_DOUBLE_EQ(tr.sigma_n, s);
  EXPECT_EQ(tr.tau, 0.0);
  tr = gpd::plane_traction(sig, Vec3(0, 1, 0));
  EXPECT_EQ(tr.sigma_n, 0.0);
  EXPECT_EQ(tr.tau, 0.0);
  const double r = 1.0 / std::sqrt(2.0);
  tr = gpd::plane_traction(sig, Vec3(r, r, 0));
  EXPECT_NEAR(tr.sigma_n, 0.5 * s, 1e-15 * s);
  EXPECT_NEAR(tr.tau, 0.5 * s, 1e-15 * s);
  tr = gpd::plane_traction(sig, Vec3(r, 0, -r));
  EXPECT_NEAR(tr.sigma_n, 0.5 * s, 1e-15 * s);
  EXPECT_NEAR(tr.tau, 0.5 * s, 1e-15 * s);
  // uniaxial compression at angle theta from the load: sn = -p cos^2, tau = p sin cos
  const double p = 2e7, th = 0.3;
  sig = Mat3::Zero();
  sig(1, 1) = -p;
  tr = gpd::plane_traction(sig, Vec3(std::sin(th), std::cos(th), 0));
  EXPECT_NEAR(tr.sigma_n, -p * std::cos(th) * std::cos(th), 1e-14 * p);
  EXPECT_NEAR(tr.tau, p * std::sin(th) * std::cos(th), 1e-14 * p);
}

TEST(BondFailure, PlaneTractionPureShearAndRandomStates)
{
  const double t = 4e6;
  Mat3 sig = Mat3::Zero();
  sig(0, 1) = sig(1, 0) = t;
  PlaneTraction tr = gpd::plane_traction(sig, Vec3(1, 0, 0));
  EXPECT_EQ(tr.sigma_n, 0.0);
  EXPECT_DOUBLE_EQ(tr.tau, t);
  const double r = 1.0 / std::sqrt(2.0);
  tr = gpd::plane_traction(sig, Vec3(r, r, 0));    // principal direction
  EXPECT_NEAR(tr.sigma_n, t, 1e-15 * t);
  EXPECT_NEAR(tr.tau, 0.0, 1e-15 * t);

  // random symmetric stress, random unit n: sigma_n = n.sigma.n, tau^2 = |sigma n|^2 - sigma_n^2,
  // the same for n and -n; hydrostatic stress has no shear on any plane
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    Mat3 a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = 1e7 * g(rng);
    sig = 0.5 * (a + a.transpose());
    Vec3 n(g(rng), g(rng), g(rng));
    n.normalize();
    double sn = 0.0, tt = 0.0;
    for (int i = 0; i < 3; ++i) {
      double ti = 0.0;
      for (int j = 0; j < 3; ++j) ti += sig(i, j) * n[j];
      tt += ti * ti;
      for (int j = 0; j < 3; ++j) sn += n[i] * sig(i, j) * n[j];
    }
    tr = gpd::plane_traction(sig, n);
    const double scale = sig.norm();
    EXPECT_NEAR(tr.sigma_n, sn, 1e-14 * scale);
    // compare tau^2 (the square root of a difference loses digits when tau is small)
    EXPECT_NEAR(tr.tau * tr.tau, tt - sn * sn, 1e-13 * scale * scale);
    EXPECT_GE(tr.tau, 0.0);
    const PlaneTraction back = gpd::plane_traction(sig, -n);
    EXPECT_EQ(back.sigma_n, tr.sigma_n);
    EXPECT_EQ(back.tau, tr.tau);
    const PlaneTraction hyd = gpd::plane_traction(-3e6 * Mat3::Identity(), n);
    EXPECT_NEAR(hyd.sigma_n, -3e6, 1e-15 * 3e6);
    EXPECT_NEAR(hyd.tau, 0.0, 1e-15 * 3e6);
  }
}

// ---- onset ------------------------------------------------------------------------

TEST(BondFailure, OnsetTensionShearNone)
{
  const gpd::HoekBrown hb = make_hb(100e6, 10.0, 1.0, 0.5);    // tensile limit 10 MPa
  const double st = 5e6;
  EXPECT_EQ(onset(hb, st, 1.0, {5e6, 0.0}), Onset::Tension);    // >= sigma_t
  EXPECT_EQ(onset(hb, st, 1.0, {6e6, 1e5}), Onset::Tension);
  EXPECT_EQ(onset(hb, st, 1.0, {4.99e6, 0.0}), Onset::None);
  EXPECT_EQ(onset(hb, st, 1.0, {0.0, 0.0}), Onset::None);
  EXPECT_EQ(onset(hb, st, 1.0, {-300e6, 0.0}), Onset::None);    // hydrostatic-like
  // shear: tau at the envelope of the (compressive) normal stress of the plane
  for (double sn : {-50e6, -20e6, -1e6, 0.0, 2e6, 4.9e6}) {
    const double t0 = hb.shear_strength(-sn);
    ASSERT_GT(t0, 0.0);
    EXPECT_EQ(onset(hb, st, 1.0, {sn, t0 * (1.0 + 1e-9)}), Onset::Shear) << "sn = " << sn;
    EXPECT_EQ(onset(hb, st, 1.0, {sn, t0}), Onset::Shear) << "sn = " << sn;    // >=
    EXPECT_EQ(onset(hb, st, 1.0, {sn, t0 * (1.0 - 1e-9)}), Onset::None) << "sn = " << sn;
  }
  // more compression, more strength: the same tau fails at low but not at high confinement
  const double tau = hb.shear_strength(10e6);
  EXPECT_EQ(onset(hb, st, 1.0, {-5e6, tau}), Onset::Shear);
  EXPECT_EQ(onset(hb, st, 1.0, {-20e6, tau}), Onset::None);
}

// lambda scales both strengths: onset(hb, sigma_t, lambda, tr) is the onset of the material
// with sigma_c and sigma_t multiplied by lambda (HB is homogeneous of degree 1 in the
// stresses and sigma_c), i.e. of the state tr / lambda.
TEST(BondFailure, OnsetLambdaScaling)
{
  const gpd::HoekBrown hb = make_hb(100e6, 10.0, 1.0, 0.5);
  const double st = 5e6;
  EXPECT_EQ(onset(hb, st, 2.0, {9e6, 0.0}), Onset::None);
  EXPECT_EQ(onset(hb, st, 2.0, {10e6, 0.0}), Onset::Tension);
  EXPECT_EQ(onset(hb, st, 0.5, {2.4e6, 0.0}), Onset::None);
  EXPECT_EQ(onset(hb, st, 0.5, {2.6e6, 0.0}), Onset::Tension);
  const double t20 = hb.shear_strength(20e6);
  EXPECT_EQ(onset(hb, st, 2.0, {-40e6, 2.0 * t20 * (1.0 + 1e-9)}), Onset::Shear);
  EXPECT_EQ(onset(hb, st, 2.0, {-40e6, 2.0 * t20 * (1.0 - 1e-9)}), Onset::None);
  EXPECT_EQ(onset(hb, st, 0.5, {-10e6, 0.5 * t20 * (1.0 + 1e-9)}), Onset::Shear);
  EXPECT_EQ(onset(hb, st, 0.5, {-10e6, 0.5 * t20 * (1.0 - 1e-9)}), Onset::None);

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int nshear = 0, ntension = 0, nnone = 0;
  for (int k = 0; k < 5000; ++k) {
    const double lambda = std::exp(2.0 * (u01(rng) - 0.5));    // 0.37 .. 2.7
    const double sn = -80e6 + 95e6 * u01(rng), tau = 60e6 * u01(rng);
    const gpd::HoekBrown scaled = make_hb(lambda * hb.sigma_c, hb.m_b, hb.s, hb.a);
    const Onset a = onset(hb, st, lambda, {sn, tau});
    const Onset b = onset(scaled, lambda * st, 1.0, {sn, tau});
    // ties at the boundary are measure zero; compare decisions away from it
    const double margin_t = std::fabs(sn / lambda - st) / st;
    const double ts = scaled.shear_strength(-sn);
    const double margin_s = ts > 0.0 ? std::fabs(tau - ts) / ts : 1.0;
    if (margin_t < 1e-9 || margin_s < 1e-9) continue;
    EXPECT_EQ(a, b) << "lambda " << lambda << " sn " << sn << " tau " << tau;
    (a == Onset::Shear ? nshear : a == Onset::Tension ? ntension : nnone)++;
  }
  EXPECT_GT(nshear, 100);
  EXPECT_GT(ntension, 100);
  EXPECT_GT(nnone, 100);
}

// ---- pair random numbers and Weibull factors ----------------------------------------

TEST(BondFailure, PairUniformSymmetricInOpenUnitInterval)
{
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<std::int64_t> tag(1, 10000000);
  for (int k = 0; k < 100000; ++k) {
    const std::int64_t a = tag(rng), b = tag(rng);
    const std::uint64_t seed = 1 + (rng() % 1000000);
    const double u = gpd::pair_uniform(seed, a, b);
    ASSERT_EQ(u, gpd::pair_uniform(seed, b, a)) << a << " " << b;
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(BondFailure, PairUniformSeedsDifferAndMeanIsHalf)
{
  // lattice-like neighbour pairs (i, i + d): correlated inputs, as in a real scene
  const int n = 100000;
  double sum1 = 0.0, sum2 = 0.0, sq1 = 0.0;
  int same = 0;
  std::set<double> values;
  for (int k = 0; k < n; ++k) {
    const std::int64_t i = 1 + k / 4, j = i + 1 + (k % 4) * 29;
    const double u1 = gpd::pair_uniform(12345, i, j), u2 = gpd::pair_uniform(12346, i, j);
    if (u1 == u2) ++same;
    sum1 += u1;
    sq1 += u1 * u1;
    sum2 += u2;
    values.insert(u1);
  }
  EXPECT_EQ(same, 0);
  EXPECT_EQ((int) values.size(), n);    // different pairs, different numbers
  // std of the mean of U(0,1) over 1e5 samples: 0.29 / 316 = 9e-4; 5 sigma
  EXPECT_NEAR(sum1 / n, 0.5, 4.5e-3);
  EXPECT_NEAR(sum2 / n, 0.5, 4.5e-3);
  EXPECT_NEAR(sq1 / n - (sum1 / n) * (sum1 / n), 1.0 / 12.0, 2e-3);
  // pairs (i, j) and (i, j') with the same seed are not the same either
  EXPECT_NE(gpd::pair_uniform(1, 5, 6), gpd::pair_uniform(1, 5, 7));
  EXPECT_NE(gpd::pair_uniform(1, 5, 6), gpd::pair_uniform(1, 6, 7));
}

TEST(BondFailure, WeibullFactorHasUnitMean)
{
  for (double m : {3.0, 10.0}) {
    const int n = 100000;
    double sum = 0.0, sq = 0.0;
    for (int k = 0; k < n; ++k) {
      const double lam = gpd::WeibullScale(m)(gpd::pair_uniform(777, k + 1, k + 2 + k % 7));
      ASSERT_GT(lam, 0.0);
      ASSERT_TRUE(std::isfinite(lam));
      sum += lam;
      sq += lam * lam;
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, 1.0, 0.01) << "m = " << m;
    // coefficient of variation of a Weibull variable: sqrt(G(1 + 2/m) / G(1 + 1/m)^2 - 1)
    const double g1 = std::tgamma(1.0 + 1.0 / m), g2 = std::tgamma(1.0 + 2.0 / m);
    const double cv = std::sqrt(g2 / (g1 * g1) - 1.0);
    const double cv_mc = std::sqrt(sq / n - mean * mean) / mean;
    EXPECT_NEAR(cv_mc, cv, 0.03 * cv) << "m = " << m;
    std::printf("[ WB ] m = %g: mean %.4f, cv %.4f (expected %.4f)\n", m, mean, cv_mc, cv);
  }
  // the factor at u = exp(-1) is 1 / Gamma(1 + 1/m); it decreases with u
  EXPECT_NEAR(gpd::WeibullScale(6.0)(std::exp(-1.0)), 1.0 / std::tgamma(1.0 + 1.0 / 6.0), 1e-14);
  EXPECT_GT(gpd::WeibullScale(6.0)(0.1), gpd::WeibullScale(6.0)(0.9));
}

// Issue 11: a modulus so small that most bonds get almost no strength is refused, one
// below 1 is warned about; the fractions in the messages follow the distribution
TEST(BondFailure, WeibullModulusBounds)
{
  EXPECT_EQ(gpd::check_weibull_modulus(6.0), gpd::WeibullCheck::Ok);
  EXPECT_EQ(gpd::check_weibull_modulus(1.0), gpd::WeibullCheck::Ok);
  EXPECT_EQ(gpd::check_weibull_modulus(0.99), gpd::WeibullCheck::Warn);
  EXPECT_EQ(gpd::check_weibull_modulus(0.5), gpd::WeibullCheck::Warn);
  EXPECT_EQ(gpd::check_weibull_modulus(0.49), gpd::WeibullCheck::Error);
  EXPECT_EQ(gpd::check_weibull_modulus(0.01), gpd::WeibullCheck::Error);
  EXPECT_EQ(gpd::check_weibull_modulus(1e-300), gpd::WeibullCheck::Error);
  EXPECT_EQ(gpd::check_weibull_modulus(std::nan("")), gpd::WeibullCheck::Error);
  // 1 - exp(-(0.01 Gamma(1 + 1/m))^m): m = 1 -> 1 - exp(-0.01), m = 0.5 -> 1 - exp(-sqrt(0.02))
  EXPECT_NEAR(gpd::weibull_fraction_below(1.0, 0.01), 1.0 - std::exp(-0.01), 1e-15);
  EXPECT_NEAR(gpd::weibull_fraction_below(0.5, 0.01), 1.0 - std::exp(-std::sqrt(0.02)), 1e-14);
  EXPECT_GT(gpd::weibull_fraction_below(0.01, 0.01), 0.999);
  EXPECT_LT(gpd::weibull_fraction_below(6.0, 0.01), 1e-10);
  // against the sampled factors at m = 0.5
  const gpd::WeibullScale w(0.5);
  int below = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k)
    if (w(gpd::pair_uniform(99, k + 1, k + 2)) < 0.01) ++below;
  EXPECT_NEAR((double) below / n, gpd::weibull_fraction_below(0.5, 0.01), 0.005);
}

// ---- flaw geometry ------------------------------------------------------------------

TEST(BondFailure, SegmentCrossesSegment2d)
{
  auto cross = [](double px, double py, double qx, double qy, double ax, double ay, double bx, double by) {
    const double P[2] = {px, py}, Q[2] = {qx, qy}, A[2] = {ax, ay}, B[2] = {bx, by};
    return gpd::segment_crosses_segment_2d(P, Q, A, B);
  };
  // crossing (an X), in both directions of either segment
  EXPECT_TRUE(cross(0, 0, 2, 2, 0, 2, 2, 0));
  EXPECT_TRUE(cross(2, 2, 0, 0, 0, 2, 2, 0));
  EXPECT_TRUE(cross(0, 0, 2, 2, 2, 0, 0, 2));
  EXPECT_TRUE(cross(1.0, -1e-3, 1.0, 1e-3, 0.0, 0.0, 3.0, 0.0));    // short bond across a long flaw
  // not crossing: disjoint, beyond the flaw's end, on one side of it
  EXPECT_FALSE(cross(0, 0, 1, 1, 3, 0, 4, 1));
  EXPECT_FALSE(cross(4.0, -1.0, 4.0, 1.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_FALSE(cross(1.0, 0.5, 1.0, 2.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_FALSE(cross(1.0, -2.0, 1.0, -0.5, 0.0, 0.0, 3.0, 0.0));
  // touching (endpoints included): a bond end on the flaw, the flaw's end on the bond,
  // end on end
  EXPECT_TRUE(cross(1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_TRUE(cross(1.0, -1.0, 1.0, 0.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_TRUE(cross(3.0, -1.0, 3.0, 1.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_TRUE(cross(0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_TRUE(cross(0.25, 0.25, 0.25, 1.0, 0.0, 0.0, 1.0, 1.0));
  // parallel: offset, and collinear (a bond along a flaw does not cross it)
  EXPECT_FALSE(cross(0.0, 1.0, 3.0, 1.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_FALSE(cross(1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 0.0));
  EXPECT_FALSE(cross(0.0, 0.0, 1.0, 1.0, 0.5, 0.5, 2.0, 2.0));
}

TEST(BondFailure, SegmentCrossesRectangle3d)
{
  // rectangle z = 1, x in [0, 2], y in [0, 1]
  const double C[3] = {0.0, 0.0, 1.0}, U[3] = {2.0, 0.0, 0.0}, V[3] = {0.0, 1.0, 0.0};
  auto cross = [&](double px, double py, double pz, double qx, double qy, double qz) {
    const double P[3] = {px, py, pz}, Q[3] = {qx, qy, qz};
    return gpd::segment_crosses_rectangle_3d(P, Q, C, U, V);
  };
  EXPECT_TRUE(cross(1.0, 0.5, 0.0, 1.0, 0.5, 2.0));
  EXPECT_TRUE(cross(1.0, 0.5, 2.0, 1.0, 0.5, 0.0));
  EXPECT_TRUE(cross(0.2, 0.1, 0.5, 1.8, 0.9, 1.5));       // oblique
  EXPECT_FALSE(cross(3.0, 0.5, 0.0, 3.0, 0.5, 2.0));      // beside the rectangle
  EXPECT_FALSE(cross(1.0, -0.5, 0.0, 1.0, -0.5, 2.0));
  EXPECT_FALSE(cross(1.0, 0.5, 0.0, 1.0, 0.5, 0.9));      // stops short of the plane
  EXPECT_FALSE(cross(1.0, 0.5, 1.1, 1.0, 0.5, 3.0));      // on one side
  EXPECT_FALSE(cross(2.5, 0.5, 0.0, 3.0, 0.5, 2.0));      // meets the plane outside, at x = 2.75
  // touching: an end on the rectangle, through its edge, through its corner
  EXPECT_TRUE(cross(1.0, 0.5, 1.0, 1.0, 0.5, 2.0));
  EXPECT_TRUE(cross(1.0, 0.5, 0.0, 1.0, 0.5, 1.0));
  EXPECT_TRUE(cross(2.0, 0.5, 0.0, 2.0, 0.5, 2.0));
  EXPECT_TRUE(cross(0.0, 0.0, 0.0, 0.0, 0.0, 2.0));
  EXPECT_TRUE(cross(1.0, 1.0, 0.0, 1.0, 1.0, 2.0));
  // parallel to the plane: offset, and lying in it
  EXPECT_FALSE(cross(0.5, 0.5, 1.5, 1.5, 0.5, 1.5));
  EXPECT_FALSE(cross(0.5, 0.5, 1.0, 1.5, 0.5, 1.0));
  // a parallelogram (C + s U + t V with U, V not orthogonal): inside and outside of it
  // within its bounding box
  const double U2[3] = {1.0, 0.0, 0.0}, V2[3] = {1.0, 1.0, 0.0};
  auto cross2 = [&](double x, double y) {
    const double P[3] = {x, y, 0.5}, Q[3] = {x, y, 1.5};
    return gpd::segment_crosses_rectangle_3d(P, Q, C, U2, V2);
  };
  EXPECT_TRUE(cross2(1.2, 0.5));     // s = 0.7, t = 0.5
  EXPECT_FALSE(cross2(1.8, 0.5));    // s = 1.3
  EXPECT_FALSE(cross2(0.2, 0.5));    // s = -0.3
  EXPECT_TRUE(cross2(1.9, 0.95));    // s = 0.95, t = 0.95
  // orientation of the rectangle does not matter (U and V swapped: normal reversed)
  {
    const double P[3] = {0.2, 0.1, 0.5}, Q[3] = {1.8, 0.9, 1.5};
    EXPECT_TRUE(gpd::segment_crosses_rectangle_3d(P, Q, C, V, U));
  }
}

// ---- failure ratio, cone of planes (eqs. 22a-22d) -----------------------------------

namespace {

// a stress (tension positive) with principal values s_a, s_b, s_c along a random rotation
Mat3 rotated_stress(std::mt19937 &rng, double s_a, double s_b, double s_c, bool in_plane)
{
  std::uniform_real_distribution<double> ang(0.0, 2.0 * M_PI);
  Mat3 R;
  if (in_plane)
    R = Eigen::AngleAxisd(ang(rng), Vec3::UnitZ()).toRotationMatrix();
  else
    R = (Eigen::AngleAxisd(ang(rng), Vec3::UnitZ()) * Eigen::AngleAxisd(ang(rng), Vec3::UnitY()) *
         Eigen::AngleAxisd(ang(rng), Vec3::UnitX()))
            .toRotationMatrix();
  return R * Vec3(s_a, s_b, s_c).asDiagonal() * R.transpose();
}

}    // namespace

TEST(BondFailure, PlaneFailureRatioAgreesWithOnset)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const gpd::HoekBrown hb = make_hb(100e6, 15.0, 1.0, 0.5);
  for (int c = 0; c < 2000; ++c) {
    const Mat3 sig = rotated_stress(rng, 8e6 * u(rng), 60e6 * u(rng), 150e6 * u(rng), false);
    Vec3 n(u(rng), u(rng), u(rng));
    n.normalize();
    const PlaneTraction tr = gpd::plane_traction(sig, n);
    for (double lambda : {1.0, 0.7, 1.3}) {
      const Onset on = reference_onset(hb, 5e6, lambda, tr);
      const gpd::PlaneFailure pf = gpd::plane_failure(hb, 5e6, lambda, tr);
      EXPECT_EQ(on != Onset::None, pf.ratio >= 1.0);
      if (on != Onset::None) EXPECT_EQ(on, pf.mode);
    }
  }
}

// With a cone of 90 degrees every bond sees the worst plane: a state on the principal
// Hoek-Brown criterion has ratio 1 (to 1e-8), and 0.99 / 1.01 of it lies inside / outside.
TEST(BondFailure, FullConeReproducesPrincipalCriterion)
{
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst = 0.0;
  for (int dim : {3, 2}) {
    for (int c = 0; c < 1000; ++c) {
      const gpd::HoekBrown hb =
          make_hb(50e6 + 200e6 * u01(rng), 2.0 + 30.0 * u01(rng), 0.05 + 0.95 * u01(rng), 0.5 + 0.15 * u01(rng));
      const double tl = hb.tensile_limit();
      const double s3 = -0.95 * tl + u01(rng) * (0.5 * hb.sigma_c + 0.95 * tl);    // compression positive
      const double s1 = hb.principal_strength(s3);
      const double s2 = s3 + u01(rng) * (s1 - s3);
      // tension positive; in 2D the intermediate stress is the out-of-plane one
      const Mat3 sig = dim == 3 ? rotated_stress(rng, -s1, -s2, -s3, false) : rotated_stress(rng, -s1, -s3, -s2, true);
      Vec3 n(u01(rng) - 0.5, u01(rng) - 0.5, dim == 3 ? u01(rng) - 0.5 : 0.0);
      n.normalize();
      const double ratio = gpd::bond_failure(hb, tl, 1.0, sig, n, 0.5 * M_PI, dim).ratio;
      worst = std::max(worst, std::fabs(ratio - 1.0));
      EXPECT_NEAR(ratio, 1.0, 1e-8) << "dim " << dim << " case " << c << " s3' " << s3 << " s1' " << s1;
      EXPECT_LT(gpd::bond_failure(hb, tl, 1.0, 0.99 * sig, n, 0.5 * M_PI, dim).ratio, 1.0);
      EXPECT_GT(gpd::bond_failure(hb, tl, 1.0, 1.01 * sig, n, 0.5 * M_PI, dim).ratio, 1.0);
      // the strict bond plane never fails before the principal criterion
      EXPECT_LE(gpd::bond_failure(hb, tl, 1.0, sig, n, 0.0, dim).ratio, 1.0 + 1e-8);
    }
  }
  std::printf("[ BF ] full cone: worst |ratio - 1| on the principal criterion %.2e\n", worst);
}

TEST(BondFailure, PlaneCoveringAngleOfLattices)
{
  // square lattice, support radius 3 dx (h = 1.5 dx): directions at 0, 26.6, 45, 63.4, 90 ...
  std::vector<double> d;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if ((i || j) && i * i + j * j < 9) {
        d.push_back(i);
        d.push_back(j);
        d.push_back(0.0);
      }
  const int nd = (int) d.size() / 3;
  EXPECT_NEAR(gpd::plane_covering_angle(d.data(), nd, 2), 0.5 * std::atan(0.5), 1e-14);
  // one direction: every plane within 90 deg; none: pi/2
  const double x[3] = {1.0, 0.0, 0.0};
  EXPECT_NEAR(gpd::plane_covering_angle(x, 1, 2), 0.5 * M_PI, 1e-14);
  EXPECT_EQ(gpd::plane_covering_angle(x, 0, 2), 0.5 * M_PI);
  // 3D: the three axes leave the cube diagonal at acos(1/sqrt 3) = 54.7 deg (within the
  // test-normal resolution of about 2 deg)
  const double axes[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_NEAR(gpd::plane_covering_angle(axes, 3, 3), std::acos(1.0 / std::sqrt(3.0)), 0.035);
  EXPECT_LE(gpd::plane_covering_angle(axes, 3, 3), std::acos(1.0 / std::sqrt(3.0)) + 1e-12);
}

// On the square lattice with the covering cone the first bond of a uniform uniaxial
// compression fails at sigma_c (not at the 1.56 sigma_c of the strict bond planes).
TEST(BondFailure, LatticeWithCoveringConeFailsAtSigmaC)
{
  const gpd::HoekBrown hb = make_hb(200e6, 32.0, 1.0, 0.5);
  std::vector<Vec3> dirs;
  std::vector<double> flat;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if ((i || j) && i * i + j * j < 9) {
        dirs.emplace_back(i, j, 0.0);
        dirs.back().normalize();
        for (int k = 0; k < 3; ++k) flat.push_back(dirs.back()[k]);
      }
  const double cone = gpd::plane_covering_angle(flat.data(), (int) dirs.size(), 2);
  auto worst = [&](double p, double cone_angle) {
    Mat3 sig = Mat3::Zero();
    sig(1, 1) = -p;
    double r = 0.0;
    for (const Vec3 &n : dirs) r = std::max(r, gpd::bond_failure(hb, hb.tensile_limit(), 1.0, sig, n, cone_angle, 2).ratio);
    return r;
  };
  EXPECT_LT(worst(0.999999 * hb.sigma_c, cone), 1.0);
  EXPECT_GE(worst(1.000001 * hb.sigma_c, cone), 1.0);
  EXPECT_LT(worst(1.5 * hb.sigma_c, 0.0), 1.0);    // strict bond planes: far above
}

// The gauge bounds the failure ratio: a bond of stress (sigma_i + sigma_j)/2 that fails
// with factor lambda has (g_i + g_j)/2 >= lambda; a state on the criterion has gauge 1.
TEST(BondFailure, GaugeBoundsBondFailure)
{
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  int failed = 0;
  for (double a : {0.5, 0.6}) {
    for (int dim : {2, 3}) {
      const gpd::HoekBrown hb = make_hb(100e6, 20.0, 0.8, a);
      const double st = 0.7 * hb.tensile_limit();
      for (int c = 0; c < 4000; ++c) {
        const Mat3 si = rotated_stress(rng, 10e6 * u(rng), 80e6 * u(rng), 150e6 * u(rng), dim == 2);
        const Mat3 sj = rotated_stress(rng, 10e6 * u(rng), 80e6 * u(rng), 150e6 * u(rng), dim == 2);
        Vec3 n(u(rng), u(rng), dim == 3 ? u(rng) : 0.0);
        n.normalize();
        const double lambda = 0.5 + u01(rng);
        const double gi = gpd::failure_gauge(hb, st, si, dim), gj = gpd::failure_gauge(hb, st, sj, dim);
        const gpd::PlaneFailure pf = gpd::bond_failure(hb, st, lambda, 0.5 * (si + sj), n, 0.5 * M_PI, dim);
        if (pf.ratio >= 1.0) {
          ++failed;
          EXPECT_GE(0.5 * (gi + gj), lambda * (1.0 - 1e-12));
        }
        // the gauge puts sigma / g on the criterion: ratio 1 with the full cone
        if (std::isfinite(gi) && gi > 0.0)
          EXPECT_NEAR(gpd::bond_failure(hb, st, 1.0, si / gi, n, 0.5 * M_PI, dim).ratio, 1.0, 1e-8);
      }
    }
  }
  EXPECT_GT(failed, 1000);    // the bound was exercised
}

// The bound of fix gpd/damage's particle screen: at least the gauge, exact (to round-off) in 2D and for a
// stress with two equal minor principal values (the tension cut-off governs), and within the
// spread of the principal stresses of the gauge otherwise.
TEST(BondFailure, GaugeBoundIsAtLeastTheGauge)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double a : {0.5, 0.6}) {
    const gpd::HoekBrown hb = make_hb(100e6, 20.0, 0.8, a);
    const double st = 0.7 * hb.tensile_limit();
    for (int dim : {2, 3}) {
      for (int c = 0; c < 4000; ++c) {
        const Mat3 s = rotated_stress(rng, 10e6 * u(rng), 80e6 * u(rng), 150e6 * u(rng), dim == 2);
        const double g = gpd::failure_gauge(hb, st, s, dim), b = gpd::failure_gauge_bound(hb, st, s, dim);
        EXPECT_GE(b, g * (1.0 - 1e-12));
        if (dim == 2) EXPECT_NEAR(b, g, 1e-13 * (1.0 + std::fabs(g)));    // the gauge itself, to round-off
      }
    }
    // uniaxial strain in tension: the major principal stress is bounded exactly
    const Mat3 s = rotated_stress(rng, 2e6, 0.5e6, 0.5e6, false);
    EXPECT_NEAR(gpd::failure_gauge_bound(hb, st, s, 3), gpd::failure_gauge(hb, st, s, 3), 1e-12);
  }
  // s = 0 bounds nothing
  const gpd::HoekBrown h0 = make_hb(100e6, 20.0, 0.0, 0.5);
  EXPECT_TRUE(std::isinf(gpd::failure_gauge_bound(h0, 1e6, Mat3::Zero(), 3)));
}

// The particle screen skips a particle only when the test of each of its bonds would skip
// that bond: g_max is the largest partner gauge, lambda_min the smallest factor, also for
// values one ulp apart and for NaN or infinite gauges.
TEST(BondFailure, ParticleScreenImpliesEveryBondScreen)
{
  const double margin = 1.0 - 1e-9;
  auto bond_screened = [&](double gi, double gj, double lambda) { return 0.5 * (gi + gj) < margin * lambda; };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int skipped = 0;
  for (int c = 0; c < 20000; ++c) {
    const int n = 1 + (int) (u01(rng) * 30);
    std::vector<double> g(n), lambda(n);
    const double scale = u01(rng) < 0.5 ? 1.0 : 0.1;
    for (int k = 0; k < n; ++k) {
      g[k] = scale * u01(rng);
      lambda[k] = 0.3 + u01(rng);
      // near ties, where rounding decides
      if (k > 0 && u01(rng) < 0.3) g[k] = std::nextafter(g[k - 1], 2.0);
      if (k > 0 && u01(rng) < 0.3) lambda[k] = std::nextafter(lambda[k - 1], 0.0);
    }
    const double gi = scale * u01(rng);
    const double g_max = gpd::largest_gauge(g.data(), n);
    const double lmin = *std::min_element(lambda.begin(), lambda.end());
    if (!gpd::bonds_screened(gi, g_max, lmin, margin)) continue;
    ++skipped;
    for (int k = 0; k < n; ++k) EXPECT_TRUE(bond_screened(gi, g[k], lambda[k]));
  }
  EXPECT_GT(skipped, 5000);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> with_nan = {0.1, nan, 0.2}, with_inf = {0.1, inf};
  EXPECT_TRUE(std::isinf(gpd::largest_gauge(with_nan.data(), 3)));
  EXPECT_TRUE(std::isinf(gpd::largest_gauge(with_inf.data(), 2)));
  EXPECT_FALSE(gpd::bonds_screened(nan, 0.1, 1.0, margin));
  EXPECT_FALSE(gpd::bonds_screened(0.1, inf, 1.0, margin));
  EXPECT_DOUBLE_EQ(gpd::largest_gauge(with_inf.data(), 1), 0.1);
}

// Simple cubic lattice, support 3 dx: with the covering cone the first bond of a uniform
// uniaxial (axisymmetric: the critical normals form a cone about the load axis) compression
// fails at sigma_c.
TEST(BondFailure, CubicLatticeWithCoveringConeFailsAtSigmaC)
{
  const gpd::HoekBrown hb = make_hb(200e6, 32.0, 1.0, 0.5);
  std::vector<Vec3> dirs;
  std::vector<double> flat;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int l = -2; l <= 2; ++l)
        if ((i || j || l) && i * i + j * j + l * l < 9) {
          dirs.emplace_back(i, j, l);
          dirs.back().normalize();
          for (int k = 0; k < 3; ++k) flat.push_back(dirs.back()[k]);
        }
  const double cone = gpd::plane_covering_angle(flat.data(), (int) dirs.size(), 3);
  for (int axis = 0; axis < 3; ++axis) {
    auto worst = [&](double p) {
      Mat3 sig = Mat3::Zero();
      sig(axis, axis) = -p;
      double r = 0.0;
      for (const Vec3 &n : dirs) r = std::max(r, gpd::bond_failure(hb, hb.tensile_limit(), 1.0, sig, n, cone, 3).ratio);
      return r;
    };
    EXPECT_LT(worst(0.999999 * hb.sigma_c), 1.0);
    EXPECT_GE(worst(1.000001 * hb.sigma_c), 1.0);
  }
  std::printf("[ BF ] simple cubic, support 3 dx: covering cone %.3f deg\n", cone * 180.0 / M_PI);
}

// ---- cracks through intact bonds (eq. 22f) ------------------------------------------

// An affine deformation of any size is explained by both sides: no bond fails, however far it
// stretches. A bond across an opening between two unloaded sides fails once its jump exceeds
// kBridgeMargin times its elastic opening at strength, in 2D and 3D, at any bond angle; a
// compressed bond, or one that one side's deformation explains, does not.
TEST(BondFailure, CrackThroughBondOnlyForAnUnexplainedOpening)
{
  const double sigma_b = 6e6, E = 60e9, eps_b = sigma_b / E;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    gpd::Vec3 X(u(rng), u(rng), u(rng));
    X *= 1e-3 * (0.5 + 0.5 * std::fabs(u(rng))) / X.norm();
    // affine: stretch of up to 50 eps_b along X, plus a rotation-free shear
    gpd::Mat3 A = gpd::Mat3::Identity();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) A(a, b) += 50.0 * eps_b * u(rng);
    EXPECT_FALSE(gpd::crack_through_bond<3>(A, A, X, gpd::Vec3(A * X), sigma_b, E));
    // unloaded sides (F = I), the far end moved by a jump along a random direction m with
    // m.X > 0: the bond fails exactly when |x| - |X| passes the margin
    gpd::Vec3 m(u(rng), u(rng), u(rng));
    m.normalize();
    if (m.dot(X) < 0.0) m = -m;
    const gpd::Mat3 I = gpd::Mat3::Identity();
    const double margin = gpd::kBridgeMargin * eps_b * X.norm();
    auto stretch_of = [&](double s) { return (X + s * m).norm() - X.norm(); };
    // the jump size s that stretches the bond by 1.01 and 0.99 of the margin (bisection)
    auto size_for = [&](double target) {
      double lo = 0.0, hi = 1.0;
      while (stretch_of(hi) < target) hi *= 2.0;
      for (int it = 0; it < 200; ++it) (stretch_of(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
      return 0.5 * (lo + hi);
    };
    EXPECT_TRUE(gpd::crack_through_bond<3>(I, I, X, gpd::Vec3(X + size_for(1.01 * margin) * m), sigma_b, E));
    EXPECT_FALSE(gpd::crack_through_bond<3>(I, I, X, gpd::Vec3(X + size_for(0.99 * margin) * m), sigma_b, E));
    // one side deformed so that it explains the length: intact
    const gpd::Vec3 x = X + size_for(5.0 * margin) * m;
    const gpd::Mat3 Fs = I + (x - X) * X.transpose() / X.squaredNorm();
    EXPECT_FALSE(gpd::crack_through_bond<3>(Fs, I, X, x, sigma_b, E));
    EXPECT_FALSE(gpd::crack_through_bond<3>(I, Fs, X, x, sigma_b, E));
    // compressed bond whose sides' F are off by 20 eps_b: shorter than X, intact
    const gpd::Mat3 C = (1.0 - 20.0 * eps_b) * I;
    EXPECT_FALSE(gpd::crack_through_bond<3>(I, I, X, gpd::Vec3(C * X), sigma_b, E));
  }
  // 2D: a bond at 30 deg across a horizontal crack opened by 4 margins between unloaded sides
  const gpd::Vec<2> X2(1e-3 * std::cos(M_PI / 6), 1e-3 * std::sin(M_PI / 6));
  const double margin2 = gpd::kBridgeMargin * eps_b * X2.norm();
  const gpd::Mat<2> I2 = gpd::Mat<2>::Identity();
  EXPECT_TRUE(gpd::crack_through_bond<2>(I2, I2, X2, gpd::Vec<2>(X2 + gpd::Vec<2>(0.0, 8.0 * margin2)), sigma_b, E));
  EXPECT_FALSE(gpd::crack_through_bond<2>(I2, I2, X2, gpd::Vec<2>(X2 + gpd::Vec<2>(0.0, 1.0 * margin2)), sigma_b, E));
  // no stiffness: never
  EXPECT_FALSE(gpd::crack_through_bond<2>(I2, I2, X2, gpd::Vec<2>(2.0 * X2), sigma_b, 0.0));
}
