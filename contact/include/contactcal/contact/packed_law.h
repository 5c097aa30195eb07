// A compiled contact law (ContactModel::with_fixed_slots) on packs of kPackLanes contacts, and
// the moves of contact data between one contact's layout and a pack's lanes.
//
//   model.with_fixed_slots([&](const auto& law) {
//     using Law = std::decay_t<decltype(law)>;
//     const auto packed = packed_law(law);  // the same sub-models, parameters in every lane
//     ContactState<Pack> s = gather_states<Law>(states);  // four histories (states[lane] points)
//     auto f = packed(g, k, s, dt, temperature, &moved);  // evaluate_contact on packs
//     scatter_states<Law>(s, states);
//   });
//
// The evaluation is evaluate_contact itself (contact_model.h), with T = Pack: one law, one body.
#pragma once

#include <array>
#include <type_traits>

#include "contactcal/contact/contact_model.h"
#include "contactcal/contact/pack.h"

namespace contactcal {

// The law of a FixedSlotLaw<double, ...> on packs.
template <class Normal, class Adhesion, class Sliding, class Rolling, class Torsion, class Sinter>
auto packed_law(const FixedSlotLaw<double, Normal, Adhesion, Sliding, Rolling, Torsion, Sinter>& law) {
  return FixedSlotLaw<Pack, typename Normal::template Rebind<Pack>,
                      typename Adhesion::template Rebind<Pack>,
                      typename Sliding::template Rebind<Pack>,
                      typename Rolling::template Rebind<Pack>,
                      typename Torsion::template Rebind<Pack>,
                      typename Sinter::template Rebind<Pack>>{
      cast_model<Pack>(law.normal),  cast_model<Pack>(law.adhesion), cast_model<Pack>(law.sliding),
      cast_model<Pack>(law.rolling), cast_model<Pack>(law.torsion),  cast_model<Pack>(law.sinter)};
}

// Whether packed_law applies: the law's sub-models are fixed (not the run-time slots).
template <class Law>
inline constexpr bool has_packed_form = false;
template <class Normal, class Adhesion, class Sliding, class Rolling, class Torsion, class Sinter>
inline constexpr bool
    has_packed_form<FixedSlotLaw<double, Normal, Adhesion, Sliding, Rolling, Torsion, Sinter>> =
        !detail::is_slot_variant<Normal>;

// The pack vector of f(0), ..., f(kPackLanes - 1), each a Vec3<double>.
template <class F>
CONTACTCAL_INLINE Vec3<Pack> vector_pack_of(F&& f) {
  return Vec3<Pack>(pack_of([&](int lane) { return f(lane).x(); }),
                    pack_of([&](int lane) { return f(lane).y(); }),
                    pack_of([&](int lane) { return f(lane).z(); }));
}
// vector_pack_of for vectors that each have at least one more double after them in memory
// (x_of(lane) points to the x of lane's vector; the fourth double read is not used): one
// transpose of four loads.
template <class F>
CONTACTCAL_INLINE Vec3<Pack> vector_pack_at(F&& x_of) {
  const std::array<Pack, 4> e = transposed({x_of(0), x_of(1), x_of(2), x_of(3)});
  return Vec3<Pack>(e[0], e[1], e[2]);
}
// The inverse of vector_pack_at: lane's vector written to the three doubles at x_of(lane).
template <class F>
CONTACTCAL_INLINE void store_vector_pack_at(const Vec3<Pack>& v, F&& x_of) {
  store_transposed(v.x(), v.y(), v.z(), {x_of(0), x_of(1), x_of(2), x_of(3)});
}
CONTACTCAL_INLINE Vec3<double> lane_of(const Vec3<Pack>& v, int lane) {
  return Vec3<double>(v.x().lane(lane), v.y().lane(lane), v.z().lane(lane));
}

// Which history fields a compiled law reads or changes. The others it leaves at their initial
// values, which a contact's reset also restores: the rolling and torsion springs without those
// slots, the plastic overlap under the linear normal law without sintering (nothing makes it
// non-zero), the largest overlap but under the plastic law (its Luding 2008 form), and the
// Mindlin-Deresiewicz force history (not among the compiled sliding laws).
template <class Law>
struct HistoryFields;
template <class Normal, class Adhesion, class Sliding, class Rolling, class Torsion, class Sinter>
struct HistoryFields<FixedSlotLaw<double, Normal, Adhesion, Sliding, Rolling, Torsion, Sinter>> {
  static constexpr bool plastic =
      !(std::is_same_v<Normal, LinearNormal<double>> && std::is_same_v<Sinter, NoSinter<double>>);
  static constexpr bool largest_overlap = std::is_same_v<Normal, LudingPlasticNormal<double>>;
  static constexpr bool rolling = !std::is_same_v<Rolling, NoTorque<double>>;
  static constexpr bool torsion = !std::is_same_v<Torsion, NoTorque<double>>;
  static constexpr bool tangential_force =
      std::is_same_v<Sliding, MindlinDeresiewiczSliding<double>>;
};

// gather_states reads each vector by vector_pack_at, with the next field after it (after the
// last, the flags) and the two leading doubles with the sliding spring's x and y.
static_assert(sizeof(ContactState<double>) == 18 * sizeof(double),
              "ContactState<double>: 2 doubles, 5 vectors, the flags; gather_states reads past "
              "each vector into the next field");

// The histories of kPackLanes contacts as one pack history, and back: the fields `Law` uses
// (HistoryFields); the pack holds the initial values of the others. A history may be split in
// two records (the bed keeps the sliding spring and the flags apart from the rest): sliding[lane]
// points to the one with sliding_spring, sliding_yielded, in_contact and
// virgin_tangential_loading, rest[lane] to the one with plastic_overlap, max_overlap,
// rolling_spring, torsion_spring, tangential_force and reversal_force, in the order of
// ContactState. Each vector read is followed by at least one readable double in its record, and
// max_overlap by two (transposed reads rows of four). One ContactState serves as both.
template <class Law, class SlidingRows, class RestRows>
CONTACTCAL_INLINE ContactState<Pack> gather_states(const SlidingRows& sliding,
                                                   const RestRows& rest) {
  using Fields = HistoryFields<Law>;
  ContactState<Pack> s;
  if constexpr (Fields::plastic || Fields::largest_overlap) {
    // plastic_overlap, max_overlap and the two doubles after them
    const std::array<Pack, 4> head =
        transposed({&rest[0]->plastic_overlap, &rest[1]->plastic_overlap,
                    &rest[2]->plastic_overlap, &rest[3]->plastic_overlap});
    if constexpr (Fields::plastic) s.plastic_overlap = head[0];
    if constexpr (Fields::largest_overlap) s.max_overlap = head[1];
  }
  const auto vector_of = [](const auto& rows, auto field) {
    return vector_pack_at([&](int lane) { return ((*rows[lane]).*field).data(); });
  };
  s.sliding_spring = vector_of(sliding, &std::remove_cvref_t<decltype(*sliding[0])>::sliding_spring);
  using Rest = std::remove_cvref_t<decltype(*rest[0])>;
  if constexpr (Fields::rolling) s.rolling_spring = vector_of(rest, &Rest::rolling_spring);
  if constexpr (Fields::torsion) s.torsion_spring = vector_of(rest, &Rest::torsion_spring);
  if constexpr (Fields::tangential_force) {
    s.tangential_force = vector_of(rest, &Rest::tangential_force);
    s.reversal_force = vector_of(rest, &Rest::reversal_force);
    s.virgin_tangential_loading =
        mask_of([&](int lane) { return sliding[lane]->virgin_tangential_loading; });
  }
  s.sliding_yielded = mask_of([&](int lane) { return sliding[lane]->sliding_yielded; });
  s.in_contact = mask_of([&](int lane) { return sliding[lane]->in_contact; });
  return s;
}
template <class Law, class States>
CONTACTCAL_INLINE ContactState<Pack> gather_states(const States& states) {
  return gather_states<Law>(states, states);
}

// Each vector by one transpose and masked stores (store_vector_pack_at); a pack may repeat a
// contact in several lanes (a padded last pack), which then get the same values.
template <class Law, class SlidingRows, class RestRows>
CONTACTCAL_INLINE void scatter_states(const ContactState<Pack>& s, const SlidingRows& sliding,
                                      const RestRows& rest) {
  using Fields = HistoryFields<Law>;
  const auto store_vector = [](const Vec3<Pack>& v, const auto& rows, auto field) {
    store_vector_pack_at(v, [&](int lane) { return ((*rows[lane]).*field).data(); });
  };
  using Sliding = std::remove_cvref_t<decltype(*sliding[0])>;
  using Rest = std::remove_cvref_t<decltype(*rest[0])>;
  store_vector(s.sliding_spring, sliding, &Sliding::sliding_spring);
  if constexpr (Fields::rolling) store_vector(s.rolling_spring, rest, &Rest::rolling_spring);
  if constexpr (Fields::torsion) store_vector(s.torsion_spring, rest, &Rest::torsion_spring);
  if constexpr (Fields::tangential_force) {
    store_vector(s.tangential_force, rest, &Rest::tangential_force);
    store_vector(s.reversal_force, rest, &Rest::reversal_force);
  }
  for (int lane = 0; lane < kPackLanes; ++lane) {
    if constexpr (Fields::plastic) rest[lane]->plastic_overlap = s.plastic_overlap.lane(lane);
    if constexpr (Fields::largest_overlap) rest[lane]->max_overlap = s.max_overlap.lane(lane);
    if constexpr (Fields::tangential_force)
      sliding[lane]->virgin_tangential_loading = s.virgin_tangential_loading.lane(lane);
    sliding[lane]->sliding_yielded = s.sliding_yielded.lane(lane);
    sliding[lane]->in_contact = s.in_contact.lane(lane);
  }
}
template <class Law, class States>
CONTACTCAL_INLINE void scatter_states(const ContactState<Pack>& s, const States& states) {
  scatter_states<Law>(s, states, states);
}

}  // namespace contactcal
