// Cohesive law of law softening (core/cohesive.h, theory eqs. 24a-24c): the traction falls
// linearly from the bond strength to zero at w_c, a full opening dissipates sigma_b w_c / 2,
// unloading goes towards the origin no stiffer than the elastic bond, and the crack-area share
// makes the bonds crossing a plane of an isotropic family carry sigma_b per unit area.
#include "cohesive.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {
constexpr double kArea = 1e-6;    // crack-area weight of the bond (m^2)
}

TEST(Cohesive, KappaAndCriticalOpening)
{
  EXPECT_DOUBLE_EQ(gpd::cohesive_kappa(2), M_PI / 4.0);
  EXPECT_DOUBLE_EQ(gpd::cohesive_kappa(3), 2.0 / 3.0);
  // w_c = kappa 2 G_f / (lambda sigma_t)
  const gpd::CohesiveLaw law(5e6, 1.2, 40.0, 50e9, 2);
  EXPECT_DOUBLE_EQ(law.sigma_b, 6e6);
  EXPECT_NEAR(law.w_c, M_PI / 4.0 * 2.0 * 40.0 / 6e6, 1e-20);
}

TEST(Cohesive, LoadingBranchDissipatesHalfStrengthTimesCriticalOpening)
{
  const double r_b = 1e-3;
  const gpd::CohesiveLaw law(4e6, 1.0, 30.0, 60e9, 3);
  gpd::CohesiveState st{r_b, 0.0};
  bool open = false;
  // monotonic opening: t(w) = sigma_b (1 - w / w_c); work integral by the trapezoidal rule
  const int n = 20000;
  double work = 0.0, t_prev = law.traction(r_b, st, kArea, open);
  EXPECT_DOUBLE_EQ(t_prev, 4e6);
  for (int k = 1; k <= n + 10; ++k) {
    const double w = 1.001 * law.w_c * k / n;
    const double t = law.traction(r_b + w, st, kArea, open);
    if (k <= n) EXPECT_NEAR(t, 4e6 * std::max(0.0, 1.0 - w / law.w_c), 1e-6);
    work += 0.5 * (t + t_prev) * (1.001 * law.w_c / n);
    t_prev = t;
  }
  EXPECT_TRUE(open);
  EXPECT_NEAR(work, 0.5 * law.sigma_b * law.w_c, 2e-3 * 0.5 * law.sigma_b * law.w_c);
  EXPECT_EQ(law.traction(r_b + 0.5 * law.w_c, st, kArea, open), 0.0);    // fully open stays open
}

TEST(Cohesive, UnloadingGoesTowardsTheOriginWithACappedStiffness)
{
  const double r_b = 1e-3, E = 60e9;
  const gpd::CohesiveLaw law(4e6, 1.0, 30.0, E, 2);
  gpd::CohesiveState st{r_b, 0.0};
  bool open = false;
  const double w1 = 0.4 * law.w_c;
  const double t1 = law.traction(r_b + w1, st, kArea, open);
  EXPECT_NEAR(st.w_max, w1, 1e-12 * w1);
  // back to half the opening: linear towards the origin from (w1, t1)
  EXPECT_NEAR(law.traction(r_b + 0.5 * w1, st, kArea, open), 0.5 * t1, 1e-9 * t1);
  EXPECT_NEAR(st.w_max, w1, 1e-12 * w1);    // history kept
  EXPECT_EQ(law.traction(r_b - 1e-9, st, kArea, open), 0.0);    // closed: contact's business
  // reloading follows the unloading line back up to the envelope
  EXPECT_NEAR(law.traction(r_b + w1, st, kArea, open), t1, 1e-9 * t1);
  // right after the break (w_max below w_e = sigma_b r_b / E) the slope is capped at the
  // elastic stiffness sigma_b / w_e
  gpd::CohesiveState fresh{r_b, 0.0};
  const double w_e = law.sigma_b * r_b / E;
  law.traction(r_b + 0.1 * w_e, fresh, kArea, open);
  const double t_small = law.traction(r_b + 0.05 * w_e, fresh, kArea, open);
  EXPECT_LE(t_small / (0.05 * w_e), law.sigma_b / w_e * (1.0 + 1e-12));
}

TEST(Cohesive, TheEnergyTheBreakReleasedIsPartOfTheBondsFractureEnergy)
{
  // eq. 24e: a bond whose break released e dissipates area sigma_b w_c / 2 - e on opening
  // fully, so that release and cohesive work together are its share of G_f
  const double r_b = 1e-3;
  const gpd::CohesiveLaw law(4e6, 1.0, 30.0, 60e9, 3);
  const double share = 0.5 * kArea * law.sigma_b * law.w_c;
  for (const double e : {0.0, 0.3 * share, -0.2 * share}) {
    gpd::CohesiveState st{r_b, 0.0, e};
    const double wc = law.critical_opening(st, kArea);
    EXPECT_NEAR(wc, law.w_c * (1.0 - e / share), 1e-12 * law.w_c);
    bool open = false;
    const int n = 20000;
    double work = 0.0, t_prev = law.traction(r_b, st, kArea, open);
    EXPECT_DOUBLE_EQ(t_prev, law.sigma_b);    // the traction is continuous at the break
    for (int k = 1; k <= n + 10; ++k) {
      const double dw = 1.001 * wc / n;
      const double t = law.traction(r_b + k * dw, st, kArea, open);
      work += 0.5 * (t + t_prev) * dw;
      t_prev = t;
    }
    EXPECT_TRUE(open);
    EXPECT_NEAR(kArea * work + e, share, 2e-3 * share);
  }
  // a break that released the whole share leaves a free face at once
  gpd::CohesiveState spent{r_b, 0.0, 1.5 * share};
  bool open = false;
  EXPECT_EQ(law.critical_opening(spent, kArea), 0.0);
  EXPECT_EQ(law.traction(r_b + 1e-9, spent, kArea, open), 0.0);
  EXPECT_TRUE(open);
}

TEST(Cohesive, AreaShareGivesTheStrengthPerUnitAreaOfAnIsotropicFamily)
{
  // A particle with a dense isotropic family of bonds of length r: a_i = 2 d V / (N r). The bonds
  // crossing a unit area of a plane (normal n) are those with X.n > 0 from rho = 1/V particles
  // per unit volume, each crossing with probability X.n per unit area; the normal traction of
  // their forces a t X/|X| is rho sum_{X.n>0} a t (X.n) (X.n / r) = sigma_b for t = sigma_b.
  for (int dim : {2, 3}) {
    const double V = 2.5e-9, r = 1.5e-3;
    const int N = dim == 2 ? 3600 : 400 * 400;
    double sum_cos2 = 0.0;    // sum over X.n > 0 of (X.n)^2 / r, with r factored out below
    if (dim == 2) {
      for (int k = 0; k < N; ++k) {
        const double c = std::cos(2.0 * M_PI * (k + 0.5) / N);
        if (c > 0.0) sum_cos2 += c * c;
      }
    } else {
      const int nt = 400;
      for (int a = 0; a < nt; ++a)
        for (int b = 0; b < nt; ++b) {
          const double z = -1.0 + 2.0 * (a + 0.5) / nt;    // uniform on the sphere
          if (z > 0.0) sum_cos2 += z * z;
        }
    }
    const double a_i = gpd::crack_area_share(dim, V, N * r);
    const double traction = (1.0 / V) * a_i * sum_cos2 * r;    // per unit sigma_b
    EXPECT_NEAR(traction, 1.0, 1e-3) << "dim " << dim;
  }
  EXPECT_EQ(gpd::crack_area_share(2, 1.0, 0.0), 0.0);
}
