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

// Where reading stands in a restart file's bytes, for the messages of a damaged file.
struct Reader {
  const char* begin;
  const char* cursor;
  const char* end;
  void need(std::size_t bytes) const {
    const auto left = static_cast<std::size_t>(end - cursor);
    if (left < bytes)
      throw InputError("restart file is truncated at byte " +
                       std::to_string(cursor - begin) + ": expected " + std::to_string(bytes) +
                       " more bytes, found " + std::to_string(left));
  }
};

template <class T>
void put(std::vector<char>& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  const char* bytes = reinterpret_cast<const char*>(&value);
  out.insert(out.end(), bytes, bytes + sizeof(T));
}
template <class T>
void get(Reader& in, T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.need(sizeof(T));
  std::memcpy(&value, in.cursor, sizeof(T));
  in.cursor += sizeof(T);
}
inline void put(std::vector<char>& out, const Vec3<double>& v) {
  for (int c = 0; c < 3; ++c) put(out, v[c]);
}
inline void get(Reader& in, Vec3<double>& v) {
  for (int c = 0; c < 3; ++c) get(in, v[c]);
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
inline void get(Reader& in, ContactState<double>& s) {
  get(in, s.plastic_overlap);
  get(in, s.max_overlap);
  for (auto* v : {&s.sliding_spring, &s.rolling_spring, &s.torsion_spring, &s.tangential_force,
                  &s.reversal_force})
    get(in, *v);
  std::uint8_t flags = 0;
  get(in, flags);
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
void get_vector(Reader& in, std::vector<T>& values) {
  std::uint64_t size = 0;
  get(in, size);
  in.need(static_cast<std::size_t>(size));  // every element takes at least a byte
  values.resize(size);
  for (auto& v : values) get(in, v);
}

inline void put(std::vector<char>& out, const std::string& text) {
  put(out, static_cast<std::uint64_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}
inline void get(Reader& in, std::string& text) {
  std::uint64_t size = 0;
  get(in, size);
  in.need(static_cast<std::size_t>(size));
  text.assign(in.cursor, size);
  in.cursor += size;
}

}  // namespace contactcal::dem::binary_io
