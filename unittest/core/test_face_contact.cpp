// Crack and flaw faces as an interface (core/contact.h, theory §4.4, eqs. 30a-b): the face
// normal and the jump of a broken bond, and the contact law on them. A frictionless face
// transmits no shear; a sliding face carries tau = mu sigma_n whatever its angle to the
// lattice (the bond directions of the pairs across it); the normal approach is stopped; the
// pair force is the same from both ends (momentum).
#include "bond_cloud.h"
#include "contact.h"
#include "corrected_sph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using gpd::Mat;
using gpd::Vec;

namespace {

struct FacePairs {
  std::vector<int> lo, hi;            // indices of the two particles of each pair
  std::vector<Vec<2>> X;              // reference bond vectors lo -> hi
  int n = 0;                          // particles
};

// Particles of a square lattice (spacing 1) turned by theta, cut by the face y = 0.2 (no
// particle on it); pairs: every bond shorter than 3 that crosses the face.
FacePairs cut_lattice(double theta)
{
  std::vector<Vec<2>> p;
  const double c = std::cos(theta), s = std::sin(theta);
  for (int a = -20; a <= 20; ++a)
    for (int b = -20; b <= 20; ++b) {
      const Vec<2> q(c * a - s * b, s * a + c * b);
      if (std::fabs(q[0]) < 8.0 && std::fabs(q[1] - 0.2) < 4.0) p.push_back(q);
    }
  FacePairs f;
  f.n = (int) p.size();
  for (int i = 0; i < f.n; ++i)
    for (int j = 0; j < f.n; ++j) {
      const Vec<2> X = p[j] - p[i];
      if (p[i][1] < 0.2 && p[j][1] > 0.2 && X.norm() < 3.0) {
        f.lo.push_back(i);
        f.hi.push_back(j);
        f.X.push_back(X);
      }
    }
  return f;
}

// The total contact force on the upper side when it moves at w relative to the lower one
// (both undeformed, each particle of mass 1), with the mass shared over each particle's
// contacts as fix gpd/friction does; face_normal selects the face normal or the line of
// centres (the old bond-direction contact).
Vec<2> upper_side_force(const FacePairs &f, const gpd::FrictionLaw &law, const Vec<2> &w, bool face_normal)
{
  const double dt = 1e-3;
  const Vec<2> N(0.0, 1.0);
  std::vector<double> count(f.n, 0.0);
  for (size_t k = 0; k < f.X.size(); ++k) {
    count[f.lo[k]] += 1.0;
    count[f.hi[k]] += 1.0;
  }
  Vec<2> total = Vec<2>::Zero();
  for (size_t k = 0; k < f.X.size(); ++k) {
    const double m = gpd::shared_contact_mass(1.0, 1.0, false, false, count[f.lo[k]], count[f.hi[k]]);
    Vec<2> n = f.X[k] / f.X[k].norm(), rate = w;
    if (face_normal) {
      const auto g = gpd::face_geometry<2>(Mat<2>::Identity(), Mat<2>::Zero(), N, f.X[k], f.X[k], w);
      EXPECT_TRUE(gpd::face_in_contact<2>(g, f.X[k].norm()));
      n = g.n;
      rate = g.rate;
    }
    total += gpd::ideal_plastic_contact<2>(law, m, dt, n, rate, 0.0).on_j;
  }
  return total;
}

}    // namespace

TEST(FaceContact, FrictionlessFaceTransmitsNoShearAtAnyLatticeAngle)
{
  gpd::FrictionLaw frictionless;
  const Vec<2> w(0.3, -0.1);    // sliding and closing
  for (double deg : {0.0, 17.0, 30.0, 45.0}) {
    const FacePairs f = cut_lattice(deg * M_PI / 180.0);
    ASSERT_GT(f.X.size(), 50u);
    const Vec<2> face = upper_side_force(f, frictionless, w, true);
    EXPECT_GT(face[1], 0.0) << "the closing is resisted";
    EXPECT_LE(std::fabs(face[0]), 1e-12 * face[1]) << deg << " deg";
    // the contact along each bond's own direction interlocks: shear without friction
    const Vec<2> bonds = upper_side_force(f, frictionless, w, false);
    if (deg > 0.0) EXPECT_GT(std::fabs(bonds[0]), 0.05 * bonds[1]) << deg << " deg";
  }
}

