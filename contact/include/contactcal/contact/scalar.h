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

template <class T>
double value_of(const T& x) {
  return ScalarTraits<T>::value(x);
}

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

template <class T>
T max_of(const T& a, const T& b) {
  return a < b ? b : a;
}

template <class T>
T min_of(const T& a, const T& b) {
  return b < a ? b : a;
}

// |v| that stays differentiable at v = 0 (returns 0 there instead of the NaN derivative of sqrt).
template <class T>
T safe_norm(const Vec3<T>& v) {
  using std::sqrt;
  const T squared = v.squaredNorm();
  if (!(value_of(squared) > 0.0)) return T(0.0);
  return sqrt(squared);
}

}  // namespace contactcal
