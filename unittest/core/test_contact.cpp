// Contact law of fix gpd/friction (core/contact.h) against the conditions that define it
// and against the analytical block on an incline.
#include "contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

using namespace gpd;

namespace {

FrictionLaw law(double mu_s, double mu_k, double vc = 0.0, double beta = 0.0)
{
  FrictionLaw f;
  f.mu_s = mu_s;
  f.mu_k = mu_k;
  f.v_weakening = vc;
  f.overlap_rate = beta;
  return f;
}

}    // namespace

TEST(Contact, SeparatingPairCarriesNoForce)
{
  const Vec<2> n(1.0, 0.0);
  const auto c = ideal_plastic_contact<2>(law(0.6, 0.5), 2.0, 1e-3, n, Vec<2>(0.3, 0.7), 0.0);
  EXPECT_EQ(c.mode, ContactMode::Open);
  EXPECT_EQ(c.on_j.norm(), 0.0);
}

TEST(Contact, NormalForceStopsTheApproachExactly)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    Vec<3> n(U(rng), U(rng), U(rng));
    n.normalize();
    const double m = 0.5 + std::fabs(U(rng)), dt = 1e-4;
    Vec<3> w(U(rng), U(rng), U(rng));
    if (w.dot(n) > 0.0) w = -w;
    const auto c = ideal_plastic_contact<3>(law(0.6, 0.5), m, dt, n, w, 0.0);
    ASSERT_NE(c.mode, ContactMode::Open);
    // the pair's relative velocity after the step: w + dt F (1/m_j + 1/m_i) = w + dt F / m
    const Vec<3> after = w + dt * c.on_j / m;
    EXPECT_NEAR(after.dot(n), 0.0, 1e-12 * w.norm());
    EXPECT_GE(c.on_j.dot(n), 0.0);    // compressive only
    if (c.mode == ContactMode::Stick) EXPECT_LT((after - after.dot(n) * n).norm(), 1e-12 * w.norm());
  }
}

TEST(Contact, SlipCarriesKineticFrictionAgainstTheSlide)
{
  const Vec<2> n(0.0, 1.0);
  const double m = 1.0, dt = 1e-3;
  const Vec<2> w(5.0, -0.01);    // fast slide, slow approach: slips
  const auto c = ideal_plastic_contact<2>(law(0.6, 0.4), m, dt, n, w, 0.0);
  ASSERT_EQ(c.mode, ContactMode::Slip);
  const double fn = m * 0.01 / dt;
  EXPECT_NEAR(c.normal, fn, 1e-12 * fn);
  EXPECT_NEAR(c.on_j[0], -0.4 * fn, 1e-12 * fn);
  EXPECT_NEAR(c.on_j[1], fn, 1e-12 * fn);
}

TEST(Contact, StickWhileTheStickForceIsBelowStaticFriction)
{
  const Vec<2> n(0.0, 1.0);
  const double m = 1.0, dt = 1e-3;
  // stick force m |w_t| / dt = 0.55 fn < mu_s fn
  const Vec<2> w(0.0055, -0.01);
  const auto c = ideal_plastic_contact<2>(law(0.6, 0.4), m, dt, n, w, 0.0);
  EXPECT_EQ(c.mode, ContactMode::Stick);
  EXPECT_NEAR(c.on_j[0], -m * 0.0055 / dt, 1e-12);
  // just above mu_s: slip at mu_k
  const auto d = ideal_plastic_contact<2>(law(0.6, 0.4), m, dt, n, Vec<2>(0.00601, -0.01), 0.0);
  EXPECT_EQ(d.mode, ContactMode::Slip);
  EXPECT_NEAR(d.tangential, 0.4 * d.normal, 1e-12 * d.normal);
}

TEST(Contact, VelocityWeakeningGoesFromStaticToKinetic)
{
  const FrictionLaw f = law(0.6, 0.4, 0.1);
  EXPECT_NEAR(f.kinetic(0.0), 0.6, 1e-15);
  EXPECT_NEAR(f.kinetic(0.1), 0.4 + 0.2 * std::exp(-1.0), 1e-15);
  EXPECT_NEAR(f.kinetic(100.0), 0.4, 1e-12);
}

