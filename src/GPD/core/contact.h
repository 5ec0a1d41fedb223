// Contact with static/kinetic Coulomb friction from the balance of two forces for an ideal
// plastic contact (doc/theory.rst §4). For a pair i-j with reduced mass m = m_i m_j/(m_i+m_j),
// unit normal n from i to j, and the relative velocity w = v_j - v_i predicted for the next
// position update with all other forces (velocity Verlet: v^{n+1/2} + dt f / m), the force
// on j (minus it on i) is
//   normal:  F_n = m / dt max(0, beta overlap / dt - w.n): the normal velocity brought to
//            zero, or to the separation that removes beta of an overlap; never tensile (eq. 25)
//   stick:   F_t = -m w_t / dt,  w_t = w - (w.n) n                                   (eq. 26)
//   slip when |F_t| > mu_s |F_n|:  F_t = -mu(|w_t|) |F_n| w_t / |w_t|                (eq. 27)
// with mu(v) = mu_k + (mu_s - mu_k) exp(-v / v_c) for velocity weakening (v_c > 0), mu_k
// otherwise. The forces are what stops the relative motion within one step, so the
// normal approach and the sticking slide are removed exactly, whatever the stiffness.
#ifndef GPD_CORE_CONTACT_H
#define GPD_CORE_CONTACT_H

#include "types.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gpd {

struct FrictionLaw {
  double mu_s = 0.0;          // static coefficient (>= mu_k)
  double mu_k = 0.0;          // kinetic coefficient (>= 0)
  double v_weakening = 0.0;   // v_c of the velocity-weakening law; 0: plain mu_k when slipping
  double overlap_rate = 0.0;  // beta: fraction of an existing overlap removed per step

  double kinetic(double slip_speed) const
  {
    if (v_weakening <= 0.0) return mu_k;
    return mu_k + (mu_s - mu_k) * std::exp(-slip_speed / v_weakening);
  }
};

enum class ContactMode { Open, Stick, Slip };

template <int D> struct ContactForce {
  Vec<D> on_j = Vec<D>::Zero();    // force on j; -on_j acts on i
  double normal = 0.0;             // |F_n| (compressive)
  double tangential = 0.0;         // |F_t|
  ContactMode mode = ContactMode::Open;
};

// Fraction of the contact distance up to which an overlap is removed at the full rate beta;
// beyond it the recovery speed is at most the pair's speed (eq. 25a).
constexpr double kFreeOverlap = 0.01;

// The normal velocity a pair is brought to: zero, or the separation that removes the fraction
// beta of an overlap in one step. A pair already separating at least that fast feels nothing:
// the overlap term sets a velocity, it does not add one at every step (which released the
// energy of an overlap like a spring; eq. 25). An overlap larger than a small fraction of the
// contact distance (reach) has appeared at once (a surface normal that turned, a particle
// slipped between two, a pair still compressed when its bond broke): its recovery is no faster
// than the pair moves (speed), so it cannot throw the pair apart (eq. 25a; reach infinite: no
// bound).
inline double recovery_target(const FrictionLaw &law, double dt, double overlap, double reach, double speed)
{
  if (!(overlap > 0.0)) return 0.0;
  const double free = std::min(overlap, kFreeOverlap * reach);
  return std::min(law.overlap_rate * overlap / dt, std::max(speed, law.overlap_rate * free / dt));
}

