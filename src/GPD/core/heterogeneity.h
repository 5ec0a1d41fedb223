// Heterogeneous bond strengths (doc/theory.rst §3.3, eq. 23): each bond's strengths are
// scaled by a factor lambda drawn from (seed, lower atom ID, higher atom ID), so a bond gets
// the same factor on both of its sides and on any number of MPI ranks.
#ifndef GPD_CORE_HETEROGENEITY_H
#define GPD_CORE_HETEROGENEITY_H

#include <cmath>
#include <cstdint>

namespace gpd {

// Deterministic uniform number in (0, 1) from a seed and an unordered pair of tags
// (SplitMix64 finaliser, Steele et al. 2014).
inline double pair_uniform(std::uint64_t seed, std::int64_t tag_a, std::int64_t tag_b)
{
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t lo = (std::uint64_t) (tag_a < tag_b ? tag_a : tag_b);
  const std::uint64_t hi = (std::uint64_t) (tag_a < tag_b ? tag_b : tag_a);
  const std::uint64_t z = mix(mix(mix(seed) ^ lo) ^ (hi * 0x632be59bd9b4e019ULL));
  return ((z >> 11) + 0.5) * (1.0 / 9007199254740992.0);    // 53 bits, never 0 or 1
}

// Weibull factor with modulus m and unit mean: (-ln U)^(1/m) / Gamma(1 + 1/m).
struct WeibullScale {
  double inv_m = 1.0, inv_mean = 1.0;
  explicit WeibullScale(double m = 1.0) : inv_m(1.0 / m), inv_mean(1.0 / std::tgamma(1.0 + 1.0 / m)) {}
  double operator()(double u) const { return std::pow(-std::log(u), inv_m) * inv_mean; }
};

// Fraction of the bonds whose Weibull factor (modulus m, unit mean) is below `fraction` of
// the mean: 1 - exp(-(fraction Gamma(1 + 1/m))^m). For m = 1 about 1 % of the bonds are
// below 1 % of the mean strength, for m = 0.5 13 %, for m = 0.1 94 %.
inline double weibull_fraction_below(double m, double fraction)
{
  const double g = std::tgamma(1.0 + 1.0 / m);
  if (!std::isfinite(g)) return 1.0;
  return 1.0 - std::exp(-std::pow(fraction * g, m));
}

// Admissible Weibull moduli of fix gpd/damage (doc/fix_gpd_damage.rst): m >= 1 is fine;
// 0.5 <= m < 1 is legal but warned about (more than 1 % of the bonds would carry under 1 %
// of the mean strength and break at the first load); m < 0.5 is refused (more than 13 %).
constexpr double kWeibullWarnBelow = 1.0;
constexpr double kWeibullErrorBelow = 0.5;
enum class WeibullCheck { Ok, Warn, Error };
inline WeibullCheck check_weibull_modulus(double m)
{
  if (!(m >= kWeibullErrorBelow) || !std::isfinite(m)) return WeibullCheck::Error;
  return m < kWeibullWarnBelow ? WeibullCheck::Warn : WeibullCheck::Ok;
}

// The strength factor of every bond: 1 (uniform) or Weibull with modulus m and a seed.
class StrengthHeterogeneity {
 public:
  StrengthHeterogeneity() = default;
  StrengthHeterogeneity(double weibull_modulus, std::uint64_t seed) :
      weibull_(true), modulus_(weibull_modulus), seed_(seed), scale_(weibull_modulus)
  {
  }
  bool uniform() const { return !weibull_; }
  double modulus() const { return modulus_; }
  double factor(std::int64_t tag_a, std::int64_t tag_b) const
  {
    return weibull_ ? scale_(pair_uniform(seed_, tag_a, tag_b)) : 1.0;
  }

 private:
  bool weibull_ = false;
  double modulus_ = 0.0;
  std::uint64_t seed_ = 0;
  WeibullScale scale_;
};

}    // namespace gpd

#endif
