// Pack: kPackLanes contacts side by side, one double each, for evaluating the contact laws of a
// force loop several contacts per instruction (SIMD) with the same code that evaluates one.
//
// The laws are templates on the scalar type; with T = Pack every arithmetic operation acts on all
// lanes at once, and every comparison gives a PackMask. The laws never branch on a comparison's
// bool: they test any_lane / all_lanes and blend the lanes with choose (scalar.h), which for one
// contact are a plain `if` and `?:`. Parameters are broadcast (every lane holds the same value),
// so a branch on a parameter, all_lanes(psi == 1.0), is taken by all lanes or none.
//
// Which laws run on packs: the sub-models ContactModel::with_fixed_slots compiles (linear and
// chapter plastic normal, linear reversible adhesion, linear sliding, rolling, torsion, power-law
// sinter), through packed_law.h. Hertz, DMT, Mindlin, Mindlin-Deresiewicz and the WLF sinter law
// are still written for one contact (they branch on plain values) and are evaluated one at a time.
//
// Each lane is computed with the operations, and in the order, of the one-contact evaluation,
// except where Eigen sums a 3-vector's products in another order (its vectorised reduction for
// double); tests/pack_test.cpp measures how far a pack lane and the one-contact law differ.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <immintrin.h>
#include <utility>

#include "contactcal/contact/scalar.h"

namespace contactcal {

// One AVX register of doubles (a build for baseline x86-64 splits each operation into two SSE2
// halves). Eight lanes in an AVX-512 build (-march=native on this VM) were no faster than four
// (docs/performance.md, session 12).
inline constexpr int kPackLanes = 4;

struct PackMask {
  typedef std::int64_t Bits __attribute__((vector_size(8 * kPackLanes), aligned(16)));
  Bits bits;  // all ones (true) or zero (false) per lane

  PackMask() = default;
  CONTACTCAL_INLINE PackMask(bool b) : bits{} { bits -= static_cast<std::int64_t>(b); }
  CONTACTCAL_INLINE explicit PackMask(Bits b) : bits(b) {}
  CONTACTCAL_INLINE bool lane(int i) const { return bits[i] != 0; }

  friend CONTACTCAL_INLINE PackMask operator&&(PackMask a, PackMask b) {
    return PackMask(a.bits & b.bits);
  }
  friend CONTACTCAL_INLINE PackMask operator||(PackMask a, PackMask b) {
    return PackMask(a.bits | b.bits);
  }
  friend CONTACTCAL_INLINE PackMask operator!(PackMask a) { return PackMask(~a.bits); }
};

struct Pack {
  // Aligned as an SSE register: Eigen aligns its fixed-size arrays to 16 bytes, which clang
  // refuses for a type that asks for more.
  typedef double Lanes __attribute__((vector_size(8 * kPackLanes), aligned(16)));
  Lanes v;

  // Value-initialised (T x{}) to zero, as a double.
  Pack() = default;
  // Broadcast: a double (a parameter, a constant of a formula) in every lane.
  CONTACTCAL_INLINE Pack(double x) : v{} { v += x; }
  CONTACTCAL_INLINE explicit Pack(Lanes lanes) : v(lanes) {}
  CONTACTCAL_INLINE double lane(int i) const { return v[i]; }
  CONTACTCAL_INLINE void set_lane(int i, double x) { v[i] = x; }

  CONTACTCAL_INLINE Pack operator-() const { return Pack(-v); }
  CONTACTCAL_INLINE Pack& operator+=(const Pack& b) { v += b.v; return *this; }
  CONTACTCAL_INLINE Pack& operator-=(const Pack& b) { v -= b.v; return *this; }
  CONTACTCAL_INLINE Pack& operator*=(const Pack& b) { v *= b.v; return *this; }
  CONTACTCAL_INLINE Pack& operator/=(const Pack& b) { v /= b.v; return *this; }

  friend CONTACTCAL_INLINE Pack operator+(const Pack& a, const Pack& b) { return Pack(a.v + b.v); }
  friend CONTACTCAL_INLINE Pack operator-(const Pack& a, const Pack& b) { return Pack(a.v - b.v); }
  friend CONTACTCAL_INLINE Pack operator*(const Pack& a, const Pack& b) { return Pack(a.v * b.v); }
  friend CONTACTCAL_INLINE Pack operator/(const Pack& a, const Pack& b) { return Pack(a.v / b.v); }