// n: unit normal from i to j; w: predicted relative velocity v_j - v_i; overlap >= 0 is how
// far the pair is inside its contact distance (0 for a pair just touching); reach: the
// contact distance (for the bound of eq. 25a; infinite: no bound); fn_cap: the largest normal
// force (eq. 30d for a face pair; infinite: none).
template <int D>
inline ContactForce<D> ideal_plastic_contact(const FrictionLaw &law, double m_red, double dt, const Vec<D> &n,
                                             const Vec<D> &w, double overlap,
                                             double reach = std::numeric_limits<double>::infinity(),
                                             double fn_cap = std::numeric_limits<double>::infinity())
{
  ContactForce<D> c;
  const double wn = w.dot(n);
  const double target = recovery_target(law, dt, overlap, reach, w.norm());
  // compressive normal force
  const double fn = wn < target ? std::min(m_red * (target - wn) / dt, fn_cap) : 0.0;
  if (!(fn > 0.0)) return c;    // separating and not overlapping: no force, no friction
  c.normal = fn;
  c.on_j = fn * n;    // pushes j away from i along n

  const Vec<D> wt = w - wn * n;
  const double wt_norm = wt.norm();
  if (wt_norm == 0.0) {
    c.mode = ContactMode::Stick;
    return c;
  }
  const Vec<D> stick = (-m_red / dt) * wt;
  const double stick_norm = m_red * wt_norm / dt;
  if (stick_norm <= law.mu_s * fn) {
    c.on_j += stick;
    c.tangential = stick_norm;
    c.mode = ContactMode::Stick;
  } else {
    const double ft = law.kinetic(wt_norm) * fn;
    c.on_j += (-ft / wt_norm) * wt;
    c.tangential = ft;
    c.mode = ContactMode::Slip;
  }
  return c;
}

// A pair stays in contact up to this factor beyond its contact distance: the overlap term
// pushes touching pairs out to the contact distance exactly, and without the band they
// would flicker in and out of contact and creep (decisions.rst).
constexpr double kTouch = 1.0 + 1.0e-3;

// Crack faces and flaw pairs (theory §4.1): a broken bond is in contact while it is shorter
// than in the reference state (within the touch band); r2 and r0sq are the squared current
// and reference lengths.
inline bool crack_faces_touch(double r2, double r0sq)
{
  return r2 < kTouch * kTouch * r0sq && r2 > 0.0;
}

// Two particles of one body that never had a bond (fragments, debris; theory §4.5) touch at
// their mean spacing, each particle's spacing the D-th root of its measure (area in 2D, volume
// in 3D): dx on a lattice.
template <int D> inline double fragment_contact_distance(double measure_i, double measure_j)
{
  const double si = D == 2 ? std::sqrt(measure_i) : std::cbrt(measure_i);
  const double sj = D == 2 ? std::sqrt(measure_j) : std::cbrt(measure_j);
  return 0.5 * (si + sj);
}

// Crack and flaw faces as an interface (theory §4.4). A broken bond i-j stands for the patch
// of crack face between its particles; the face has a unit normal N in the reference
// configuration (a flaw's plane, or the failure plane found when the bond broke), carried to
// the current configuration with the mean deformation gradient of the two sides (Nanson),
//   n = Fbar^-T N / |Fbar^-T N|,  oriented from i to j (N.X_ij > 0),                (eq. 30a)
// and the relative motion of the two sides is the jump, the part of the bond vector that the
// deformation of the sides does not explain, and its rate predicted for the end of the step,
//   e = x_ij - Fbar X_ij,   e_dot = w_ij - Fbar_dot X_ij,                          (eq. 30b)
// split along n: the normal gap e.n (negative when the faces interpenetrate) and the slip.
// Normal contact and Coulomb friction act on e_dot through eqs. 25-27, so a face transmits no
// shear without friction and slides at tau = mu sigma_n whatever its angle to the lattice.
// Fbar = (F_i + F_j) / 2 over the sides that carry a deformation gradient.
template <int D> struct FaceGeometry {
  Vec<D> n = Vec<D>::Zero();      // current unit normal from i to j
  double gap = 0.0;               // normal jump e.n
  double slip = 0.0;              // |e - (e.n) n|
  Vec<D> rate = Vec<D>::Zero();   // predicted jump rate
};

// Fbar of eq. 30a-b: the mean over the sides that are not free fragments (a fragment has no
// deformation gradient); false when neither side has one.
template <int D>
inline bool mean_deformation_gradient(const Mat<D> &Fi, bool fragment_i, const Mat<D> &Fj, bool fragment_j, Mat<D> &Fbar)
{
  if (fragment_i && fragment_j) return false;
  Fbar = fragment_i ? Fj : fragment_j ? Fi : Mat<D>(0.5 * (Fi + Fj));
  return true;
}