TEST(FaceContact, SlidingFaceCarriesMuTimesNormalStressAtAnyLatticeAngle)
{
  for (double mu : {0.3, 0.5, 0.7}) {
    gpd::FrictionLaw law;
    law.mu_s = mu + 0.1;
    law.mu_k = mu;
    const Vec<2> w(2.0, -0.01);    // fast slide, slow closing: every pair slips
    for (double deg : {0.0, 17.0, 30.0, 45.0}) {
      const FacePairs f = cut_lattice(deg * M_PI / 180.0);
      const Vec<2> F = upper_side_force(f, law, w, true);
      EXPECT_NEAR(-F[0] / F[1], mu, 1e-12) << "mu " << mu << ", " << deg << " deg";
    }
  }
}

TEST(FaceContact, GeometryIsTheSameFromBothEnds)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Mat<3> F, Fd;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        F(a, b) = (a == b) + 0.1 * u(rng);
        Fd(a, b) = u(rng);
      }
    Vec<3> N(u(rng), u(rng), u(rng)), X(u(rng), u(rng), u(rng)), w(u(rng), u(rng), u(rng));
    N.normalize();
    const Vec<3> x = F * X + 0.01 * Vec<3>(u(rng), u(rng), u(rng));
    // side j stores the normal with either sign
    const double sj = k % 2 ? 1.0 : -1.0;
    const auto gi = gpd::face_geometry<3>(F, Fd, N, X, x, w);
    const auto gj = gpd::face_geometry<3>(F, Fd, Vec<3>(sj * N), Vec<3>(-X), Vec<3>(-x), Vec<3>(-w));
    EXPECT_EQ(gi.n, Vec<3>(-gj.n));
    EXPECT_EQ(gi.gap, gj.gap);
    EXPECT_EQ(gi.slip, gj.slip);
    EXPECT_EQ(gi.rate, Vec<3>(-gj.rate));
    gpd::FrictionLaw law;
    law.mu_s = law.mu_k = 0.4;
    law.overlap_rate = 0.1;
    const auto ci = gpd::ideal_plastic_contact<3>(law, 2.0, 1e-3, gi.n, gi.rate, std::max(0.0, -gi.gap));
    const auto cj = gpd::ideal_plastic_contact<3>(law, 2.0, 1e-3, gj.n, gj.rate, std::max(0.0, -gj.gap));
    EXPECT_EQ(ci.on_j, Vec<3>(-cj.on_j)) << "momentum: the force on j is minus the force on i";
    // the normal points from i to j and is the current image of N (Nanson), and N is its
    // pull-back
    EXPECT_GT(gi.n.dot(F * X), 0.0);
    const Vec<3> back = gpd::face_reference_normal<3>(F, gi.n);
    EXPECT_NEAR(std::fabs(back.dot(N)), 1.0, 1e-12);
  }
}

