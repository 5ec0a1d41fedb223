// The bond loops of bond_loops.h compiled for the instruction sets a CPU may have, and the
// choice among them at run time (doc/architecture.rst, "The bond kernel"). All variants do
// the same additions and multiplications lane by lane in the same order, without fused
// multiply-add, so they give the same bits; the wide one only does four lanes at a time.
#include "bond_loops.h"

namespace gpd {

namespace {

template <int D, class P> void deformation_sum_p(const ActiveBonds &a, const double *x, int i, double *G)
{
  deformation_sum_with<D, P>(a, x, i, G);
}
template <int D, class P, bool E>
double hourglass_p(const ActiveBonds &a, const double *x, const double *Fc, const int *fragment, int i, double *Q,
                   double *force)
{
  return hourglass_pass_with<D, P, E>(a, x, Fc, fragment, i, Q, force);
}
template <int D, class P> void stress_force_p(const ActiveBonds &a, const double *Ac, int i, double Vi, double *f)
{
  stress_force_with<D, P>(a, Ac, i, Vi, f);
}
template <int D, class P>
double hourglass_virial_p(const ActiveBonds &a, const double *x, const double *Fc, const int *fragment, int i,
                          double *Q, double *force, double *W)
{
  return hourglass_pass_with<D, P, true, true>(a, x, Fc, fragment, i, Q, force, W);
}
template <int D, class P>
void stress_force_virial_p(const ActiveBonds &a, const double *Ac, int i, double Vi, double *f, const double *x,
                           double *W)
{
  stress_force_with<D, P, true>(a, Ac, i, Vi, f, x, W);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define GPD_WIDE_DISPATCH 1
// 3D with four-lane AVX2 packs (the fourth lane zero); "avx2" only: no FMA, no contraction
__attribute__((target("avx2"))) void deformation_sum_avx2(const ActiveBonds &a, const double *x, int i, double *G)
{
  deformation_sum_with<3, HardwarePack4>(a, x, i, G);
}
__attribute__((target("avx2"))) double hourglass_avx2(const ActiveBonds &a, const double *x, const double *Fc,
                                                      const int *fragment, int i, double *Q, double *force)
{
  return hourglass_pass_with<3, HardwarePack4, false>(a, x, Fc, fragment, i, Q, force);
}
__attribute__((target("avx2"))) double hourglass_energy_avx2(const ActiveBonds &a, const double *x, const double *Fc,
                                                             const int *fragment, int i, double *Q, double *force)
{
  return hourglass_pass_with<3, HardwarePack4, true>(a, x, Fc, fragment, i, Q, force);
}
__attribute__((target("avx2"))) void stress_force_avx2(const ActiveBonds &a, const double *Ac, int i, double Vi,
                                                      double *f)
{
  stress_force_with<3, HardwarePack4>(a, Ac, i, Vi, f);
}
__attribute__((target("avx2"))) double hourglass_virial_avx2(const ActiveBonds &a, const double *x, const double *Fc,
                                                             const int *fragment, int i, double *Q, double *force,
                                                             double *W)
{
  return hourglass_pass_with<3, HardwarePack4, true, true>(a, x, Fc, fragment, i, Q, force, W);
}
__attribute__((target("avx2"))) void stress_force_virial_avx2(const ActiveBonds &a, const double *Ac, int i,
                                                             double Vi, double *f, const double *x, double *W)
{
  stress_force_with<3, HardwarePack4, true>(a, Ac, i, Vi, f, x, W);
}
#endif

}    // namespace

bool wide_vectors_available()
{
#if defined(GPD_WIDE_DISPATCH)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#elif defined(__AVX2__)
  return true;
#else
  return false;
#endif
}

// the loops of one pack type
template <int D, class P> BondLoops<D> loops_of(const char *name)
{
  BondLoops<D> b;
  b.deformation_sum = deformation_sum_p<D, P>;
  b.hourglass = hourglass_p<D, P, false>;
  b.hourglass_energy = hourglass_p<D, P, true>;
  b.stress_force = stress_force_p<D, P>;
  b.hourglass_virial = hourglass_virial_p<D, P>;
  b.stress_force_virial = stress_force_virial_p<D, P>;
  b.name = name;
  return b;
}

template <> BondLoops<2> bond_loops<2>(bool)
{
  // two lanes are SSE2, which every x86-64 has; elsewhere the compiler maps them
  return loops_of<2, HardwarePack2>("2-lane");
}

template <> BondLoops<3> bond_loops<3>(bool wide)
{
#if defined(GPD_WIDE_DISPATCH)
  if (wide && wide_vectors_available()) {
    BondLoops<3> b;
    b.deformation_sum = deformation_sum_avx2;
    b.hourglass = hourglass_avx2;
    b.hourglass_energy = hourglass_energy_avx2;
    b.stress_force = stress_force_avx2;
    b.hourglass_virial = hourglass_virial_avx2;
    b.stress_force_virial = stress_force_virial_avx2;
    b.name = "avx2";
    return b;
  }
#elif defined(__AVX2__)
  if (wide) return loops_of<3, HardwarePack4>("avx2");
#endif
  (void) wide;
  return loops_of<3, ScalarPack<3>>("scalar");
}

}    // namespace gpd