// The reference normal N of a face whose current normal is n (the inverse of eq. 30a).
template <int D> inline Vec<D> face_reference_normal(const Mat<D> &Fbar, const Vec<D> &n)
{
  const Vec<D> N = Fbar.transpose() * n;
  return N / N.norm();
}

template <int D>
inline FaceGeometry<D> face_geometry(const Mat<D> &Fbar, const Mat<D> &Fbar_dot, const Vec<D> &N, const Vec<D> &X,
                                     const Vec<D> &x, const Vec<D> &w)
{
  FaceGeometry<D> g;
  Vec<D> n = Fbar.inverse().transpose() * N;
  if (N.dot(X) < 0.0) n = -n;
  g.n = n / n.norm();
  const Vec<D> e = x - Fbar * X;
  g.gap = e.dot(g.n);
  g.slip = (e - g.gap * g.n).norm();
  g.rate = w - Fbar_dot * X;
  return g;
}

// How strongly the jump of a face pair responds to a pair force (on j, minus it on i): the
// force moves the two particles and with them the deformation gradients of their sides,
// dF_i = -dv_i (x) s_i with the surface vector s_i = L_i sum_k g_ik of the particle's support,
// so the jump rate changes by dt F (c_i / m_i + c_j / m_j) with
//   c_i = 1 - w_i s_i.X_ij,   c_j = 1 + w_j s_j.X_ij                                (eq. 30c)
// (w: the weight of the side in Fbar, 1/2, 1 or 0 for a fragment). The balance of two forces
// then uses the mass m = 1 / (c_i / m_i + c_j / m_j): with the plain reduced mass the contact
// over-corrects the approach of two surface particles by 40-80 % and ratchets the faces open.
// A particle of prescribed motion (infinite mass) drops out; c is kept >= 1/4.
inline double face_contact_mass(double m_i, double m_j, double c_i, double c_j, bool prescribed_i, bool prescribed_j,
                                double contacts_i, double contacts_j)
{
  c_i = std::max(c_i, 0.25);
  c_j = std::max(c_j, 0.25);
  const double inv = (prescribed_i ? 0.0 : c_i / m_i) + (prescribed_j ? 0.0 : c_j / m_j);
  const double share = prescribed_i ? contacts_j : prescribed_j ? contacts_i : std::max(contacts_i, contacts_j);
  return (1.0 / inv) / std::max(share, 1.0);
}

// The largest normal force of a face pair (eq. 30d): the one that sends its two particles
// apart along n no faster than they approach (restitution 1 on their own normal velocity
// w_pair.n) or than the face's recovery target, with the pair's shared mass m_pair
// (shared_contact_mass). The face force acts on the jump rate (eq. 30b), which the deformation
// of the sides is part of: where the sides expand along n faster than the particles separate,
// the jump closes while the particles move apart, and a force on the two particles alone that
// stopped it pushed them apart and did positive work (+17 J within 10 steps of a 268 J disc
// impact). With the cap the normal force does no work on the particles' relative normal
// motion beyond the recovery; a loaded face, whose particles approach as its jump closes,
// keeps its force. Zero when the particles separate at least at the target speed.
template <int D>
inline double face_normal_cap(const FrictionLaw &law, double m_pair, double dt, const Vec<D> &n, const Vec<D> &jump_rate,
                              const Vec<D> &w_pair, double overlap, double reach)
{
  const double target = recovery_target(law, dt, overlap, reach, jump_rate.norm());
  const double wn = w_pair.dot(n);
  return std::max(0.0, m_pair * (std::max(-wn, target) - wn) / dt);
}

// A face pair is in contact while its gap is closed (within the touch band of its reference
// length r0) and its slip has not carried the two particles past each other (slip < r0).
template <int D> inline bool face_in_contact(const FaceGeometry<D> &g, double r0)
{
  return g.gap < (kTouch - 1.0) * r0 && g.slip < r0 && std::isfinite(g.gap);
}

