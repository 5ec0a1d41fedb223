// The elastic solid of pair_style gpd/bond as one object (doc/theory.rst §2): kernel, the
// materials of the atom types and their elastic law, hourglass control, artificial viscosity,
// the 2D slab thickness and the stable time step. The pair owns it; fix gpd/damage and
// compute gpd/atom use the same object, so a quantity is computed in one place.
#ifndef GPD_CORE_SOLID_MODEL_H
#define GPD_CORE_SOLID_MODEL_H

#include "elastic.h"
#include "hourglass.h"
#include "kernel.h"
#include "material.h"
#include "thin_support.h"
#include "type_pair_table.h"
#include "types.h"
#include "viscosity.h"

#include <cmath>
#include <vector>

namespace gpd {

struct SolidSettings {
  double h = 0.0;                              // smoothing length; bonds reach 2h
  KernelType kernel = KernelType::CubicSpline;
  PlaneMode plane = PlaneMode::Strain;         // 2D only
  double thickness = 1.0;                      // 2D slab thickness
  double c_hourglass = 1.0;                    // eq. 14
  double alpha_viscosity = 0.0;                // eq. 16
  double dt_safety = 0.3;                      // C of eq. 15
  ElasticLaw law = ElasticLaw::StVenantKirchhoff;    // eqs. 7-10c, or neo-Hookean eqs. 10d-10f
};

// The check of particle masses at the first run (doc/pair_gpd_bond.rst, "Particle mass"): a
// particle's mass must lie within a factor kMassFactor of the lattice mass of its nearest
// bond length (SolidModel::lattice_mass). Regular lattices give 0.7 to 1 (fcc 0.71, hex 0.87,
// square and simple cubic 1) and irregular packings somewhat more than 1; a mass for the
// wrong dimension or of another unit is off by orders of magnitude.
constexpr double kMassFactor = 3.0;
inline bool mass_matches_spacing(double mass, double lattice_mass)
{
  return mass > 0.0 && lattice_mass > 0.0 && mass <= kMassFactor * lattice_mass && kMassFactor * mass >= lattice_mass;
}

class SolidModel {
 public:
  // materials: the materials in use; type_material[t] indexes them for atom type t
  // (1..ntypes), -1 for a type without material; bonded(a, b): type pairs that get bonds.
  SolidModel(const SolidSettings &s, int dim, const std::vector<Material> &materials,
             const std::vector<int> &type_material, const TypePairTable<int> &bonded);

  const SolidSettings &settings() const { return s_; }
  int dim() const { return dim_; }
  const Kernel &kernel() const { return kernel_; }
  double bond_cutoff() const { return 2.0 * s_.h; }
  double thickness_factor() const { return dim_ == 2 ? s_.thickness : 1.0; }

  bool has_material(int type) const { return type_material_[type] >= 0; }
  const Material *material_of_type(int type) const
  {
    const int k = type_material_[type];
    return k >= 0 ? &materials_[k] : nullptr;
  }
  bool bonded(int ta, int tb) const { return has_material(ta) && has_material(tb) && bonded_(ta, tb); }

  // Kernel measure of a particle of mass m: its volume m / rho in 3D, its area m / (rho t) in
  // 2D, where the mass is that of a slab of thickness t; zero for a type without material.
  double measure(double mass, int type) const
  {
    const Material *m = material_of_type(type);
    return m ? mass / (m->density * thickness_factor()) : 0.0;
  }
  // The mass of a particle of this type whose volume is that of a square (2D) or simple cubic
  // (3D) lattice cell of side `spacing`: rho d^2 t in 2D, rho d^3 in 3D; 0 without material.
  double lattice_mass(int type, double spacing) const
  {
    const Material *m = material_of_type(type);
    return m ? m->density * thickness_factor() * std::pow(spacing, dim_) : 0.0;
  }
  // Volume V_i = t A_i (2D) or V_i (3D): weights the energy, the forces and the stress.
  double volume(double mass, int type) const { return thickness_factor() * measure(mass, type); }

  // Hourglass stiffness of a bond (eq. 14) from the kernel measures of its ends, without the
  // 2D thickness t: k_ij = thickness_factor() * this. The pair's rows keep this part in single
  // precision and multiply by t in the loops, so the forces of a 2D body stay proportional to t.
  double hourglass_stiffness_per_thickness(int ti, int tj, double measure_i, double measure_j, double r0) const
  {
    const Material *mi = material_of_type(ti), *mj = material_of_type(tj);
    if (!mi || !mj) return 0.0;
    return gpd::hourglass_stiffness(s_.c_hourglass, mi->youngs, mj->youngs, measure_i, measure_j, kernel_.value(r0), r0);
  }