TEST(FaceContact, JumpIgnoresTheDeformationOfTheSides)
{
  // a closed face in a uniformly deformed body has no jump: no contact force, whatever the
  // strain (the old line-of-centres contact pushed against the compression of the bulk)
  Mat<2> F;
  F << 0.99, 0.004, -0.002, 0.985;    // compression with some shear
  Mat<2> Fd;
  Fd << -3.0, 0.5, 0.2, -4.0;         // compressing further
  const Vec<2> N(0.6, 0.8), X(0.7, 1.4);
  const auto g = gpd::face_geometry<2>(F, Fd, N, X, F * X, Fd * X);
  EXPECT_NEAR(g.gap, 0.0, 1e-15);
  EXPECT_NEAR(g.slip, 0.0, 1e-15);
  EXPECT_LT(g.rate.norm(), 1e-15);
  gpd::FrictionLaw law;
  law.overlap_rate = 0.1;
  EXPECT_EQ(gpd::ideal_plastic_contact<2>(law, 1.0, 1e-3, g.n, g.rate, 0.0).mode, gpd::ContactMode::Open);
  // an approach beyond the deformation is stopped within the step: the normal jump rate after
  // the pair force (single contact, reduced mass m) is zero
  const Vec<2> w = Fd * X - 0.2 * g.n + 0.05 * Vec<2>(-g.n[1], g.n[0]);
  const auto g2 = gpd::face_geometry<2>(F, Fd, N, X, F * X, w);
  const double m = 0.5, dt = 1e-3;
  gpd::FrictionLaw sticky;
  sticky.mu_s = sticky.mu_k = 1.0;
  const auto c = gpd::ideal_plastic_contact<2>(sticky, m, dt, g2.n, g2.rate, 0.0);
  const Vec<2> after = g2.rate + dt * c.on_j / m;
  EXPECT_NEAR(after.dot(g2.n), 0.0, 1e-14);
  EXPECT_NEAR(after.norm(), 0.0, 1e-14) << "and sticking stops the slide";
  // an open face (gap beyond the band) or one slid past the partner is not in contact
  const auto open = gpd::face_geometry<2>(F, Fd, N, X, Vec<2>(F * X + 0.01 * g.n), w);
  EXPECT_FALSE(gpd::face_in_contact<2>(open, X.norm()));
  const auto past = gpd::face_geometry<2>(F, Fd, N, X, Vec<2>(F * X + 2.0 * Vec<2>(-g.n[1], g.n[0])), w);
  EXPECT_FALSE(gpd::face_in_contact<2>(past, X.norm()));
}

// eq. 30c: a pair force F on j (and -F on i) changes the predicted jump rate of the pair by
// dt F (c_i / m_i + c_j / m_j), through the velocities and the deformation-gradient rates of
// the two sides (the sides' other particles keep their velocities).
TEST(FaceContact, JumpResponseToAPairForce)
{
  // two half lattices (spacing 1) separated by the plane y = 0.5, a bond table per side
  std::vector<Vec<2>> X;
  for (int a = -5; a <= 5; ++a)
    for (int b = -4; b <= 5; ++b) X.push_back(Vec<2>(a, b));
  const gpd::Kernel W(gpd::KernelType::CubicSpline, 2, 1.5);
  const gpd_test::BondCloud<2> cloud(X, std::vector<double>(X.size(), 1.0), W,
                                     [&](int i, int j) { return (X[i][1] - 0.5) * (X[j][1] - 0.5) < 0.0; });
  const gpd::BondTable t = cloud.table();
  const int n = (int) X.size();
  std::vector<Mat<2>> L(n);
  for (int i = 0; i < n; ++i) ASSERT_TRUE(gpd::correction_from_shape<2>(gpd::shape_matrix<2>(t, cloud.g.data(), i), L[i]));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(3 * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) v[3 * i + d] = u(rng);
  auto find = [&](double x, double y) {
    for (int i = 0; i < n; ++i)
      if (X[i][0] == x && X[i][1] == y) return i;
    return -1;
  };
  auto rate = [&](const std::vector<double> &vel, int i, int j) {
    const Mat<2> Fdi = gpd::particle_deformation_gradient<2>(t, cloud.g.data(), vel.data(), i, L[i]);
    const Mat<2> Fdj = gpd::particle_deformation_gradient<2>(t, cloud.g.data(), vel.data(), j, L[j]);
    const Vec<2> w = gpd::bond_vector<2>(vel.data(), i, j);
    return Vec<2>(w - 0.5 * (Fdi + Fdj) * (X[j] - X[i]));
  };
  for (const auto &pr : {std::make_pair(Vec<2>(0, 0), Vec<2>(0, 1)), std::make_pair(Vec<2>(0, 0), Vec<2>(1, 2)),
                         std::make_pair(Vec<2>(-1, -1), Vec<2>(0, 1))}) {
    const int i = find(pr.first[0], pr.first[1]), j = find(pr.second[0], pr.second[1]);
    ASSERT_GE(i, 0);
    ASSERT_GE(j, 0);
    const Vec<2> Xij = X[j] - X[i];
    const Vec<2> si = gpd::surface_vector<2>(t, cloud.g.data(), i, L[i]);
    const Vec<2> sj = gpd::surface_vector<2>(t, cloud.g.data(), j, L[j]);
    const double ci = 1.0 - 0.5 * si.dot(Xij), cj = 1.0 + 0.5 * sj.dot(Xij);
    const double mi = 2.0, mj = 3.0, dt = 1e-3;
    const Vec<2> F(0.3, -0.7);
    std::vector<double> v2 = v;
    for (int d = 0; d < 2; ++d) {
      v2[3 * j + d] += dt * F[d] / mj;
      v2[3 * i + d] -= dt * F[d] / mi;
    }
    const Vec<2> change = rate(v2, i, j) - rate(v, i, j);
    const Vec<2> predicted = dt * (ci / mi + cj / mj) * F;
    EXPECT_LT((change - predicted).norm(), 1e-12 * predicted.norm()) << "pair " << i << "-" << j;
    EXPECT_GT(ci, 1.0);
    EXPECT_GT(cj, 1.0);
    std::printf("[ FACE ] X_ij (%g, %g): c_i %.3f, c_j %.3f\n", Xij[0], Xij[1], ci, cj);
  }
}

