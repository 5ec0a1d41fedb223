#include "covering_cone.h"

#include "types.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gpd {

double plane_covering_angle(const double *dirs, int ndir, int dim)
{
  const double half_pi = 0.5 * M_PI;
  if (ndir <= 0) return half_pi;
  if (dim == 2) {
    std::vector<double> ang;
    ang.reserve(ndir);
    for (int k = 0; k < ndir; ++k) {
      const double x = dirs[3 * k], y = dirs[3 * k + 1];
      if (x == 0.0 && y == 0.0) continue;
      double t = std::atan2(y, x);
      if (t < 0.0) t += M_PI;
      if (t >= M_PI) t -= M_PI;
      ang.push_back(t);
    }
    if (ang.empty()) return half_pi;
    std::sort(ang.begin(), ang.end());
    double gap = ang.front() + M_PI - ang.back();
    for (size_t k = 1; k < ang.size(); ++k) gap = std::max(gap, ang[k] - ang[k - 1]);
    return 0.5 * gap;
  }
  std::vector<Vec3> unit;
  unit.reserve(ndir);
  for (int k = 0; k < ndir; ++k) {
    const Vec3 d(dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2]);
    const double r = d.norm();
    if (r > 0.0) unit.push_back(d / r);
  }
  if (unit.empty()) return half_pi;
  constexpr int ntest = 2000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  double worst = 0.0;    // largest over test normals of the smallest angle to a direction
  for (int t = 0; t < ntest; ++t) {
    const double z = (t + 0.5) / ntest;    // upper half sphere
    const double rho = std::sqrt(1.0 - z * z);
    const Vec3 m(rho * std::cos(golden * t), rho * std::sin(golden * t), z);
    double best = 0.0;
    for (const Vec3 &u : unit) best = std::max(best, std::fabs(m.dot(u)));
    worst = std::max(worst, std::acos(std::min(1.0, best)));
  }
  return worst;
}

}    // namespace gpd
