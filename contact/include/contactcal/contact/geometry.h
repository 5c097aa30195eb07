// Contact geometry of two spheres, or of a sphere and a plane (chapter, "Notation").
//
// Conventions used everywhere in contactcal:
//  - `normal` is the unit vector from the counterpart j towards particle i
//    (n = (r_i - r_j) / |r_i - r_j|, or the wall's outward normal);
//  - `overlap` delta > 0 in contact, < 0 for a gap;
//  - the contact point c = r_i - (r_i - delta/2) n (the chapter's corrected radius r_i - delta/2)
//    is r_i + to_contact_i(): `to_contact_i()` = c - r_i = -lever_i n, the lever arm of a force
//    acting on i at c (the chapter's branch vector is its negative), and `to_contact_j()` =
//    c - r_j = lever_j n. The laws need only the levers, so c itself is not formed.
#pragma once

#include <cmath>

#include "contactcal/contact/scalar.h"

namespace contactcal {

template <class T>
struct ContactGeometry {
  T overlap{};
  Vec3<T> normal = Vec3<T>::UnitZ().template cast<T>();
  // The lever arms lie along the normal, so their lengths say all: c - r_i = -lever_i n with
  // lever_i = r_i - delta/2, c - r_j = lever_j n with lever_j = r_j - delta/2 (0 for a wall). One
  // cross product with n then serves both bodies in the kinematics and the torques.
  T lever_i{};
  T lever_j{};
  // Reduced radius R* = r_i r_j / (r_i + r_j); for a wall R* = r_i (reading notes).
  T reduced_radius{};
  // Harmonic-mean radius r_bar = 2 r_i r_j / (r_i + r_j) = 2 R*; for a wall r_bar = 2 r_i.
  T harmonic_mean_radius{};
  // Effective mass m_ij = m_i m_j / (m_i + m_j) (chapter, printed m_i m_i); for a wall m_i.
  T effective_mass{};

  Vec3<T> to_contact_i() const { return -lever_i * normal; }
  Vec3<T> to_contact_j() const { return lever_j * normal; }

  // Hertz contact radius a = sqrt(R* delta) (chapter "Normal Contact Force"), 0 out of contact.
  T contact_radius() const { return root_of_overlap_times(reduced_radius); }
  // Sinter neck radius x = sqrt(2) a = sqrt(r_bar delta) (reading notes), 0 out of contact.
  T neck_radius() const { return root_of_overlap_times(harmonic_mean_radius); }

 private:
  // sqrt(length delta) in contact, 0 out of it.
  CONTACTCAL_INLINE T root_of_overlap_times(const T& length) const {
    using std::sqrt;
    const auto touching = overlap > 0.0;
    if (!any_lane(touching)) return T(0.0);
    return choose(touching, T(sqrt(length * overlap)), T(0.0));
  }
};

// Two spheres i and j (centres, radii, masses).
template <class T>
CONTACTCAL_INLINE ContactGeometry<T> sphere_sphere_geometry(const Vec3<T>& centre_i, T radius_i, T mass_i,
                                          const Vec3<T>& centre_j, T radius_j, T mass_j) {
  ContactGeometry<T> g;
  const Vec3<T> separation = centre_i - centre_j;
  const T distance = safe_norm(separation);
  // Chapter "Notation": delta = r_i + r_j - |r_i - r_j|, n = (r_i - r_j) / |r_i - r_j|.
  g.overlap = radius_i + radius_j - distance;
  const auto apart = distance > 0.0;
  if (any_lane(apart)) g.normal = choose(apart, Vec3<T>(separation / distance), g.normal);
  const T corrected_radius_i = radius_i - 0.5 * g.overlap;
  g.lever_i = corrected_radius_i;
  g.lever_j = radius_j - 0.5 * g.overlap;
  // R* = r_i r_j / (r_i + r_j) and m_ij = m_i m_j / (m_i + m_j), sharing one division.
  const T radius_sum = radius_i + radius_j, mass_sum = mass_i + mass_j;
  const T inverse = 1.0 / (radius_sum * mass_sum);
  g.reduced_radius = radius_i * radius_j * mass_sum * inverse;
  g.harmonic_mean_radius = 2.0 * g.reduced_radius;
  g.effective_mass = mass_i * mass_j * radius_sum * inverse;
  return g;
}

// A sphere i and a plane through `wall_point` with outward unit normal `wall_normal`; the sphere is
// on the outward side. The plane is rigid and of infinite mass; `lever_j` is left zero.
template <class T>
CONTACTCAL_INLINE ContactGeometry<T> sphere_wall_geometry(const Vec3<T>& centre_i, T radius_i, T mass_i,
                                        const Vec3<T>& wall_point, const Vec3<T>& wall_normal) {
  ContactGeometry<T> g;
  // Reading notes (chapter's sign fixed): delta = r_i - (r_i - r_w) . n_w.
  g.overlap = radius_i - dot_of(Vec3<T>(centre_i - wall_point), wall_normal);
  g.normal = wall_normal;
  const T corrected_radius_i = radius_i - 0.5 * g.overlap;
  g.lever_i = corrected_radius_i;
  g.reduced_radius = radius_i;
  g.harmonic_mean_radius = 2.0 * radius_i;
  g.effective_mass = mass_i;
  return g;
}

}  // namespace contactcal