  friend CONTACTCAL_INLINE PackMask operator<(const Pack& a, const Pack& b) {
    return PackMask(a.v < b.v);
  }
  friend CONTACTCAL_INLINE PackMask operator>(const Pack& a, const Pack& b) {
    return PackMask(a.v > b.v);
  }
  friend CONTACTCAL_INLINE PackMask operator<=(const Pack& a, const Pack& b) {
    return PackMask(a.v <= b.v);
  }
  friend CONTACTCAL_INLINE PackMask operator>=(const Pack& a, const Pack& b) {
    return PackMask(a.v >= b.v);
  }
  friend CONTACTCAL_INLINE PackMask operator==(const Pack& a, const Pack& b) {
    return PackMask(a.v == b.v);
  }
  friend CONTACTCAL_INLINE PackMask operator!=(const Pack& a, const Pack& b) {
    return PackMask(a.v != b.v);
  }
};

}  // namespace contactcal

namespace Eigen {

template <>
struct NumTraits<contactcal::Pack> : GenericNumTraits<double> {
  using Real = contactcal::Pack;
  using NonInteger = contactcal::Pack;
  using Nested = contactcal::Pack;
  using Literal = contactcal::Pack;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};

template <class BinaryOp>
struct ScalarBinaryOpTraits<contactcal::Pack, double, BinaryOp> {
  using ReturnType = contactcal::Pack;
};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, contactcal::Pack, BinaryOp> {
  using ReturnType = contactcal::Pack;
};

}  // namespace Eigen

