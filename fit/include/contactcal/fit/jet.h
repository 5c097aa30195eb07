// Lets the templated contact laws run on ceres::Jet, for automatic differentiation of a replay
// (a protocol run as a residual) with respect to contact parameters.
#pragma once

#include <ceres/jet.h>

#include "contactcal/contact/scalar.h"

namespace contactcal {

template <class T, int N>
struct ScalarTraits<ceres::Jet<T, N>> {
  static double value(const ceres::Jet<T, N>& x) { return ScalarTraits<T>::value(x.a); }
};

}  // namespace contactcal
