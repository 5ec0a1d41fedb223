// The solid model of pair gpd/bond (core/solid_model.h) and the type-pair table: kernel
// measure and volume with the 2D thickness, bonded type pairs, hourglass stiffness and
// viscous force symmetric in the two ends, stresses of the material's elastic law.
#include "solid_model.h"
#include "type_pair_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

gpd::Material rock(const char *name, double rho, double E, double nu)
{
  gpd::Material m;
  m.name = name;
  m.density = rho;
  m.youngs = E;
  m.poisson = nu;
  m.hb = {100e6, 10.0, 1.0, 0.5};
  return m;
}

}    // namespace

TEST(TypePairTable, SymmetricRanges)
{
  gpd::TypePairTable<int> t(4, 0);
  t.set(1, 2, 3, 4, 7);
  EXPECT_EQ(t(1, 3), 7);
  EXPECT_EQ(t(4, 2), 7);
  EXPECT_EQ(t(1, 2), 0);
  EXPECT_EQ(t(3, 4), 0);
  EXPECT_EQ(t.ntypes(), 4);
}

TEST(SolidModel, MeasureVolumeBondedAndSymmetricBondTerms)
{
  gpd::SolidSettings s;
  s.h = 1.5e-3;
  s.thickness = 0.02;
  s.alpha_viscosity = 0.5;
  s.c_hourglass = 2.0;
  gpd::TypePairTable<int> bonded(3, 1);
  bonded(1, 2) = bonded(2, 1) = 0;    // pair_coeff 1 2 none
  const gpd::SolidModel model(s, 2, {rock("a", 2500, 50e9, 0.2), rock("b", 2700, 70e9, 0.3)}, {-1, 0, 1, -1}, bonded);
  // 2D: a particle of mass rho A t has kernel measure A and volume t A
  EXPECT_NEAR(model.measure(2500.0 * 1e-6 * 0.02, 1), 1e-6, 1e-20);
  EXPECT_NEAR(model.volume(2500.0 * 1e-6 * 0.02, 1), 0.02e-6, 1e-22);
  EXPECT_EQ(model.measure(1.0, 3), 0.0);    // NULL type
  EXPECT_FALSE(model.bonded(1, 2));
  EXPECT_TRUE(model.bonded(2, 2));
  EXPECT_FALSE(model.bonded(1, 3));         // NULL type never bonds
  EXPECT_DOUBLE_EQ(model.bond_cutoff(), 3e-3);
  // hourglass stiffness (without the thickness, which the loops apply) and viscous force: the same from both ends
  EXPECT_EQ(model.hourglass_stiffness_per_thickness(1, 2, 1e-6, 2e-6, 1e-3), model.hourglass_stiffness_per_thickness(2, 1, 2e-6, 1e-6, 1e-3));
  EXPECT_EQ(model.hourglass_stiffness_per_thickness(1, 3, 1e-6, 2e-6, 1e-3), 0.0);
  const gpd::Vec<2> x(1e-3, 2e-4), v(-3.0, 1.0);
  const gpd::Vec<2> fij = model.viscous_force<2>(1, 2, 1e-6, 4e3, x, v);
  const gpd::Vec<2> fji = model.viscous_force<2>(2, 1, 1e-6, 4e3, gpd::Vec<2>(-x), gpd::Vec<2>(-v));
  EXPECT_LT((fij + fji).norm(), 1e-15 * fij.norm());
  EXPECT_GT(fij.norm(), 0.0);
  // an approaching bond is pushed apart: the force on i points away from j
  EXPECT_LT(fij.dot(x), 0.0);
  // the Cauchy stress of a small uniaxial strain is Hooke's law (plane strain)
  gpd::Mat<2> F = gpd::Mat<2>::Identity();
  F(0, 0) = 1.0 + 1e-7;
  const gpd::Mat3 sig = model.cauchy<2>(F, 1, 1.0);
  const double lam = 50e9 * 0.2 / (1.2 * 0.6), mu = 50e9 / 2.4;
  EXPECT_NEAR(sig(0, 0), (lam + 2.0 * mu) * 1e-7, 1e-6 * (lam + 2.0 * mu) * 1e-7);
  EXPECT_NEAR(sig(2, 2), lam * 1e-7, 1e-6 * lam * 1e-7);
}

// Issue 11: the mass check of the first run compares a particle's mass with the lattice
// mass of its spacing (rho d^2 t in 2D, rho d^3 in 3D) within a factor 3
TEST(SolidModel, LatticeMassAndMassCheck)
{
  gpd::SolidSettings s;
  s.h = 1.5e-3;
  s.thickness = 0.02;
  gpd::TypePairTable<int> bonded(2, 1);
  const gpd::SolidModel m2(s, 2, {rock("a", 2500, 50e9, 0.2)}, {-1, 0, -1}, bonded);
  EXPECT_NEAR(m2.lattice_mass(1, 1e-3), 2500.0 * 1e-6 * 0.02, 1e-18);
  EXPECT_EQ(m2.lattice_mass(2, 1e-3), 0.0);    // NULL type
  s.thickness = 1.0;
  const gpd::SolidModel m3(s, 3, {rock("a", 2500, 50e9, 0.2)}, {-1, 0, -1}, bonded);
  EXPECT_NEAR(m3.lattice_mass(1, 1e-3), 2500.0 * 1e-9, 1e-21);
  const double lat = 2.5e-6;
  EXPECT_TRUE(gpd::mass_matches_spacing(lat, lat));
  EXPECT_TRUE(gpd::mass_matches_spacing(0.707 * lat, lat));     // fcc: d^3 / sqrt(2)
  EXPECT_TRUE(gpd::mass_matches_spacing(2.9 * lat, lat));
  EXPECT_TRUE(gpd::mass_matches_spacing(lat / 2.9, lat));
  EXPECT_FALSE(gpd::mass_matches_spacing(100.0 * lat, lat));    // 100 x the mass
  EXPECT_FALSE(gpd::mass_matches_spacing(lat / 3.1, lat));
  EXPECT_FALSE(gpd::mass_matches_spacing(2500.0 * 1e-9, 2500.0 * 1e-6));    // rho dx^3 in 2D
  EXPECT_FALSE(gpd::mass_matches_spacing(0.0, lat));
  EXPECT_FALSE(gpd::mass_matches_spacing(lat, 0.0));
  EXPECT_FALSE(gpd::mass_matches_spacing(std::nan(""), lat));
}
