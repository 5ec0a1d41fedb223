// Smoothing kernels with support radius 2h (doc/theory.rst, eqs. 1-3).
#ifndef GPD_CORE_KERNEL_H
#define GPD_CORE_KERNEL_H

#include "types.h"

#include <string>

namespace gpd {

enum class KernelType { CubicSpline, WendlandC2 };

// Parses "cubic" or "wendland"; returns false for anything else.
bool parse_kernel_type(const std::string &word, KernelType &type);
const char *kernel_name(KernelType type);

class Kernel {
 public:
  // dim is 1, 2 or 3; h > 0 is the smoothing length (support radius 2h).
  Kernel(KernelType type, int dim, double h);

  KernelType type() const { return type_; }
  int dim() const { return dim_; }
  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  double value(double r) const;         // W(r, h)
  double derivative(double r) const;    // dW/dr

  // Gradient of W with respect to the vector X (= X_j - X_i): W'(r) X / r; zero at r = 0
  // (the same rounding as the bond gradients of corrected_sph.h, kernel_gradient_weighted).
  template <int D> Vec<D> gradient(const Vec<D> &X) const
  {
    const double r = X.norm();
    if (r <= 0.0) return Vec<D>::Zero();
    const double dWdr = derivative(r);
    Vec<D> g;
    for (int d = 0; d < D; d++) g[d] = dWdr * X[d] / r;
    return g;
  }

 private:
  KernelType type_;
  int dim_;
  double h_;
  double norm_;    // sigma_d / h^d
};

}    // namespace gpd

#endif