// Mass of a contact pair for eqs. 25-27: the reduced mass m_i m_j / (m_i + m_j), or the mass of
// the free particle when the other moves as prescribed (infinite mass), divided by the larger
// contact count of the two (the prescribed one's count does not matter), so that a particle
// pressed into many contacts is not over-corrected (theory §4.1).
inline double shared_contact_mass(double m_i, double m_j, bool prescribed_i, bool prescribed_j, double contacts_i,
                                  double contacts_j)
{
  const double share = prescribed_i ? contacts_j : prescribed_j ? contacts_i : std::max(contacts_i, contacts_j);
  const double m_pair = prescribed_i ? m_j : prescribed_j ? m_i : m_i * m_j / (m_i + m_j);
  return m_pair / std::max(share, 1.0);
}

// Frictional work of a contact over a step (theory eq. 27a): the work its tangential force
// ft (on j; -ft on i) does on the relative motion that actually follows, w1 = v_j - v_i at the
// step's time, v^{n+1} = (v^{n+1/2} + v^{n+3/2}) / 2 with every force of the step, contacts
// included. (Velocity Verlet's half-step kinetic energy changes by exactly f^{n+1}.v^{n+1} dt.)
// Not the slide that the pair's own balance of two forces predicts: that assumes the pair
// alone changes the relative velocity, with its shared mass, while each particle takes the
// sum of all its contacts, and it undercounted the work of a sliding face in proportion to
// mu / v (0.8 % at mu 0.5 and 1 m/s, bench/direct_shear), and the energy of a pair brought to a
// stop. A sticking pair does no work once it has stopped.
template <int D> inline Vec<D> tangential_force(const ContactForce<D> &c, const Vec<D> &n)
{
  return c.on_j - c.normal * n;
}

template <int D> inline double frictional_work(const Vec<D> &ft, const Vec<D> &w1, double dt)
{
  return -ft.dot(w1) * dt;
}

// Geometry of a contact between two bodies (theory §4, eqs. 28a-28c). The line of centres of
// two particles tilts as one slides over the other, which makes a flat lattice surface bumpy
// (the slide climbs over each particle below it), and the load that the stiff bodies share
// among their contacts then depends on nanometres of that relief. A body pair therefore takes
// its normal from the surfaces. Each particle has an outward unit normal a and a sharpness
// c = |s| / sum |x_i - x_k| (s below; about 0.57 on a flat face of a square lattice with
// h = 1.5 dx, 0.87 at a corner); a = 0 where none is defined (a lone particle, the inside of a
// body, a row of particles):
//   n = (a_i - a_j) / |a_i - a_j|   if a_i.a_j < -cos 5 deg (two parallel faces),
//   n = the one of a_i, -a_j and (a_i - a_j) / |a_i - a_j| with the largest gap, where the two
//                                   are about as sharp (|c_i - c_j| < 0.05): the mirror-image
//                                   tilted normals next to the corners of two bodies stacked
//                                   edge to edge (a specimen on a platen of its width) give the
//                                   plane between them,
//   n = a_i  or  n = -a_j           else, the normal of the flatter one (smaller c): a corner
//                                   on a face touches along the face's normal         (eq. 28a)
// with the normal gap g = (x_j - x_i).n and the lateral offset t = |r - g n| (eq. 28b); the pair
// touches when g < d and t < 0.75 d (eq. 28c). Where neither gives a normal, the two normals do
// not face each other (a_i.a_j > -cos 80 deg: corner on corner, where the normal of one corner
// would measure a false overlap of 0.29 d across the other), or the normal does not face the
// partner, the line of centres is the normal and g = |r|. Limitation: a plate of two rows stacked
// edge to edge on a thicker body is no mirror image of it (next to the corners sharpness 0.562
// and 45 deg against 0.69 and 27 deg); those pairs keep the flatter one's normal.
template <int D> struct BodyContactGeometry {
  Vec<D> n = Vec<D>::Zero();    // unit normal from i to j
  double gap = 0.0;             // normal gap between the particle centres
  double lateral = 0.0;         // offset across the normal
  bool from_surfaces = false;   // false: the line of centres
};

