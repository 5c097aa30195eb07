// Objective decomposition of the relative motion at a contact (chapter Eq. 2-5, Luding 2008).
#pragma once

#include "contactcal/contact/geometry.h"

namespace contactcal {

template <class T>
struct ContactKinematics {
  // v^n = v . n (Eq. 2): positive when the surfaces separate, so d(delta)/dt = -v^n. The chapter
  // prints d(delta)/dt = v^n (Eq. 4), which contradicts its own dashpot sign in Eq. 6.
  T normal_velocity{};
  // v^to = R* (omega_ij . n) n (Eq. 3c) lies along n: its signed length R* (omega_ij . n). Not
  // stored next to the rolling velocity's z: GCC 12's SLP paired the two stores, a difference of
  // products beside a sum of products, into a fused vfmaddsub despite -ffp-contract=off
  // (Build.PackedObjectsHoldNoFusedMultiplyAdd).
  T torsion_rate{};
  Vec3<T> sliding_velocity = Vec3<T>::Zero();  // v^l = v - v^n n (Eq. 3a)
  Vec3<T> rolling_velocity = Vec3<T>::Zero();  // v^ro = R* (omega_ij x n) (Eq. 3b)
  Vec3<T> torsion_velocity(const Vec3<T>& normal) const { return torsion_rate * normal; }
};

// Velocities and angular velocities of i and of the counterpart j (a wall: its translation velocity
// and zero spin). The surface velocity at the contact is v_k + omega_k x (c - r_k).
// WithRollingAndTorsion = false leaves v^ro and v^to zero, for a law without those slots.
template <class T, bool WithRollingAndTorsion = true>
CONTACTCAL_INLINE ContactKinematics<T> contact_kinematics(const ContactGeometry<T>& g, const Vec3<T>& velocity_i,
                                        const Vec3<T>& spin_i, const Vec3<T>& velocity_j,
                                        const Vec3<T>& spin_j) {
  ContactKinematics<T> k;
  // (v_i + omega_i x (c - r_i)) - (v_j + omega_j x (c - r_j)) with c - r_i = -lever_i n and
  // c - r_j = lever_j n: v_i - v_j - (lever_i omega_i + lever_j omega_j) x n.
  const Vec3<T> relative_velocity =
      velocity_i - velocity_j - (g.lever_i * spin_i + g.lever_j * spin_j).cross(g.normal);
  // Eq. 2
  k.normal_velocity = dot_of(relative_velocity, g.normal);
  // Eq. 3a
  k.sliding_velocity = relative_velocity - k.normal_velocity * g.normal;
  if constexpr (!WithRollingAndTorsion) return k;
  const Vec3<T> relative_spin = spin_i - spin_j;
  // Eq. 3b, with r the reduced radius R* (Luding 2008)
  k.rolling_velocity = g.reduced_radius * relative_spin.cross(g.normal);
  // Eq. 3c, as the signed length along n
  k.torsion_rate = g.reduced_radius * dot_of(relative_spin, g.normal);
  return k;
}

// Keeps a tangential spring perpendicular to the current normal as the contact rotates, with its
// length unchanged (Luding 2008, Granular Matter 10:235, Sec. 2.3). The rescale factor
// 1 / sqrt(1 - q), q = (s.n)^2 / |s|^2, is taken from its series 1 + q/2 + 3q^2/8 when q < 1e-6
// (the next term, 5q^3/16, is below double precision): a contact turns by far less than that per
// step, and the hot loop is spared a square root.
template <class T>
CONTACTCAL_INLINE Vec3<T> rotate_into_tangent_plane(const Vec3<T>& spring, const Vec3<T>& normal) {
  using std::sqrt;
  const T along = dot_of(spring, normal);
  const auto tilted = along != 0.0;  // else already tangential (or zero)
  if (!any_lane(tilted)) return spring;
  const T length_squared = squared_norm_of(spring);
  const Vec3<T> projected = spring - along * normal;
  // q < 1e-16: q/2 is below half an ulp of 1, the series factor rounds to exactly 1 and the
  // result is the projection, the same bits without the division for q (a contact's normal turns
  // that little in most steps). Jets keep the factor, whose derivatives they carry.
  if constexpr (is_plain_value<T>)
    if (all_lanes(along * along < 1e-16 * length_squared)) return choose(tilted, projected, spring);
  const T q = along * along / length_squared;
  const auto small_turn = q < 1e-6;
  const Vec3<T> series = projected * (1.0 + q * (0.5 + 0.375 * q));
  if (all_lanes(small_turn)) return choose(tilted, series, spring);
  const T projected_squared = squared_norm_of(projected);
  // A spring (nearly) along the normal has no tangential part left to rotate.
  const auto along_normal = !(projected_squared > 1e-20 * length_squared);
  const Vec3<T> rescaled = projected * T(sqrt(length_squared / projected_squared));
  return choose(tilted, choose(small_turn, series, choose(along_normal, projected, rescaled)),
                spring);
}

// The signed length of a torsion spring turned onto the current normal, its length unchanged: the
// spring becomes length_along_normal(s, n) n. Its length |s| = |s.n| sqrt(1 + p),
// p = |s_perp|^2 / (s.n)^2 with s_perp = s - (s.n) n, by the series 1 + p/2 - p^2/8 for p < 1e-6
// (as above). p is taken from the perpendicular part itself: as (|s|^2 - (s.n)^2) / (s.n)^2 it
// would be the difference of two nearly equal squares, all rounding noise (~1e-16) at the turns
// of one step, and never small enough for the shortcut.
template <class T>
CONTACTCAL_INLINE T length_along_normal(const Vec3<T>& spring, const Vec3<T>& normal) {
  const T along = dot_of(spring, normal);
  const T along_squared = along * along;
  const T perpendicular_squared = squared_norm_of(Vec3<T>(spring - along * normal));
  // p < 1e-16: the series factor rounds to exactly 1 (as in rotate_into_tangent_plane).
  if constexpr (is_plain_value<T>)
    if (all_lanes(along != 0.0 && perpendicular_squared < 1e-16 * along_squared)) return along;
  const T p = perpendicular_squared / along_squared;
  const auto small_turn = along != 0.0 && p < 1e-6;
  const T series = along * (1.0 + p * (0.5 - 0.125 * p));
  if (all_lanes(small_turn)) return series;
  const T length = safe_norm(spring);
  const T signed_length = choose(along < 0.0, T(-length), length);
  return choose(small_turn, series, signed_length);
}

// Keeps a torsion spring parallel to the current normal, with its signed length unchanged.
template <class T>
CONTACTCAL_INLINE Vec3<T> rotate_onto_normal(const Vec3<T>& spring, const Vec3<T>& normal) {
  return length_along_normal(spring, normal) * normal;
}

}  // namespace contactcal