// The overlap term sets the separation velocity beta overlap / dt once; a pair already
// separating that fast is left alone, so repeated steps do not keep adding kinetic energy
// (an overlap that appears at once is not released like a compressed spring).
TEST(Contact, OverlapRecoveryNeverAddsToASeparatingPair)
{
  const Vec<2> n(0.0, 1.0);
  const double m = 2.0, dt = 1e-3, beta = 0.1, overlap = 1e-4;
  const double target = beta * overlap / dt;
  // separating faster than the target: open
  EXPECT_EQ(ideal_plastic_contact<2>(law(0.5, 0.5, 0.0, beta), m, dt, n, Vec<2>(0.0, 1.5 * target), overlap).mode,
            ContactMode::Open);
  // separating slower: brought exactly to the target, not beyond
  const auto c = ideal_plastic_contact<2>(law(0.5, 0.5, 0.0, beta), m, dt, n, Vec<2>(0.0, 0.5 * target), overlap);
  EXPECT_NEAR(0.5 * target + dt * c.on_j.dot(n) / m, target, 1e-15);
  // a pair that overlaps without moving, stepped with the contact alone: its separation
  // speed never exceeds beta times the initial overlap per step, and its kinetic energy
  // is bounded by that speed (with an additive term it grew like a released spring)
  double gap = -overlap, w = 0.0, wmax = 0.0;
  for (int step = 0; step < 200; step++) {
    const auto cs = ideal_plastic_contact<2>(law(0.5, 0.5, 0.0, beta), m, dt, n, Vec<2>(0.0, w), std::max(0.0, -gap));
    w += dt * cs.on_j.dot(n) / m;
    gap += dt * w;
    wmax = std::max(wmax, w);
  }
  EXPECT_LE(wmax, target * (1.0 + 1e-12));
  EXPECT_GT(gap, 0.0);    // the overlap is gone
}

TEST(Contact, OverlapIsPushedApartAtTheGivenRate)
{
  const Vec<3> n(0.0, 0.0, 1.0);
  const double m = 2.0, dt = 1e-3, beta = 0.2, overlap = 1e-6;
  const auto c = ideal_plastic_contact<3>(law(0.5, 0.5, 0.0, beta), m, dt, n, Vec<3>::Zero(), overlap);
  // at rest, the step's relative displacement dt^2 F / m removes beta of the overlap
  EXPECT_NEAR(dt * dt * c.on_j.dot(n) / m, beta * overlap, 1e-18);
}

// A particle on a rigid incline (m_red = m) under gravity, integrated with velocity Verlet as
// LAMMPS does it (half kick, drift, forces + contact at post_force, half kick): the slide follows
// x(t) = g (sin a - mu_k cos a) t^2 / 2 when tan a > mu_s and stays at rest otherwise.
TEST(Contact, BlockOnAnInclineFollowsTheAnalyticalSolution)
{
  const double g = 9.81, m = 1.0, dt = 1e-4;
  for (double angle_deg : {20.0, 35.0}) {
    const double a = angle_deg * 3.14159265358979323846 / 180.0;
    const double mu_s = 0.5, mu_k = 0.4;    // tan 20 = 0.364 < mu_s: rest; tan 35 = 0.700: slides
    // frame along the incline: x down the slope, y the outward normal
    const Vec<2> gravity(g * std::sin(a), -g * std::cos(a));
    const Vec<2> n(0.0, -1.0);    // from the block (i) to the incline (j)
    Vec<2> x = Vec<2>::Zero(), v = Vec<2>::Zero();
    // forces with the contact, as post_force gives them (also at the setup of the run)
    auto force = [&](const Vec<2> &vel) {
      Vec<2> fo = m * gravity;
      // relative velocity of the incline (j, at rest) seen from the block: w = 0 - v*
      const Vec<2> vstar = vel + dt * fo / m;
      const auto c = ideal_plastic_contact<2>(law(mu_s, mu_k), m, dt, n, -vstar, 0.0);
      return Vec<2>(fo - c.on_j);    // the block is i
    };
    Vec<2> f = force(v);
    const int steps = 20000;
    for (int s = 0; s < steps; ++s) {
      v += 0.5 * dt * f / m;
      x += dt * v;
      f = force(v);
      v += 0.5 * dt * f / m;
    }
    const double t = steps * dt;
    const double expected = std::tan(a) > mu_s ? 0.5 * g * (std::sin(a) - mu_k * std::cos(a)) * t * t : 0.0;
    EXPECT_NEAR(x[0], expected, 1e-9 * std::max(1.0, expected)) << "angle " << angle_deg;
    EXPECT_NEAR(x[1], 0.0, 1e-12);
  }
}

