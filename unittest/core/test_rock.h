// Test helper: a rock material with the given elastic constants (Hoek-Brown constants of a
// granite-like rock, which the elastic tests do not use).
#ifndef GPD_TEST_ROCK_H
#define GPD_TEST_ROCK_H

#include "material.h"

namespace gpd_test {

inline gpd::Material rock(double E = 50e9, double nu = 0.25, double rho = 2650.0)
{
  gpd::Material m;
  m.name = "test";
  m.density = rho;
  m.youngs = E;
  m.poisson = nu;
  m.hb.sigma_c = 200e6;
  m.hb.m_b = 25.0;
  m.hb.s = 1.0;
  m.hb.a = 0.5;
  return m;
}

}    // namespace gpd_test

#endif
