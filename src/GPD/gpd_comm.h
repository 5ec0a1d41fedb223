/* -*- c++ -*- ----------------------------------------------------------
   GPD for LAMMPS: General Particle Dynamics for rock fracture (GPL-2.0).
   Per-atom fields sent together in one forward communication.
------------------------------------------------------------------------- */

#ifndef LMP_GPD_COMM_H
#define LMP_GPD_COMM_H

#include <cstddef>
#include <vector>

namespace LAMMPS_NS {

// The classes of the package that communicate several per-atom arrays list them here before
// calling comm->forward_comm(this, fields.width()); their pack/unpack_forward_comm delegate
// to pack/unpack. Each field is `width` values at the start of rows of `stride` values (a
// LAMMPS per-atom array: row i at data + i * stride), doubles or ints.
class GPDCommFields {
 public:
  void clear() { fields_.clear(); }
  void add(double *data, int stride, int width) { fields_.push_back({data, nullptr, stride, width}); }
  void add(int *data, int stride, int width) { fields_.push_back({nullptr, data, stride, width}); }
  int width() const
  {
    int w = 0;
    for (const Field &f : fields_) w += f.width;
    return w;
  }
  int pack(int n, const int *list, double *buf) const
  {
    int m = 0;
    for (int ii = 0; ii < n; ii++) {
      const std::size_t i = list[ii];
      for (const Field &f : fields_)
        for (int c = 0; c < f.width; c++) buf[m++] = f.d ? f.d[i * f.stride + c] : (double) f.n[i * f.stride + c];
    }
    return m;
  }
  void unpack(int n, int first, const double *buf) const
  {
    int m = 0;
    for (int i = first; i < first + n; i++)
      for (const Field &f : fields_)
        for (int c = 0; c < f.width; c++) {
          if (f.d)
            f.d[(std::size_t) i * f.stride + c] = buf[m++];
          else
            f.n[(std::size_t) i * f.stride + c] = (int) buf[m++];
        }
  }

 private:
  struct Field {
    double *d;
    int *n;
    int stride, width;
  };
  std::vector<Field> fields_;
};

}    // namespace LAMMPS_NS

#endif
