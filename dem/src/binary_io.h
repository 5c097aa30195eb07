// Native-endian binary reading and writing of the bed's restart state (internal to dem/).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "contactcal/contact/error.h"
#include "contactcal/contact/state.h"

namespace contactcal::dem::binary_io {

template <class T>
void put(std::vector<char>& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  const char* bytes = reinterpret_cast<const char*>(&value);
  out.insert(out.end(), bytes, bytes + sizeof(T));
}
template <class T>
void get(const char*& cursor, const char* end, T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (end - cursor < static_cast<std::ptrdiff_t>(sizeof(T)))
    throw InputError("restart file is truncated");
  std::memcpy(&value, cursor, sizeof(T));
  cursor += sizeof(T);
}
inline void put(std::vector<char>& out, const Vec3<double>& v) {
  for (int c = 0; c < 3; ++c) put(out, v[c]);
}
inline void get(const char*& cursor, const char* end, Vec3<double>& v) {
  for (int c = 0; c < 3; ++c) get(cursor, end, v[c]);
}
inline void put(std::vector<char>& out, const ContactState<double>& s) {
  put(out, s.plastic_overlap);
  put(out, s.max_overlap);
  for (const auto* v : {&s.sliding_spring, &s.rolling_spring, &s.torsion_spring,
                        &s.tangential_force, &s.reversal_force})
    put(out, *v);
  put(out, static_cast<std::uint8_t>(s.virgin_tangential_loading | (s.sliding_yielded << 1) |
                                     (s.in_contact << 2)));
}
inline void get(const char*& cursor, const char* end, ContactState<double>& s) {
  get(cursor, end, s.plastic_overlap);
  get(cursor, end, s.max_overlap);
  for (auto* v : {&s.sliding_spring, &s.rolling_spring, &s.torsion_spring, &s.tangential_force,
                  &s.reversal_force})
    get(cursor, end, *v);
  std::uint8_t flags = 0;
  get(cursor, end, flags);
  s.virgin_tangential_loading = flags & 1u;
  s.sliding_yielded = flags & 2u;
  s.in_contact = flags & 4u;
}
template <class T>
void put_vector(std::vector<char>& out, const std::vector<T>& values) {
  put(out, static_cast<std::uint64_t>(values.size()));
  for (const auto& v : values) put(out, v);
}
template <class T>
void get_vector(const char*& cursor, const char* end, std::vector<T>& values) {
  std::uint64_t size = 0;
  get(cursor, end, size);
  if (size > static_cast<std::uint64_t>(end - cursor)) throw InputError("restart file is truncated");
  values.resize(size);
  for (auto& v : values) get(cursor, end, v);
}

inline void put(std::vector<char>& out, const std::string& text) {
  put(out, static_cast<std::uint64_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}
inline void get(const char*& cursor, const char* end, std::string& text) {
  std::uint64_t size = 0;
  get(cursor, end, size);
  if (size > static_cast<std::uint64_t>(end - cursor)) throw InputError("restart file is truncated");
  text.assign(cursor, size);
  cursor += size;
}

}  // namespace contactcal::dem::binary_io
