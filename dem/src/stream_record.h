#pragma once
// Non-temporal stores of whole records, for the bed's drift (bed.cpp).

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "contactcal/contact/scalar.h"

namespace contactcal::dem {

// Writes `from` to `to` with non-temporal stores, which do not first read the lines they fill:
// for records the caches cannot hold until they are read again, that read is memory traffic for
// nothing (x86 SSE2; an ordinary copy elsewhere). stream_fence must follow before another thread
// reads them: non-temporal stores are not ordered with later ones.
template <class Record>
CONTACTCAL_INLINE void stream_record(Record* to, const Record& from) {
#if defined(__SSE2__)
  static_assert(sizeof(Record) % sizeof(double) == 0);
  constexpr std::size_t kDoubles = sizeof(Record) / sizeof(double);
  const double* const source = reinterpret_cast<const double*>(&from);
  double* const target = reinterpret_cast<double*>(to);
  const auto one = [&](std::size_t d) {
    long long bits;
    std::memcpy(&bits, source + d, sizeof bits);
    _mm_stream_si64(reinterpret_cast<long long*>(target + d), bits);
  };
  std::size_t d = 0;
  if (reinterpret_cast<std::uintptr_t>(target) % 16 != 0) one(d++);
  for (; d + 2 <= kDoubles; d += 2) _mm_stream_pd(target + d, _mm_loadu_pd(source + d));
  if (d < kDoubles) one(d);
#else
  *to = from;
#endif
}

// Orders the non-temporal stores before it with every store after it (sfence).
inline void stream_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace contactcal::dem