namespace contactcal {

template <>
struct ScalarTraits<Pack> {
  static Pack value(const Pack& x) { return x; }
};

// The pack of f(0), ..., f(kPackLanes - 1), built in registers (setting lanes one at a time
// goes through memory, and the pack's first read of it then waits on the stores).
template <class F>
CONTACTCAL_INLINE Pack pack_of(F&& f) {
  return [&]<int... Lane>(std::integer_sequence<int, Lane...>) {
    return Pack(Pack::Lanes{f(Lane)...});
  }(std::make_integer_sequence<int, kPackLanes>());
}
template <class F>
CONTACTCAL_INLINE PackMask mask_of(F&& f) {
  return [&]<int... Lane>(std::integer_sequence<int, Lane...>) {
    return PackMask(PackMask::Bits{-static_cast<std::int64_t>(static_cast<bool>(f(Lane)))...});
  }(std::make_integer_sequence<int, kPackLanes>());
}

// Four rows of four doubles turned into four packs: lane l of pack e holds row[l][e] (a 4x4
// transpose). Each row points to four readable doubles. Four loads and eight shuffles, where
// pack_of over the sixteen values takes sixteen scalar loads and twelve inserts.
CONTACTCAL_INLINE std::array<Pack, 4> transposed(const double* const (&row)[kPackLanes]) {
  static_assert(kPackLanes == 4, "a 4x4 transpose");
#if defined(__AVX__)
  const __m256d r0 = _mm256_loadu_pd(row[0]), r1 = _mm256_loadu_pd(row[1]);
  const __m256d r2 = _mm256_loadu_pd(row[2]), r3 = _mm256_loadu_pd(row[3]);
  const __m256d low01 = _mm256_unpacklo_pd(r0, r1), high01 = _mm256_unpackhi_pd(r0, r1);
  const __m256d low23 = _mm256_unpacklo_pd(r2, r3), high23 = _mm256_unpackhi_pd(r2, r3);
  return {Pack(_mm256_permute2f128_pd(low01, low23, 0x20)),
          Pack(_mm256_permute2f128_pd(high01, high23, 0x20)),
          Pack(_mm256_permute2f128_pd(low01, low23, 0x31)),
          Pack(_mm256_permute2f128_pd(high01, high23, 0x31))};
#else
  std::array<Pack, 4> e;
  for (int k = 0; k < 4; ++k) e[k] = pack_of([&](int lane) { return row[lane][k]; });
  return e;
#endif
}

// The inverse of `transposed` for three packs: row[l][e] = pack e's lane l for e = 0, 1, 2, and
// row[l][3] untouched. The same eight shuffles (a 4x4 transpose is its own inverse) and four
// masked stores, where lane by lane it takes twelve extracts and twelve scalar stores.
CONTACTCAL_INLINE void store_transposed(const Pack& e0, const Pack& e1, const Pack& e2,
                                        double* const (&row)[kPackLanes]) {
  static_assert(kPackLanes == 4, "a 4x4 transpose");
#if defined(__AVX__)
  const __m256d e3 = _mm256_setzero_pd();
  const __m256d low01 = _mm256_unpacklo_pd(e0.v, e1.v), high01 = _mm256_unpackhi_pd(e0.v, e1.v);
  const __m256d low23 = _mm256_unpacklo_pd(e2.v, e3), high23 = _mm256_unpackhi_pd(e2.v, e3);
  const __m256i first_three = _mm256_setr_epi64x(-1, -1, -1, 0);
  _mm256_maskstore_pd(row[0], first_three, _mm256_permute2f128_pd(low01, low23, 0x20));
  _mm256_maskstore_pd(row[1], first_three, _mm256_permute2f128_pd(high01, high23, 0x20));
  _mm256_maskstore_pd(row[2], first_three, _mm256_permute2f128_pd(low01, low23, 0x31));
  _mm256_maskstore_pd(row[3], first_three, _mm256_permute2f128_pd(high01, high23, 0x31));
#else
  for (int lane = 0; lane < kPackLanes; ++lane) {
    row[lane][0] = e0.lane(lane);
    row[lane][1] = e1.lane(lane);
    row[lane][2] = e2.lane(lane);
  }
#endif
}

// Parameters are broadcast: every lane holds the same value.
inline double parameter_value(const Pack& x) { return x.lane(0); }

template <class F>
Pack lane_by_lane(F&& f, const Pack& a, const Pack& b) {
  Pack r;
  for (int i = 0; i < kPackLanes; ++i) r.set_lane(i, f(a.lane(i), b.lane(i)));
  return r;
}

// The lanes' sign bits in one integer (vmovmskpd), bit i for lane i.
CONTACTCAL_INLINE int lane_bits(PackMask m) {
#if defined(__AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m.bits));
#else
  int bits = 0;
  for (int i = 0; i < kPackLanes; i += 2)
    bits |= _mm_movemask_pd(reinterpret_cast<__m128d>(__m128i{m.bits[i], m.bits[i + 1]})) << i;
  return bits;
#endif
}
CONTACTCAL_INLINE bool any_lane(PackMask m) { return lane_bits(m) != 0; }
CONTACTCAL_INLINE bool all_lanes(PackMask m) { return lane_bits(m) == (1 << kPackLanes) - 1; }

CONTACTCAL_INLINE Pack choose(PackMask m, const Pack& if_true, const Pack& if_false) {
  return Pack(m.bits ? if_true.v : if_false.v);
}
CONTACTCAL_INLINE PackMask choose(PackMask m, PackMask if_true, PackMask if_false) {
  return PackMask(m.bits ? if_true.bits : if_false.bits);
}
CONTACTCAL_INLINE Vec3<Pack> choose(PackMask m, const Vec3<Pack>& if_true,
                                    const Vec3<Pack>& if_false) {
  return Vec3<Pack>(choose(m, if_true.x(), if_false.x()), choose(m, if_true.y(), if_false.y()),
                    choose(m, if_true.z(), if_false.z()));
}

// The packed square root: correctly rounded in each lane, as std::sqrt is (IEEE 754).
CONTACTCAL_INLINE Pack sqrt(const Pack& x) {
#if defined(__AVX__)
  return Pack(_mm256_sqrt_pd(x.v));
#else
  Pack r;
  for (int i = 0; i < kPackLanes; i += 2) {
    const __m128d root = _mm_sqrt_pd(__m128d{x.v[i], x.v[i + 1]});
    r.v[i] = root[0];
    r.v[i + 1] = root[1];
  }
  return r;
#endif
}
inline Pack pow(const Pack& x, const Pack& y) {
  Pack r;
  for (int i = 0; i < kPackLanes; ++i) r.v[i] = std::pow(x.v[i], y.v[i]);
  return r;
}

}  // namespace contactcal
