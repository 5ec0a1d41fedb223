// The elastic laws of pair_style gpd/bond in total-Lagrangian form (doc/theory.rst §2.5).
// St Venant-Kirchhoff (eqs. 7-10, the default, `law svk`):
// Green strain E = (F^T F - I)/2, S = lambda tr(E) I + 2 mu E, P = F S, sigma = P F^T / J.
// In 2D the law acts on the in-plane block; plane strain keeps E33 = 0, plane stress keeps
// S33 = 0, which is the same in-plane law with lambda* = 2 lambda mu / (lambda + 2 mu).
// Compressible neo-Hookean (eqs. 10d-10f, `law neohookean`):
// W = mu/2 (I1 - 3 - 2 ln J) + lambda/2 (ln J)^2, P = mu (F - F^-T) + lambda ln J F^-T; the
// same lambda, mu at small strain, and stable in large compression (W -> inf as J -> 0).
#ifndef GPD_CORE_ELASTIC_H
#define GPD_CORE_ELASTIC_H

#include "material.h"
#include "types.h"

#include <cmath>
#include <string>

namespace gpd {

enum class PlaneMode { Strain, Stress };

enum class ElasticLaw { StVenantKirchhoff, NeoHookean };

// "svk" or "neohookean" (pair_style keyword `law`); false for any other word
bool parse_elastic_law(const std::string &word, ElasticLaw &law);
const char *elastic_law_name(ElasticLaw law);

struct ElasticConstants {
  double lambda = 0.0;    // effective first Lame constant for the dimension/plane mode
  double mu = 0.0;        // shear modulus
  double lambda3d = 0.0;  // the 3D lambda (for the out-of-plane stress in 2D)
  PlaneMode mode = PlaneMode::Strain;
};

ElasticConstants elastic_constants(const Material &m, int dim, PlaneMode mode);

// P-wave speed of the in-plane law: sqrt((lambda + 2 mu) / rho), theory eq. (15).
double p_wave_speed(const Material &m, int dim, PlaneMode mode);

// Second Piola-Kirchhoff stress (D x D) and strain-energy density per reference volume of
// the damaged law (theory eqs. 10a-10b): the volumetric-deviatoric split of the Green strain,
// E = (tr E / n) I + E_dev, with the tensile volumetric part and the deviatoric part scaled
// by the stiffness factor g = 1 - D and the compressive volumetric part kept, so damaged rock
// still resists closing:
//   W = g (K <tr E>+^2 / 2 + mu |E_dev|^2) + K <tr E>-^2 / 2,   K = lambda + 2 mu / n,
// n = 3 (3D, plane strain: E33 = 0 belongs to the 3D trace and deviator), n = 2 (plane stress,
// whose in-plane law is 2D with lambda*). For g = 1 this is the St Venant-Kirchhoff law.
// s33 returns the out-of-plane S33 of plane strain (0 otherwise).
template <int D>
inline void svk_second_piola(const Mat<D> &E, const ElasticConstants &c, double g, Mat<D> &S, double &energy_density,
                             double &s33)
{
  const double n = (D == 2 && c.mode == PlaneMode::Stress) ? 2.0 : 3.0;
  const double bulk = c.lambda + 2.0 * c.mu / n;
  const double trE = E.trace();
  const double dev_sq = E.squaredNorm() - trE * trE / n;    // |E_dev|^2, E33 = 0 included
  const double tr_pos = trE > 0.0 ? trE : 0.0, tr_neg = trE - tr_pos;
  const double p = bulk * (g * tr_pos + tr_neg);               // volumetric stress
  S = (p - g * 2.0 * c.mu * trE / n) * Mat<D>::Identity() + g * 2.0 * c.mu * E;
  energy_density = 0.5 * bulk * (g * tr_pos * tr_pos + tr_neg * tr_neg) + g * c.mu * dev_sq;
  s33 = (D == 2 && c.mode == PlaneMode::Strain) ? p - g * 2.0 * c.mu * trE / n : 0.0;
}

// First Piola-Kirchhoff stress P = F S and strain-energy density (eqs. 7-10; g as above).
template <int D>
inline void svk_piola(const Mat<D> &F, const ElasticConstants &c, Mat<D> &P, double &energy_density, double g = 1.0)
{
  const Mat<D> E = 0.5 * (F.transpose() * F - Mat<D>::Identity());
  Mat<D> S;
  double s33;
  svk_second_piola<D>(E, c, g, S, energy_density, s33);
  P = F * S;
}

// Full 3x3 Cauchy stress of a particle with deformation gradient F (D x D), symmetric (the
// Voigt components of svk_piola_cauchy).
template <int D> Mat3 svk_cauchy(const Mat<D> &F, const ElasticConstants &c, double g = 1.0);
// svk_piola and svk_cauchy in one evaluation of the strain and stress: P, the energy density
// and sigma = P F^T / J in Voigt order (xx yy zz xy xz yz, each shear the mean of its two
// entries). Written out in 2D so that the pair can keep the stresses for fix gpd/damage at
// little cost; the same bits as Eigen's P * F^T / J followed by to_voigt (svk_cauchy is this
// function; the test checks the bits).
template <int D>
inline void svk_piola_cauchy(const Mat<D> &F, const ElasticConstants &c, double g, Mat<D> &P, double &energy_density,
                             double sigma[6])
{
  const Mat<D> E = 0.5 * (F.transpose() * F - Mat<D>::Identity());
  Mat<D> S;
  double S33;
  svk_second_piola<D>(E, c, g, S, energy_density, S33);
  P = F * S;
  if constexpr (D == 3) {
    const Mat3 s = P * F.transpose() / F.determinant();
    sigma[0] = s(0, 0);
    sigma[1] = s(1, 1);
    sigma[2] = s(2, 2);
    sigma[3] = 0.5 * (s(0, 1) + s(1, 0));
    sigma[4] = 0.5 * (s(0, 2) + s(2, 0));
    sigma[5] = 0.5 * (s(1, 2) + s(2, 1));
  } else {
    // (P F^T)_ab = P_a0 F_b0 + P_a1 F_b1, as Eigen sums a 2 x 2 product
    auto pft = [&](int a, int b) { return P(a, 0) * F(b, 0) + P(a, 1) * F(b, 1); };
    double F33 = 1.0;
    if (c.mode == PlaneMode::Stress) {
      // S33 = 0 of the undamaged law; the in-plane law with lambda* already accounts for it
      const double E33 = -c.lambda3d / (c.lambda3d + 2.0 * c.mu) * E.trace();
      F33 = std::sqrt(1.0 + 2.0 * E33);
    }
    const double J = F.determinant() * F33;
    sigma[0] = pft(0, 0) / J;
    sigma[1] = pft(1, 1) / J;
    sigma[2] = F33 * S33 * F33 / J;
    sigma[3] = 0.5 * (pft(0, 1) / J + pft(1, 0) / J);
    sigma[4] = sigma[5] = 0.0;
  }
}

// ---- compressible neo-Hookean (theory eqs. 10d-10f) ----------------------------------
//
// The 3D law on a 3x3 F with J = det F > 0 (theory eq. 10d):
//   W = mu/2 (I1 - 3 - 2 ln J) + lambda/2 (ln J)^2,   P = mu (F - F^-T) + lambda ln J F^-T,
// with I1 = tr(F^T F) and the 3D lambda. Damaged (eq. 10e, g = 1 - D as for SVK): W splits
// into a deviatoric part W_dev = mu/2 (I1 - 3 J^(2/3)) >= 0 and the volumetric part
// W_vol(J) = W(J^(1/3) I); W_g = g W_dev + g W_vol for J > 1 and g W_dev + W_vol for J <= 1
// (compression kept), so g = 1 is the law above. Returns false, with P and W set to NaN, if
// J <= 0 or F is not finite (an inverted particle: the caller stops the run).
bool neohookean_piola3(const Mat3 &F, double lambda, double mu, double g, Mat3 &P, double &energy_density);

// The law of dimension D: 3D as above; 2D plane strain is the 3D law with F33 = 1; 2D plane
// stress is the 3D law with F33 > 0 the root of P33 = 0 (eq. 10f; found by a safeguarded
// Newton iteration), whose in-plane block of P is dW/dF of the reduced energy. F33 returns the
// out-of-plane stretch (1 in 3D and plane strain). Uses c.lambda3d and c.mu.
template <int D>
bool neohookean_piola(const Mat<D> &F, const ElasticConstants &c, Mat<D> &P, double &energy_density, double g = 1.0,
                      double *F33 = nullptr);

// Full 3x3 Cauchy stress sigma = P F^T / J of the neo-Hookean law (NaN if J <= 0).
template <int D> Mat3 neohookean_cauchy(const Mat<D> &F, const ElasticConstants &c, double g = 1.0);
// neohookean_piola and neohookean_cauchy in one evaluation, sigma in Voigt order (the same
// bits as each: neohookean_cauchy is this function). Returns false as neohookean_piola does.
template <int D>
bool neohookean_piola_cauchy(const Mat<D> &F, const ElasticConstants &c, double g, Mat<D> &P,
                             double &energy_density, double sigma[6]);

}    // namespace gpd

#endif
