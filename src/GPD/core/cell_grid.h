// A uniform grid of cells over a set of points, to find every point within a cutoff of a
// given one by visiting only the cells around it (the bonds' creation, doc/decisions.rst
// "Bond creation"). It holds two int arrays (a head per cell, a successor per point) for as
// long as it lives, not a list of every point's neighbours: the bonds of a million particles
// are made without the 0.5 kB per particle a full neighbour list at 2h would take.
#ifndef GPD_CORE_CELL_GRID_H
#define GPD_CORE_CELL_GRID_H

#include <cstddef>
#include <vector>

namespace gpd {

class CellGrid {
 public:
  // Bins the n points x (3 doubles per point; in 2D the third is ignored) into cells of at
  // least cutoff / 2 per side (larger when the points are so sparse that the cells would
  // outnumber max(8 n, 4096)), so that every point closer than cutoff to a point lies in its
  // cell or within reach() cells of it along each axis.
  void build(const double *x, int n, int dim, double cutoff);

  int reach() const { return reach_; }
  std::size_t cells() const { return head_.size(); }

  // Calls visit(j) for every point j of the cells within reach() cells of the cell of p
  // (p itself included if it is one of the points): a superset of the points closer than
  // the cutoff to p, each visited once.
  template <class Visit> void for_each_near(const double *p, Visit visit) const
  {
    int c[3];
    cell_of(p, c);
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = c[d] - reach_ < 0 ? 0 : c[d] - reach_;
      hi[d] = c[d] + reach_ >= count_[d] ? count_[d] - 1 : c[d] + reach_;
    }
    for (int a = lo[2]; a <= hi[2]; a++)
      for (int b = lo[1]; b <= hi[1]; b++)
        for (int e = lo[0]; e <= hi[0]; e++)
          for (int j = head_[index(e, b, a)]; j >= 0; j = next_[j]) visit(j);
  }

 private:
  int dim_ = 3;
  int reach_ = 1;
  int count_[3] = {1, 1, 1};
  double lo_[3] = {0.0, 0.0, 0.0};
  double size_ = 1.0;
  std::vector<int> head_, next_;

  std::size_t index(int e, int b, int a) const
  {
    return ((std::size_t) a * count_[1] + b) * count_[0] + e;
  }
  void cell_of(const double *p, int c[3]) const;
};

}    // namespace gpd

#endif