// eq. 28: two parallel faces touch along their common normal whatever the lateral offset, so a
// particle sliding over a flat lattice surface does not climb over the particle below it
TEST(BodyContact, ParallelFacesGiveTheFaceNormalAtAnyOffset)
{
  SurfacePoint<2> top, base;
  top.a = Vec<2>(0.0, -1.0);    // bottom face of the upper body
  base.a = Vec<2>(0.0, 1.0);
  top.sharpness = base.sharpness = 0.57;
  for (double offset : {0.0, 0.1, 0.37, 0.5, 0.74}) {
    const Vec<2> r(offset, -1.0);    // from the upper particle to the lower one
    const auto g = body_contact_geometry<2>(top, base, r);
    EXPECT_TRUE(g.from_surfaces);
    EXPECT_NEAR(g.n[0], 0.0, 1e-15);
    EXPECT_NEAR(g.n[1], -1.0, 1e-15);
    EXPECT_NEAR(g.gap, 1.0, 1e-15);
    EXPECT_NEAR(g.lateral, offset, 1e-15);
  }
}

// a corner (sharper) on a face touches along the face's normal; a lone particle (no normal)
// on a face too; the pair is symmetric: seen from j the normal is the opposite
TEST(BodyContact, TheFlatterSurfaceGivesTheNormal)
{
  SurfacePoint<3> corner, face, lone;
  corner.a = Vec<3>(-1.0, -1.0, -1.0).normalized();
  corner.sharpness = 0.87;
  face.a = Vec<3>(0.0, 0.0, 1.0);
  face.sharpness = 0.57;
  const Vec<3> r(0.2, 0.1, -0.95);
  for (const auto *p : {&corner, &lone}) {
    const auto g = body_contact_geometry<3>(*p, face, r);
    EXPECT_TRUE(g.from_surfaces);
    EXPECT_NEAR((g.n - Vec<3>(0.0, 0.0, -1.0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(g.gap, 0.95, 1e-15);
    const auto h = body_contact_geometry<3>(face, *p, Vec<3>(-r));
    EXPECT_NEAR((h.n + g.n).norm(), 0.0, 1e-15);
    EXPECT_NEAR(h.gap, g.gap, 1e-15);
  }
}

// the corner of a plate of two rows (its normal 63 deg off the face's, sharpness 0.877) on a
// face: the face's normal still (117 deg between the two normals: they face each other)
TEST(BodyContact, ThinPlateCornerOnAFaceTakesTheFaceNormal)
{
  SurfacePoint<2> corner, face;
  const double tilt = std::atan(2.0);    // s of the corner of a 2-row plate, support 3 dx: (-2, -1) / sqrt 5
  corner.a = Vec<2>(-std::sin(tilt), -std::cos(tilt));
  corner.sharpness = 0.877;
  face.a = Vec<2>(0.0, 1.0);
  face.sharpness = 0.5675;
  for (double offset : {-0.5, 0.0, 0.3, 0.7}) {
    const Vec<2> r(offset, -0.98);
    const auto g = body_contact_geometry<2>(corner, face, r);
    EXPECT_TRUE(g.from_surfaces);
    EXPECT_NEAR((g.n - Vec<2>(0.0, -1.0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(g.gap, 0.98, 1e-15);
  }
}

// no normal on either side, equally sharp non-parallel normals, or a normal that does not face
// the partner: the line of centres
TEST(BodyContact, FallsBackToTheLineOfCentres)
{
  SurfacePoint<2> none, a, b;
  a.a = Vec<2>(1.0, 0.0);
  b.a = Vec<2>(0.0, 1.0);
  a.sharpness = b.sharpness = 0.6;
  const Vec<2> r(0.6, -0.8);
  for (const auto &pair : {std::make_pair(none, none), std::make_pair(a, b)}) {
    const auto g = body_contact_geometry<2>(pair.first, pair.second, r);
    EXPECT_FALSE(g.from_surfaces);
    EXPECT_NEAR((g.n - r).norm(), 0.0, 1e-15);
    EXPECT_NEAR(g.gap, 1.0, 1e-15);
  }
  SurfacePoint<2> up;    // points away from the partner below
  up.a = Vec<2>(0.0, 1.0);
  EXPECT_FALSE(body_contact_geometry<2>(up, none, Vec<2>(0.0, -1.0)).from_surfaces);
}

// s = sum (x_i - x_k) on a square lattice with support 3 dx: exactly the face normal from the
// third particle of a face on, 45 deg at the corner, none inside
TEST(BodyContact, SurfaceNormalOfALatticeBlock)
{
  auto point = [](int px, int py) {
    SurfaceNormal<2> s;
    for (int x = 0; x <= 10; ++x)
      for (int y = 0; y <= 6; ++y) {
        const Vec<2> d(px - x, py - y);
        if (d.norm() > 0.0 && d.norm() < 3.0) s.add(d);
      }
    return s.point();
  };
  for (int px = 2; px <= 8; ++px) {
    const auto p = point(px, 0);
    EXPECT_NEAR((p.a - Vec<2>(0.0, -1.0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(p.sharpness, point(5, 0).sharpness, 1e-15);
  }
  const auto c = point(0, 0);
  EXPECT_NEAR((c.a - Vec<2>(-1.0, -1.0).normalized()).norm(), 0.0, 1e-15);
  EXPECT_GT(c.sharpness, point(5, 0).sharpness);
  EXPECT_FALSE(point(5, 3).defined());
}

// two bodies stacked on each other at the lattice spacing: a specimen on a loading platen of
// its width (edges stacked), and a thin plate (two rows) on a wider body. Next to the stacked
// edges the normals tilt in mirror image, and their sharpness differs only by round-off or the
// strain of one body; the plate's particle next to its corner is about as sharp (0.562) as the
// face below it (0.568). No pair across the interface may see an overlap: the normal of one
// tilted side measured 0.89 d across the other, the corner's 0.71 d (a platen then kicked a
// specimen at rest off at hundreds of m/s). Symmetric in i, j.
TEST(BodyContact, StackedBodiesHaveNoOverlap)
{
  struct Stack {
    int lower_x1, lower_rows, upper_x0, upper_x1, upper_rows;
  };
  for (const Stack &b : {Stack{12, 3, 0, 12, 6}, Stack{12, 6, 0, 12, 3}, Stack{12, 3, 0, 12, 3},
                         Stack{12, 4, 3, 8, 2}})
    for (double strain : {0.0, 1e-12, 1e-4, -1e-3}) {
      // the upper body (rows y >= 0) stretched sideways by `strain`
      auto position = [strain](int x, int y) { return Vec<2>(y >= 0 ? x * (1.0 + strain) : x, y); };
      auto point = [&](int px, int py) {
        const bool upper = py >= 0;
        SurfaceNormal<2> s;
        for (int x = upper ? b.upper_x0 : 0; x <= (upper ? b.upper_x1 : b.lower_x1); ++x)
          for (int y = upper ? 0 : -b.lower_rows; y < (upper ? b.upper_rows : 0); ++y) {
            const double reference = Vec<2>(px - x, py - y).norm();    // the bonds of the lattice
            if (reference > 0.0 && reference < 3.0) s.add(position(px, py) - position(x, y));
          }
        return s.point();
      };
      double min_gap = 1e300;
      int touching = 0;
      for (int xi = 0; xi <= b.lower_x1; ++xi)
        for (int xj = b.upper_x0; xj <= b.upper_x1; ++xj) {
          const Vec<2> r = position(xj, 0) - position(xi, -1);    // lower row to upper row
          const auto g = body_contact_geometry<2>(point(xi, -1), point(xj, 0), r);
          const auto h = body_contact_geometry<2>(point(xj, 0), point(xi, -1), Vec<2>(-r));
          EXPECT_NEAR((g.n + h.n).norm(), 0.0, 1e-15);
          EXPECT_NEAR(g.gap, h.gap, 1e-15);
          if (g.gap < 1.0 + 1e-3 && g.lateral < 0.75) {
            ++touching;
            min_gap = std::min(min_gap, g.gap);
          }
        }
      const std::string scene = "lower " + std::to_string(b.lower_rows) + " rows, upper " +
                                std::to_string(b.upper_rows) + ", strain " + std::to_string(strain);
      EXPECT_GE(touching, b.upper_x1 - b.upper_x0) << scene;    // every particle on its partner
      EXPECT_GT(min_gap, 1.0 - 1e-5) << scene;                  // O(strain^2): 2e-6 at 1e-3
    }
}

// ---- the contact pair helpers of fix gpd/friction (theory §4.1) ----------------------

TEST(ContactPair, SharedMassReducedPrescribedAndShared)
{
  // free pair: reduced mass, divided by the larger contact count
  EXPECT_DOUBLE_EQ(gpd::shared_contact_mass(2.0, 6.0, false, false, 1.0, 1.0), 1.5);
  EXPECT_DOUBLE_EQ(gpd::shared_contact_mass(2.0, 6.0, false, false, 3.0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(gpd::shared_contact_mass(2.0, 6.0, false, false, 0.0, 0.0), 1.5);    // at least one
  // prescribed partner: infinite mass, the free one's mass and count
  EXPECT_DOUBLE_EQ(gpd::shared_contact_mass(2.0, 6.0, true, false, 9.0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(gpd::shared_contact_mass(2.0, 6.0, false, true, 4.0, 9.0), 0.5);
  // symmetric in i, j
  EXPECT_EQ(gpd::shared_contact_mass(2.0, 6.0, false, true, 4.0, 9.0), gpd::shared_contact_mass(6.0, 2.0, true, false, 9.0, 4.0));
}

TEST(ContactPair, CrackFacesTouchWithinTheBand)
{
  EXPECT_TRUE(gpd::crack_faces_touch(0.99, 1.0));
  EXPECT_TRUE(gpd::crack_faces_touch(1.0, 1.0));
  EXPECT_TRUE(gpd::crack_faces_touch(1.0019, 1.0));      // (1 + 1e-3)^2 = 1.002001
  EXPECT_FALSE(gpd::crack_faces_touch(1.0021, 1.0));
  EXPECT_FALSE(gpd::crack_faces_touch(0.0, 1.0));        // coincident: no normal
}

TEST(ContactPair, FrictionalWorkIsTheTangentialForceOnTheRelativeMotion)
{
  gpd::FrictionLaw law;
  law.mu_s = 0.5;
  law.mu_k = 0.3;
  const double m = 2.0, dt = 1e-3;
  const gpd::Vec<2> n(0.0, 1.0);
  const gpd::Vec<2> w(4.0, -0.5);    // approaching and sliding fast: slips
  const auto c = gpd::ideal_plastic_contact<2>(law, m, dt, n, w, 0.0);
  ASSERT_EQ(c.mode, gpd::ContactMode::Slip);
  const gpd::Vec<2> ft = gpd::tangential_force<2>(c, n);
  EXPECT_NEAR(ft.dot(n), 0.0, 1e-12 * c.normal);
  EXPECT_NEAR(ft.norm(), 0.3 * c.normal, 1e-12 * c.normal);
  EXPECT_LT(ft[0], 0.0);    // against the sliding
  // the work is mu_k F_n times the relative tangential motion of the step, whatever the
  // normal part of that motion: here the pair moves on at 3.9 m/s along the face
  const gpd::Vec<2> w1(3.9, 0.2);
  EXPECT_NEAR(gpd::frictional_work<2>(ft, w1, dt), 0.3 * c.normal * 3.9 * dt, 1e-12 * c.normal * dt);
  // a pair that has stopped does no work
  EXPECT_EQ(gpd::frictional_work<2>(ft, gpd::Vec<2>(0.0, 0.7), dt), 0.0);
}