// eq. 30d: a face pair whose jump closes while its two particles separate (the sides expand
// along the normal faster than the particles part) gets no push that sends the particles
// apart faster than they came; a loaded face, whose particles approach, keeps the force that
// stops its jump; and the normal force never does positive work on the particles' own normal
// motion beyond the recovery of an overlap.
TEST(FaceContact, NormalForceSendsTheParticlesApartNoFasterThanTheyCame)
{
  gpd::FrictionLaw law;
  law.mu_k = law.mu_s = 0.5;
  law.overlap_rate = 0.1;
  const double dt = 1e-3, m_face = 3.0, m_pair = 1.0;
  const Vec<2> n(0.6, 0.8), t(-0.8, 0.6);
  const double inf = std::numeric_limits<double>::infinity();
  // (jump rate, the particles' relative velocity): the jump closes at 2 in every case
  const Vec<2> jump = -2.0 * n + 0.1 * t;
  for (const double wn : {3.0, 0.5, 0.0, -0.2, -1.0, -5.0}) {
    const Vec<2> w = wn * n + 0.3 * t;
    const double cap = gpd::face_normal_cap<2>(law, m_pair, dt, n, jump, w, 0.0, inf);
    const auto c = gpd::ideal_plastic_contact<2>(law, m_face, dt, n, jump, 0.0, inf, cap);
    const double uncapped = m_face * 2.0 / dt;
    // the force the balance of two forces asks for, or the cap, whichever is smaller
    EXPECT_NEAR(c.normal, std::min(uncapped, m_pair * std::max(0.0, -2.0 * wn) / dt), 1e-9 * uncapped) << wn;
    if (wn >= 0.0) EXPECT_EQ(c.mode, gpd::ContactMode::Open) << wn;
    // the particles' normal velocity after the force: at most the reverse of their approach
    // (and unchanged for particles that separate already)
    const double after = wn + dt * c.normal / m_pair;
    EXPECT_LE(after, std::max(wn, -wn) + 1e-12) << wn;
    // the step's work on their normal motion, force times the mean velocity: never positive
    EXPECT_LE(c.normal * 0.5 * (wn + after), 1e-9) << wn;
    // friction stays within the cone of the normal force it has
    EXPECT_LE(c.tangential, law.mu_s * c.normal * (1.0 + 1e-12)) << wn;
  }
  // a loaded face: particles approaching as fast as the jump closes keep the full force
  const double cap = gpd::face_normal_cap<2>(law, m_pair, dt, n, jump, Vec<2>(-2.0 * n), 0.0, inf);
  EXPECT_NEAR(gpd::ideal_plastic_contact<2>(law, m_pair, dt, n, jump, 0.0, inf, cap).normal, m_pair * 2.0 / dt, 1e-9);
  // an overlap is still recovered at its rate by particles at rest
  const double overlap = 1e-4;
  const double cap_rest = gpd::face_normal_cap<2>(law, m_pair, dt, n, Vec<2>::Zero(), Vec<2>::Zero(), overlap, inf);
  EXPECT_NEAR(cap_rest, m_pair * law.overlap_rate * overlap / dt / dt, 1e-12 * cap_rest);
}
