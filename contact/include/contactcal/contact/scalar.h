// Scalar helpers shared by the templated contact laws.
//
// Every law is written for a scalar type T: double in the integrator and the bed, ceres::Jet in
// replay fits (automatic differentiation through the laws). Branches and root finding need the
// plain value of a T; ScalarTraits<T>::value gives it. fit/ specialises ScalarTraits for
// ceres::Jet, so contact/ does not depend on Ceres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <type_traits>
#include <utility>

// Sanitizer builds (CMake's CONTACTCAL_SANITIZE defines CONTACTCAL_SANITIZED; any ASan build
// counts too) are for finding faults, not speed; dem/src/bed.cpp keys on this as well.
#if defined(CONTACTCAL_SANITIZED) || defined(__SANITIZE_ADDRESS__)
#define CONTACTCAL_SANITIZER_BUILD 1
#endif

// Small kernels of the hot contact loop that GCC would otherwise leave out of line. Flattening is
// left out of sanitizer builds: the bed's flattened force loops alone took GCC 12 over 15 minutes
// to compile under ASan (and a UBSan-only build, which GCC does not announce, 471 s for bed.cpp).
#if defined(__GNUC__)
#define CONTACTCAL_INLINE inline __attribute__((always_inline))
#if defined(CONTACTCAL_SANITIZER_BUILD)
#define CONTACTCAL_FLATTEN
#else
#define CONTACTCAL_FLATTEN __attribute__((flatten))
#endif
#else
#define CONTACTCAL_FLATTEN
#define CONTACTCAL_INLINE inline
#endif

namespace contactcal {

template <class T>
struct ScalarTraits {
  static double value(const T& x) { return static_cast<double>(x); }
};

// The plain value of x: a double for double and ceres::Jet; for a Pack (pack.h, several contacts
// side by side) the pack itself, whose comparisons give a lane mask, not a bool.
template <class T>
auto value_of(const T& x) {
  return ScalarTraits<T>::value(x);
}

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// What comparing two T gives: bool for double and ceres::Jet, a lane mask for a Pack. The laws
// branch through any_lane / all_lanes and blend with choose, so that one body of code serves one
// contact (where these are a plain `if` and `?:`) and a pack of contacts evaluated side by side.
template <class T>
using MaskOf = decltype(std::declval<const T&>() < std::declval<const T&>());

// Whether T is a plain value (double, or a Pack of them) rather than one carrying derivatives
// (ceres::Jet, whose value_of is its double part).
template <class T>
inline constexpr bool is_plain_value = std::is_same_v<decltype(value_of(std::declval<T>())), T>;

// Whether T holds several contacts (a Pack) rather than one.
template <class T>
inline constexpr bool is_pack = !std::is_same_v<MaskOf<T>, bool>;

CONTACTCAL_INLINE bool any_lane(bool m) { return m; }
CONTACTCAL_INLINE bool all_lanes(bool m) { return m; }
// m ? if_true : if_false, both already evaluated (for a pack: lane by lane).
template <class V>
CONTACTCAL_INLINE V choose(bool m, const V& if_true, const V& if_false) {
  return m ? if_true : if_false;
}
// Component by component: `m ? a : b` on two vectors selects an address, which makes GCC keep
// both in memory (in the spring rotation: 40 M more instructions in the linear bed's benchmark).
template <class T>
CONTACTCAL_INLINE Vec3<T> choose(bool m, const Vec3<T>& if_true, const Vec3<T>& if_false) {
  return Vec3<T>(m ? if_true.x() : if_false.x(), m ? if_true.y() : if_false.y(),
                 m ? if_true.z() : if_false.z());
}

// A parameter's value as a double (for a pack, whose lanes hold the same parameter: lane 0).
template <class T>
double parameter_value(const T& x) {
  return value_of(x);
}

// f applied to plain values: f(x...) for doubles (a Pack applies it lane by lane).
template <class F, class... Doubles>
CONTACTCAL_INLINE double lane_by_lane(F&& f, double first, Doubles... rest) {
  return f(first, rest...);
}

template <class T>
CONTACTCAL_INLINE T max_of(const T& a, const T& b) {
  return choose(a < b, b, a);
}

template <class T>
CONTACTCAL_INLINE T min_of(const T& a, const T& b) {
  return choose(b < a, b, a);
}

// a . b and |v|^2 summed in one order, (x + y) + z, for every scalar type: Eigen sums a
// three-term dot product as (x + y) + z where it vectorizes (double) and as x + (y + z) where it
// does not (packs, Jets), so with Eigen's dot the packed pair loop parted from the one-contact
// loop by round-off; with these the two give the same bits.
template <class T>
CONTACTCAL_INLINE T dot_of(const Vec3<T>& a, const Vec3<T>& b) {
  return T(T(a.x() * b.x()) + T(a.y() * b.y())) + T(a.z() * b.z());
}
template <class T>
CONTACTCAL_INLINE T squared_norm_of(const Vec3<T>& v) {
  return dot_of(v, v);
}

// The squared magnitude and the magnitude of a spring-dashpot force that is a vector (sliding,
// rolling) or a signed length along the normal (torsion): one yield law serves both
// (spring_dashpot_with_yield), and along a line the magnitude is |x|, no square root.
template <class T>
CONTACTCAL_INLINE T squared_magnitude(const Vec3<T>& v) {
  return squared_norm_of(v);
}
template <class T>
CONTACTCAL_INLINE T squared_magnitude(const T& x) {
  return x * x;
}
template <class T>
CONTACTCAL_INLINE T magnitude_from_square(const Vec3<T>&, const T& squared) {
  using std::sqrt;
  return sqrt(squared);
}
template <class T>
CONTACTCAL_INLINE T magnitude_from_square(const T& x, const T&) {
  return max_of(x, T(-x));
}
// Zero of a vector or of a scalar.
template <class V>
CONTACTCAL_INLINE V zero_of() {
  if constexpr (std::is_base_of_v<Eigen::MatrixBase<V>, V>)
    return V::Zero();
  else
    return V(0.0);
}

// |v| that stays differentiable at v = 0 (returns 0 there instead of the NaN derivative of sqrt).
template <class T>
CONTACTCAL_INLINE T safe_norm(const Vec3<T>& v) {
  using std::sqrt;
  const T squared = squared_norm_of(v);
  const auto positive = squared > 0.0;
  if (!any_lane(positive)) return T(0.0);
  return choose(positive, T(sqrt(squared)), T(0.0));
}

}  // namespace contactcal