  ElasticLaw law() const { return s_.law; }
  // First Piola-Kirchhoff stress and energy density of the damaged law (eqs. 9, 10a; neo-Hookean
  // eqs. 10d-10e). The neo-Hookean law is not defined for det F <= 0: such a particle (the pair
  // stops the run for an undamaged one, g = 1; a damaged one in a crushed zone may invert)
  // carries no stress and no energy, as a free fragment does.
  template <int D> void piola(const Mat<D> &F, int type, double g, Mat<D> &P, double &energy_density) const
  {
    if (s_.law == ElasticLaw::StVenantKirchhoff) {
      svk_piola<D>(F, elastic_[type_material_[type]], P, energy_density, g);
    } else if (!neohookean_piola<D>(F, elastic_[type_material_[type]], P, energy_density, g)) {
      P.setZero();
      energy_density = 0.0;
    }
  }
  // piola() and cauchy() of one particle in one evaluation of its law, sigma in Voigt order,
  // with the same bits as each (for a pair that hands its stresses to fix gpd/damage).
  template <int D>
  void piola_cauchy(const Mat<D> &F, int type, double g, Mat<D> &P, double &energy_density, double sigma[6]) const
  {
    if (s_.law == ElasticLaw::StVenantKirchhoff) {
      svk_piola_cauchy<D>(F, elastic_[type_material_[type]], g, P, energy_density, sigma);
    } else if (!(F.determinant() > 0.0)) {
      P.setZero();
      energy_density = 0.0;
      for (int k = 0; k < 6; ++k) sigma[k] = 0.0;
    } else if (!neohookean_piola_cauchy<D>(F, elastic_[type_material_[type]], g, P, energy_density, sigma)) {
      P.setZero();
      energy_density = 0.0;
    }
  }
  // F of a thin particle completed so that the missing directions carry no stress (eqs. 6b-6c;
  // exact for St Venant-Kirchhoff, to first order in the strain for the neo-Hookean law).
  template <int D> Mat<D> complete_thin_gradient(const Mat<D> &F, const Mat<D> &L, int type) const
  {
    const ElasticConstants &e = elastic_[type_material_[type]];
    return gpd::complete_thin_gradient<D>(F, L, e.lambda, e.mu);
  }
  // Full 3x3 Cauchy stress (eq. 10); zero for an inverted particle of the neo-Hookean law.
  template <int D> Mat3 cauchy(const Mat<D> &F, int type, double g) const
  {
    if (s_.law == ElasticLaw::StVenantKirchhoff) return svk_cauchy<D>(F, elastic_[type_material_[type]], g);
    if (!(F.determinant() > 0.0)) return Mat3::Zero();
    return neohookean_cauchy<D>(F, elastic_[type_material_[type]], g);
  }

  // Artificial viscosity on a bond (eq. 16) with the mean density and P-wave speed of its ends.
  bool viscous() const { return s_.alpha_viscosity > 0.0; }
  template <int D>
  Vec<D> viscous_force(int ti, int tj, double Vi, double g_norm, const Vec<D> &xij, const Vec<D> &vij) const
  {
    const int a = type_material_[ti], b = type_material_[tj];
    const double rho = 0.5 * (materials_[a].density + materials_[b].density);
    const double c = 0.5 * (wave_speed_[a] + wave_speed_[b]);
    return viscous_bond_force<D>(s_.alpha_viscosity, rho, c, s_.h, 1.0, Vi, g_norm, xij, vij);
  }

  double max_wave_speed() const;
  // eq. 15: C h / (c_p sqrt(1 + c_hg / 4) + |v|max)
  double stable_time_step(double vmax) const;
  // the limit of stability: eq. 15 with C = 1 and |v|max = 0, h / (c_p sqrt(1 + c_hg / 4))
  double stability_limit() const;
  // a time step above this many times stability_limit() is refused at setup: white-noise runs
  // (2D and 3D, both kernels) blew up from 1.8-2.0 times it with hourglass 0 and 1, from 1.1
  // times with hourglass 4 (doc/pair_gpd_bond.rst, "Stability checks")
  static constexpr double kTimestepErrorFactor = 2.0;
  // a particle moving more than this fraction of h in one step, or faster than this fraction
  // of the largest P-wave speed, stops the run (no elastic or fracture process of the solid
  // gives particle speeds near c_p: behind a wave |v| = |sigma| / (rho c_p))
  static constexpr double kMaxStepFraction = 0.5;
  static constexpr double kMaxSpeedFraction = 0.5;

 private:
  SolidSettings s_;
  int dim_;
  Kernel kernel_;
  std::vector<Material> materials_;
  std::vector<int> type_material_;
  TypePairTable<int> bonded_;
  std::vector<ElasticConstants> elastic_;    // per material
  std::vector<double> wave_speed_;           // per material: c_p of the in-plane law
};

}    // namespace gpd

#endif
