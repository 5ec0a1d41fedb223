// A value per pair of atom types (1..ntypes), symmetric, set over LAMMPS-style type ranges.
#ifndef GPD_CORE_TYPE_PAIR_TABLE_H
#define GPD_CORE_TYPE_PAIR_TABLE_H

#include <cstddef>
#include <vector>

namespace gpd {

template <class T> class TypePairTable {
 public:
  TypePairTable() = default;
  TypePairTable(int ntypes, const T &value) : n_(ntypes + 1), v_((std::size_t) n_ * n_, value) {}
  int ntypes() const { return n_ - 1; }
  bool empty() const { return v_.empty(); }
  const T &operator()(int a, int b) const { return v_[(std::size_t) a * n_ + b]; }
  T &operator()(int a, int b) { return v_[(std::size_t) a * n_ + b]; }
  // sets (a, b) and (b, a) for a in [alo, ahi], b in [blo, bhi]
  void set(int alo, int ahi, int blo, int bhi, const T &value)
  {
    for (int a = alo; a <= ahi; a++)
      for (int b = blo; b <= bhi; b++) (*this)(a, b) = (*this)(b, a) = value;
  }
  void fill(const T &value) { v_.assign(v_.size(), value); }

 private:
  int n_ = 0;
  std::vector<T> v_;
};

}    // namespace gpd

#endif
