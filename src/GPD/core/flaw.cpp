#include "flaw.h"

#include "types.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace gpd {

namespace {

double cross2(double ax, double ay, double bx, double by)
{
  return ax * by - ay * bx;
}

}    // namespace

Flaw flaw_segment(double x1, double y1, double x2, double y2)
{
  Flaw f;
  f.dim = 2;
  f.p[0] = x1;
  f.p[1] = y1;
  f.u[0] = x2 - x1;
  f.u[1] = y2 - y1;
  return f;
}

Flaw flaw_parallelogram(const double c[3], const double u[3], const double v[3])
{
  Flaw f;
  f.dim = 3;
  for (int d = 0; d < 3; d++) {
    f.p[d] = c[d];
    f.u[d] = u[d];
    f.v[d] = v[d];
  }
  return f;
}

std::string validate_flaw(const Flaw &f)
{
  if (f.dim == 2) {
    if (f.u[0] == 0.0 && f.u[1] == 0.0) {
      std::ostringstream out;
      out << "flaw from (" << f.p[0] << "," << f.p[1] << ") to (" << f.p[0] + f.u[0] << "," << f.p[1] + f.u[1]
          << ") has zero length";
      return out.str();
    }
    return "";
  }
  const double cx = f.u[1] * f.v[2] - f.u[2] * f.v[1];
  const double cy = f.u[2] * f.v[0] - f.u[0] * f.v[2];
  const double cz = f.u[0] * f.v[1] - f.u[1] * f.v[0];
  if (cx == 0.0 && cy == 0.0 && cz == 0.0)
    return "flaw rectangle has zero area (its edge vectors are parallel or zero)";
  return "";
}

bool segment_crosses_segment_2d(const double P[2], const double Q[2], const double A[2], const double B[2])
{
  const double rx = Q[0] - P[0], ry = Q[1] - P[1];
  const double sx = B[0] - A[0], sy = B[1] - A[1];
  const double denom = cross2(rx, ry, sx, sy);
  const double qpx = A[0] - P[0], qpy = A[1] - P[1];
  if (denom == 0.0) return false;    // parallel (a bond lying along a flaw does not cross it)
  const double t = cross2(qpx, qpy, sx, sy) / denom;    // along P->Q
  const double u = cross2(qpx, qpy, rx, ry) / denom;    // along A->B
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

bool segment_crosses_rectangle_3d(const double P[3], const double Q[3], const double C[3], const double U[3],
                                  const double V[3])
{
  const Vec3 p(P[0], P[1], P[2]), q(Q[0], Q[1], Q[2]), c(C[0], C[1], C[2]);
  const Vec3 u(U[0], U[1], U[2]), v(V[0], V[1], V[2]);
  const Vec3 n = u.cross(v);
  const double dp = n.dot(p - c), dq = n.dot(q - c);
  if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) || dp == dq) return false;
  const double t = dp / (dp - dq);
  const Vec3 x = p + t * (q - p) - c;
  // coordinates of x in the (u, v) basis of the plane
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v);
  const double xu = x.dot(u), xv = x.dot(v);
  const double det = uu * vv - uv * uv;
  const double s = (xu * vv - xv * uv) / det, w = (xv * uu - xu * uv) / det;
  return s >= 0.0 && s <= 1.0 && w >= 0.0 && w <= 1.0;
}

bool segment_crosses_flaw(const Flaw &f, const double P[3], const double Q[3], double on_flaw)
{
  double Nn[3];
  flaw_normal(f, Nn);
  const Vec3 N(Nn[0], Nn[1], Nn[2]), p(f.p[0], f.p[1], f.p[2]);
  const Vec3 a(P[0], P[1], P[2]), b(Q[0], Q[1], Q[2]);
  // signed distances to the flaw's line or plane; an end on it goes to the side of N
  auto side = [&](double d) { return std::fabs(d) <= on_flaw ? std::max(on_flaw, 1e-300) : d; };
  const double dP = side(N.dot(a - p)), dQ = side(N.dot(b - p));
  if (!(dP * dQ < 0.0)) return false;
  const Vec3 x = a + (dP / (dP - dQ)) * (b - a) - p;    // crossing point relative to the flaw
  const Vec3 u(f.u[0], f.u[1], f.u[2]);
  if (f.dim == 2) {
    const double s = x.dot(u) / u.dot(u);
    return s >= 0.0 && s <= 1.0;
  }
  const Vec3 v(f.v[0], f.v[1], f.v[2]);
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v);
  const double xu = x.dot(u), xv = x.dot(v);
  const double det = uu * vv - uv * uv;
  const double s = (xu * vv - xv * uv) / det, w = (xv * uu - xu * uv) / det;
  return s >= 0.0 && s <= 1.0 && w >= 0.0 && w <= 1.0;
}

double flaw_position_uncertainty(const Flaw &f)
{
  double m = 0.0;
  for (int d = 0; d < 3; d++)
    m = std::max({m, std::fabs(f.p[d]), std::fabs(f.p[d] + f.u[d]), std::fabs(f.p[d] + f.v[d]),
                  std::fabs(f.p[d] + f.u[d] + f.v[d])});
  return 8.0 * std::numeric_limits<double>::epsilon() * m;
}

void flaw_normal(const Flaw &f, double N[3])
{
  Vec3 n;
  if (f.dim == 2)
    n = Vec3(-f.u[1], f.u[0], 0.0);
  else
    n = Vec3(f.u[0], f.u[1], f.u[2]).cross(Vec3(f.v[0], f.v[1], f.v[2]));
  n /= n.norm();
  for (int d = 0; d < 3; d++) N[d] = n[d];
}

int first_crossed_flaw(const std::vector<Flaw> &flaws, const double P[3], const double Q[3], double on_flaw)
{
  for (size_t k = 0; k < flaws.size(); k++)
    if (segment_crosses_flaw(flaws[k], P, Q, on_flaw)) return (int) k;
  return -1;
}

void bond_reference_segment(bool i_is_lower, const double x0_i[3], const double x0_j[3], const double X_ij[3],
                            double P[3], double Q[3])
{
  for (int d = 0; d < 3; d++) {
    P[d] = i_is_lower ? x0_i[d] : x0_j[d];
    Q[d] = P[d] + (i_is_lower ? X_ij[d] : -X_ij[d]);
  }
}

}    // namespace gpd