constexpr double kLateralReach = 0.75;         // in contact distances: a particle straddling two
                                               // particles of the other surface touches both
constexpr double kParallelFaces = 0.99619470;  // cos 5 deg
constexpr double kFacingSurfaces = 0.17364818; // cos 80 deg: two outward normals less than 100 deg
                                               // apart do not face each other: corner on corner
                                               // (70-90 deg; a corner on a face: 117 deg at a plate
                                               // of two rows, 125 deg at a cube's vertex, 135 deg)
constexpr double kAsSharp = 0.05;              // sharpness difference below which neither side
                                               // is the flatter (a face 0.57, next to a corner
                                               // 0.69, a corner 0.87 on a square lattice)

template <int D> struct SurfacePoint {
  Vec<D> a = Vec<D>::Zero();    // outward unit normal, zero if none
  double sharpness = 0.0;       // c above; meaningful where a != 0
  bool defined() const { return a.squaredNorm() > 0.25; }
};

template <int D>
inline BodyContactGeometry<D> body_contact_geometry(const SurfacePoint<D> &p_i, const SurfacePoint<D> &p_j,
                                                    const Vec<D> &r)
{
  BodyContactGeometry<D> g;
  const double dist = r.norm();
  const bool has_i = p_i.defined(), has_j = p_j.defined();
  Vec<D> n = Vec<D>::Zero();
  bool surfaces = true;
  if (has_i && has_j && p_i.a.dot(p_j.a) > -kFacingSurfaces)
    surfaces = false;    // corner on corner (two stacked bodies' corners): no face between them
  else if (has_i && has_j && p_i.a.dot(p_j.a) < -kParallelFaces)
    n = (p_i.a - p_j.a).normalized();
  else if (has_i && has_j && std::abs(p_i.sharpness - p_j.sharpness) < kAsSharp) {
    // neither is the flatter: of a_i, -a_j and their mean the one that sees the pair farthest
    // apart (the mean for the mirror images of two bodies stacked edge to edge)
    n = (p_i.a - p_j.a).normalized();
    if (r.dot(p_i.a) > r.dot(n)) n = p_i.a;
    if (-r.dot(p_j.a) > r.dot(n)) n = -p_j.a;
  } else if (has_i && (!has_j || p_i.sharpness < p_j.sharpness))
    n = p_i.a;
  else if (has_j)
    n = -p_j.a;
  else
    surfaces = false;
  if (surfaces) {
    const double gap = r.dot(n);
    if (gap > 0.5 * dist) {    // the normal faces the partner
      g.n = n;
      g.gap = gap;
      g.lateral = (r - gap * n).norm();
      g.from_surfaces = true;
      return g;
    }
  }
  g.n = r / dist;
  g.gap = dist;
  return g;
}

// Outward unit normal of a particle from the directions to its bonded neighbours in the
// current configuration: s = sum_k (x_i - x_k) vanishes inside a body and points out of it at
// a surface. No normal where |s| < 0.1 sum_k |x_i - x_k| (no surface, or a row of particles).
template <int D> class SurfaceNormal {
 public:
  void add(const Vec<D> &x_i_minus_x_k)
  {
    s_ += x_i_minus_x_k;
    total_ += x_i_minus_x_k.norm();
  }
  SurfacePoint<D> point() const
  {
    SurfacePoint<D> p;
    const double len = s_.norm();
    if (!(total_ > 0.0) || len < 0.1 * total_) return p;
    p.a = s_ / len;
    p.sharpness = len / total_;
    return p;
  }

 private:
  Vec<D> s_ = Vec<D>::Zero();
  double total_ = 0.0;
};

}    // namespace gpd

#endif
