#include "cell_grid.h"

#include <algorithm>
#include <cmath>

namespace gpd {

void CellGrid::build(const double *x, int n, int dim, double cutoff)
{
  dim_ = dim;
  for (int d = 0; d < 3; d++) {
    lo_[d] = 0.0;
    count_[d] = 1;
  }
  double hi[3] = {0.0, 0.0, 0.0};
  for (int d = 0; d < dim && n > 0; d++) {
    lo_[d] = hi[d] = x[d];
    for (int i = 1; i < n; i++) {
      lo_[d] = std::min(lo_[d], x[3 * (std::size_t) i + d]);
      hi[d] = std::max(hi[d], x[3 * (std::size_t) i + d]);
    }
  }
  // cells of cutoff / 2 (two cells of reach: a fifth of the points of one-cutoff cells are
  // visited), doubled while they would outnumber the points by far (a sparse set)
  const double limit = std::max(8.0 * n, 4096.0);
  size_ = cutoff / 2.0;
  double per_axis[3] = {1.0, 1.0, 1.0};
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < dim; d++) {
      per_axis[d] = std::floor((hi[d] - lo_[d]) / size_) + 1.0;
      if (!(per_axis[d] >= 1.0)) per_axis[d] = 1.0;    // not finite: a point with no position
      total *= per_axis[d];
    }
    if (total <= limit || !std::isfinite(size_)) break;
    size_ *= 2.0;
  }
  reach_ = (int) std::ceil(cutoff / size_);
  for (int d = 0; d < dim; d++) count_[d] = (int) per_axis[d];
  head_.assign((std::size_t) count_[0] * count_[1] * count_[2], -1);
  next_.assign(n, -1);
  // inserted from the last point, so that a cell lists its points in increasing order
  for (int i = n - 1; i >= 0; i--) {
    int c[3];
    cell_of(x + 3 * (std::size_t) i, c);
    int &h = head_[index(c[0], c[1], c[2])];
    next_[i] = h;
    h = i;
  }
}

void CellGrid::cell_of(const double *p, int c[3]) const
{
  for (int d = 0; d < 3; d++) {
    c[d] = 0;
    if (d >= dim_) continue;
    const double s = std::floor((p[d] - lo_[d]) / size_);
    c[d] = !(s >= 0.0) ? 0 : s >= count_[d] ? count_[d] - 1 : (int) s;
  }
}

}    // namespace gpd
