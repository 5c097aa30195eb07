#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "contactcal/contact/kinematics.h"

namespace contactcal {

using V = Vec3<double>;

TEST(Geometry, SphereSphereOverlapNormalAndRadii) {
  // Chapter "Notation": delta = r_i + r_j - |r_i - r_j|; r_bar = 2 r_i r_j/(r_i + r_j).
  const auto g = sphere_sphere_geometry<double>(V(0, 0, 2.9), 1.0, 2.0, V(0, 0, 0), 2.0, 6.0);
  EXPECT_NEAR(g.overlap, 0.1, 1e-15);
  EXPECT_TRUE(g.normal.isApprox(V::UnitZ()));
  EXPECT_DOUBLE_EQ(g.reduced_radius, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(g.harmonic_mean_radius, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(g.effective_mass, 12.0 / 8.0);  // m_i m_j/(m_i + m_j), not m_i m_i
  // Contact point c = r_i - (r_i - delta/2) n.
  EXPECT_NEAR((V(0, 0, 2.9) + g.to_contact_i()).z(), 2.9 - 0.95, 1e-15);
  EXPECT_TRUE(g.to_contact_i().isApprox(V(0, 0, -0.95)));
  EXPECT_TRUE(g.to_contact_j().isApprox(V(0, 0, 1.95)));
  // The levers the kinematics and torques use: c - r_i = -lever_i n, c - r_j = lever_j n, i.e.
  // r_i - delta/2 and r_j - delta/2 (1e-15: round-off on lengths of 1-2).
  EXPECT_NEAR(g.lever_i, 0.95, 1e-15);
  EXPECT_NEAR(g.lever_j, 1.95, 1e-15);
}

TEST(Geometry, SphereWallUsesTheOutwardNormalAndTheParticleAsReference) {
  // Reading notes: delta = r_i - (r_i - r_w) . n_w; R* = r_i, r_bar = 2 r_i, m_ij = m_i.
  const V n = V(1, 1, 0).normalized();
  const V wall_point(1, 0, 0);
  const V centre = wall_point + 0.7 * n + V(0, 0, 5);
  const auto g = sphere_wall_geometry<double>(centre, 1.0, 3.0, wall_point, n);
  EXPECT_NEAR(g.overlap, 0.3, 1e-15);
  EXPECT_TRUE(g.normal.isApprox(n));
  EXPECT_DOUBLE_EQ(g.reduced_radius, 1.0);
  EXPECT_DOUBLE_EQ(g.harmonic_mean_radius, 2.0);
  EXPECT_DOUBLE_EQ(g.effective_mass, 3.0);
  // Lever r_i - delta/2 on the particle; none on the wall.
  EXPECT_NEAR(g.lever_i, 0.85, 1e-15);
  EXPECT_EQ(g.lever_j, 0.0);
  EXPECT_TRUE(g.to_contact_i().isApprox(-0.85 * n));
  // Contact radius a = sqrt(R* delta); neck x = sqrt(r_bar delta) = sqrt(2) a.
  EXPECT_NEAR(g.contact_radius(), std::sqrt(0.3), 1e-15);
  EXPECT_NEAR(g.neck_radius(), std::sqrt(2.0) * g.contact_radius(), 1e-15);
}

TEST(Kinematics, DecomposesIntoNormalSlidingRollingAndTorsion) {
  const auto g = sphere_sphere_geometry<double>(V(0, 0, 1.9), 1.0, 1.0, V(0, 0, 0), 1.0, 1.0);
  // Pure approach: v^n = -1 (Eq. 2), nothing else.
  auto k = contact_kinematics<double>(g, V(0, 0, -1), V::Zero(), V::Zero(), V::Zero());
  EXPECT_DOUBLE_EQ(k.normal_velocity, -1.0);
  EXPECT_DOUBLE_EQ(k.sliding_velocity.norm(), 0.0);
  // Equal spins about y: the surface points at the contact move opposite ways (sliding speed
  // 2 x 0.95 x 2), and omega_ij = 0 (no rolling). Then opposite spins: move together (centres at rest): pure rolling, no sliding.
  k = contact_kinematics<double>(g, V::Zero(), V(0, 2, 0), V::Zero(), V(0, 2, 0));
  EXPECT_NEAR(k.sliding_velocity.norm(), 2.0 * 1.9, 1e-14);  // (0.95 + 0.95) * 2
  EXPECT_DOUBLE_EQ(k.rolling_velocity.norm(), 0.0);
  k = contact_kinematics<double>(g, V::Zero(), V(0, 2, 0), V::Zero(), V(0, -2, 0));
  EXPECT_NEAR(k.sliding_velocity.norm(), 0.0, 1e-14);
  // Eq. 3b: v^ro = R* (omega_ij x n) with R* = 1/2, omega_ij = (0, 4, 0): (2, 0, 0).
  EXPECT_TRUE(k.rolling_velocity.isApprox(V(2, 0, 0)));
  // Eq. 3c: v^to = R* (omega_ij . n) n.
  k = contact_kinematics<double>(g, V::Zero(), V(0, 0, 3), V::Zero(), V(0, 0, -1));
  EXPECT_DOUBLE_EQ(k.torsion_rate, 2.0);
  EXPECT_TRUE(k.torsion_velocity(g.normal).isApprox(V(0, 0, 2)));
  EXPECT_NEAR(k.rolling_velocity.norm(), 0.0, 1e-15);
}

TEST(Kinematics, RigidBodyMotionOfThePairGivesNoRelativeVelocity) {
  // Superposing a rigid rotation Omega (v_k += Omega x r_k, omega_k += Omega) and a translation
  // must not change any relative velocity: objectivity (Luding 2008). Round-off only: 1e-12.
  const V ri(0.3, -0.2, 1.1), rj(-0.4, 0.5, -0.6);
  const auto g = sphere_sphere_geometry<double>(ri, 1.0, 1.0, rj, 1.3, 2.0);
  const V vi(0.1, 0.2, -0.3), vj(-0.2, 0.05, 0.4), wi(1, -2, 0.5), wj(-0.3, 0.7, 2);
  const auto k0 = contact_kinematics<double>(g, vi, wi, vj, wj);
  const V omega(0.7, -1.3, 2.1), drift(3, -1, 2);
  const auto k1 = contact_kinematics<double>(g, V(vi + omega.cross(ri) + drift), V(wi + omega),
                                             V(vj + omega.cross(rj) + drift), V(wj + omega));
  EXPECT_NEAR(k1.normal_velocity, k0.normal_velocity, 1e-12);
  EXPECT_LT((k1.sliding_velocity - k0.sliding_velocity).norm(), 1e-12);
  EXPECT_LT((k1.rolling_velocity - k0.rolling_velocity).norm(), 1e-12);
  EXPECT_NEAR(k1.torsion_rate, k0.torsion_rate, 1e-12);
}

TEST(Kinematics, SpringsFollowTheRotatingNormal) {
  // Luding 2008: the tangential spring is projected into the new tangent plane, length kept.
  const V n = V(0, 1, 1).normalized();
  const V spring(1.0, 3.0, 2.0);
  const V rotated = rotate_into_tangent_plane(spring, n);
  EXPECT_NEAR(rotated.dot(n), 0.0, 1e-14);  // round-off on a length of 3.7
  EXPECT_NEAR(rotated.norm(), spring.norm(), 1e-14);
  const V twist = rotate_onto_normal(V(0, 0, -2), n);
  EXPECT_TRUE(twist.isApprox(-2.0 * n));
}

TEST(Kinematics, SmallTurnsOfTheSpringsKeepTheirLength) {
  // The turns of one step: the normal tilted by angles whose q = (s.n)^2 / |s|^2 = 0.36 sin^2
  // (sliding spring) and p = tan^2 (torsion spring) span the plain projection (below 1e-16,
  // where the series factor rounds to 1), the series (below 1e-6) and the exact rescale. Each
  // result lies in the new tangent plane (torsion: along the new normal) with the spring's length,
  // to 2 ulps of 0.5 (1e-16; the projection alone errs by q / 2 < 5e-17). Where the projection is
  // taken alone, it gives the series' bits: the shortcut changes no result.
  const V spring(0.3, -0.4, 0.0);  // tangential to z, length 0.5
  const V twist(0.0, 0.0, 0.5);    // along z
  for (double angle : {1e-12, 5e-9, 2e-8, 1e-5, 1e-2}) {
    const V n = V(std::sin(angle), 0.0, std::cos(angle));
    const V rotated = rotate_into_tangent_plane(spring, n);
    EXPECT_NEAR(rotated.norm(), 0.5, 1e-16) << "angle " << angle;
    EXPECT_NEAR(rotated.dot(n), 0.0, 1e-16) << "angle " << angle;
    const V turned = rotate_onto_normal(twist, n);
    EXPECT_NEAR((turned - 0.5 * n).norm(), 0.0, 1e-16) << "angle " << angle;
    // The series of kinematics.h, written out, against the result (exact where q, p < 1e-6).
    const double along = dot_of(spring, n), q = along * along / squared_norm_of(spring);
    if (q < 1e-6) {
      const V series = V(spring - along * n) * (1.0 + q * (0.5 + 0.375 * q));
      EXPECT_EQ(rotated, series) << "angle " << angle;
    }
    const double twist_along = dot_of(twist, n);
    const double p =
        squared_norm_of(V(twist - twist_along * n)) / (twist_along * twist_along);
    if (p < 1e-6) {
      EXPECT_EQ(turned, V((twist_along * (1.0 + p * (0.5 - 0.125 * p))) * n)) << "angle " << angle;
    }
  }
}

}  // namespace contactcal
