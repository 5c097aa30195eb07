// ContactModel: one sub-model per slot, and the evaluation of a whole contact.
//
//   ContactModel<double> model = parameters.particle_wall();   // slots chosen by name, resolved
//   ContactState<double> state;                                // history of this contact
//   auto geometry = sphere_wall_geometry(...);
//   auto kinematics = contact_kinematics(geometry, v_i, w_i, v_wall, zero);
//   ContactForces<double> f = model.evaluate(geometry, kinematics, state, dt);
//
// evaluate() is the only place where the slots are combined; the two-body integrator, the fits
// and the bed all call it (one law, one implementation).
#pragma once

#include <string>
#include <variant>

#include "contactcal/contact/adhesion.h"
#include "contactcal/contact/kinematics.h"
#include "contactcal/contact/materials.h"
#include "contactcal/contact/normal.h"
#include "contactcal/contact/rolling_torsion.h"
#include "contactcal/contact/sinter.h"
#include "contactcal/contact/sliding.h"
#include "contactcal/contact/state.h"

namespace contactcal {

template <class T>
using NormalSlot = std::variant<LinearNormal<T>, HertzNormal<T>, LudingPlasticNormal<T>>;
template <class T>
using AdhesionSlot = std::variant<NoAdhesion<T>, LinearReversibleAdhesion<T>, DmtAdhesion<T>>;
template <class T>
using SlidingSlot = std::variant<NoSliding<T>, LinearSliding<T>, MindlinSliding<T>,
                                 MindlinDeresiewiczSliding<T>>;
template <class T>
using RollingSlot = std::variant<NoTorque<T>, LinearRolling<T>>;
template <class T>
using TorsionSlot = std::variant<NoTorque<T>, LinearTorsion<T>>;
template <class T>
using SinterSlot = std::variant<NoSinter<T>, PowerLawSinter<T>, WlfPowerLawSinter<T>>;

// What one evaluation of a contact gives. Force and torques act on i; j receives -force_on_i
// and torque_on_j (about its own centre).
template <class T>
struct ContactForces {
  Vec3<T> force_on_i = Vec3<T>::Zero();
  Vec3<T> torque_on_i = Vec3<T>::Zero();
  Vec3<T> torque_on_j = Vec3<T>::Zero();
  T normal_force{0.0};        // f^n of Eq. 6, > 0 repulsive
  T repulsion{0.0};           // f_ep
  T adhesion{0.0};            // f_a
  T normal_load{0.0};         // f^n + f_a, the load of the yield criteria (>= 0)
  Vec3<T> sliding_force = Vec3<T>::Zero();
  Vec3<T> rolling_torque = Vec3<T>::Zero();  // M^ro on i
  Vec3<T> torsion_torque = Vec3<T>::Zero();  // M^to on i
  T sinter_rate{0.0};         // d(delta_p)/dt
  MaskOf<T> active = false;   // inside the interaction range
};

template <class T>
struct ContactModel {
  NormalSlot<T> normal = LinearNormal<T>{};
  AdhesionSlot<T> adhesion = NoAdhesion<T>{};
  SlidingSlot<T> sliding = NoSliding<T>{};
  RollingSlot<T> rolling = NoTorque<T>{};
  TorsionSlot<T> torsion = NoTorque<T>{};
  SinterSlot<T> sinter = NoSinter<T>{};

  // Fills derived parameters (E*, G* from the two materials, k_c from the normal stiffness) and
  // refuses incompatible slot choices; throws InputError naming the slot.
  void resolve(const Material& material_i, const Material& material_j);

  // The gap up to which the contact still acts [m] (adhesion's tensile tail).
  double interaction_range() const {
    return std::visit([](const auto& a) { return a.range(); }, adhesion);
  }
  // Collision time of the normal law [s] for the time-step rule (impact_speed only for Hertz).
  double collision_time(double effective_mass, double reduced_radius, double impact_speed) const {
    return std::visit(
        [&](const auto& n) { return n.collision_time(effective_mass, reduced_radius, impact_speed); },
        normal);
  }

  // One step of one contact: forces from the current geometry and motion, history advanced by dt.
  // Dashpots see `k`; the spring histories advance by the relative displacement of the step,
  // `displacement` times dt (default: `k`). A velocity-Verlet integrator passes its half-step
  // velocities there, which are the ones that moved the bodies.
  ContactForces<T> evaluate(const ContactGeometry<T>& g, const ContactKinematics<T>& k,
                            ContactState<T>& s, double dt, double temperature = 293.15,
                            const ContactKinematics<T>* displacement = nullptr) const;

  // Calls f(law) once, where law(g, k, s, dt, temperature, displacement) is evaluate() with the
  // slots fixed at compile time (a FixedSlotLaw; law.kinematics(...) gives the motion it reads)
  // when they are the linear or the chapter's law (with or without adhesion, rolling plus
  // torsion, sintering): a force loop written inside f is then compiled for that law alone, with
  // nothing for the slots that are off (17 instantiations of f, the last one for every other
  // combination, with the run-time slots).
  template <class F>
  void with_fixed_slots(F&& f) const;
  // Whether with_fixed_slots compiles this model's law (else it passes the run-time slots).
  bool has_compiled_form() const;
  // Calls f(law) once with the run-time slots, whatever they hold: one instantiation of f.
  template <class F>
  void with_run_time_slots(F&& f) const;

  template <class U>
  ContactModel<U> cast() const;
};

namespace detail {

template <class... Types>
struct TypeList {};

template <class Variant, class... Types>
bool holds_one_of(const Variant& slot, TypeList<Types...>) {
  return (std::holds_alternative<Types>(slot) || ...);
}

// Calls next with the sub-model of `slot` as its compile-time type, one of Types (which the
// caller has checked with holds_one_of).
template <class Variant, class Next, class First, class... Rest>
void with_held(const Variant& slot, TypeList<First, Rest...>, Next&& next) {
  if constexpr (sizeof...(Rest) == 0)
    next(std::get<First>(slot));
  else if (std::holds_alternative<First>(slot))
    next(std::get<First>(slot));
  else
    with_held(slot, TypeList<Rest...>{}, std::forward<Next>(next));
}

template <class Slot>
inline constexpr bool is_slot_variant = false;
template <class... Models>
inline constexpr bool is_slot_variant<std::variant<Models...>> = true;

// Calls f with the sub-model of a slot: visited when the slot is a run-time choice (a variant),
// directly when the caller fixed it at compile time.
template <class Slot, class F>
CONTACTCAL_INLINE decltype(auto) with_model(const Slot& slot, F&& f) {
  if constexpr (is_slot_variant<Slot>)
    return std::visit(std::forward<F>(f), slot);
  else
    return f(slot);
}

// Whether a slot is switched off: the first alternative of every optional slot is its `none`.
template <class Slot>
CONTACTCAL_INLINE bool slot_is_none(const Slot& slot) {
  if constexpr (is_slot_variant<Slot>)
    return slot.index() == 0;
  else
    return Slot::model_name == std::string_view("none");
}

// delta_* of the plastic normal law, the cap of Eq. 13 (resolve() refuses a sinter slot on any
// other normal law).
template <class T, class Normal>
CONTACTCAL_INLINE T sinter_cap(const Normal& normal) {
  if constexpr (is_slot_variant<Normal>)
    return std::get<LudingPlasticNormal<T>>(normal).delta_max;
  else if constexpr (std::is_same_v<Normal, LudingPlasticNormal<T>>)
    return normal.delta_max;
  else
    return T(kInfinity);
}

// The lanes of a pack that are out of range: no force, the history ended (plastic overlap and
// largest overlap zero, out of contact) and the springs as before the step, as for one contact.
template <class T>
CONTACTCAL_INLINE void end_out_of_range(const MaskOf<T>& in_range, const ContactState<T>& before,
                                        ContactState<T>& s, ContactForces<T>& out) {
  const T zero(0.0);
  const Vec3<T> zero_vector = Vec3<T>::Zero();
  s.plastic_overlap = choose(in_range, s.plastic_overlap, zero);
  s.max_overlap = choose(in_range, s.max_overlap, zero);
  s.sliding_spring = choose(in_range, s.sliding_spring, before.sliding_spring);
  s.rolling_spring = choose(in_range, s.rolling_spring, before.rolling_spring);
  s.torsion_spring = choose(in_range, s.torsion_spring, before.torsion_spring);
  s.tangential_force = choose(in_range, s.tangential_force, before.tangential_force);
  s.reversal_force = choose(in_range, s.reversal_force, before.reversal_force);
  s.virgin_tangential_loading =
      choose(in_range, s.virgin_tangential_loading, before.virgin_tangential_loading);
  s.sliding_yielded = choose(in_range, s.sliding_yielded, before.sliding_yielded);
  s.in_contact = in_range;
  for (Vec3<T>* v : {&out.force_on_i, &out.torque_on_i, &out.torque_on_j, &out.sliding_force,
                     &out.rolling_torque, &out.torsion_torque})
    *v = choose(in_range, *v, zero_vector);
  for (T* x : {&out.normal_force, &out.repulsion, &out.adhesion, &out.normal_load,
               &out.sinter_rate})
    *x = choose(in_range, *x, zero);
  out.active = in_range;
}

}  // namespace detail

// The evaluation of one contact, for any mix of run-time (variant) and compile-time slots:
// ContactModel::evaluate passes its six variants; the bed's force loop fixes the slots that are
// `none` (ContactModel::with_fixed_slots), so that they cost nothing. One body serves both.
template <class T, class Normal, class Adhesion, class Sliding, class Rolling, class Torsion,
          class Sinter>
CONTACTCAL_INLINE ContactForces<T> evaluate_contact(
    const Normal& normal, const Adhesion& adhesion, const Sliding& sliding, const Rolling& rolling,
    const Torsion& torsion, const Sinter& sinter, const ContactGeometry<T>& g,
    const ContactKinematics<T>& k, ContactState<T>& s, double dt, double temperature,
    const ContactKinematics<T>* displacement) {
  using detail::slot_is_none;
  using detail::with_model;
  const ContactKinematics<T>& moved = displacement ? *displacement : k;
  ContactForces<T> out;
  // In contact, or within the adhesive range (only then is the range, a quotient, needed).
  MaskOf<T> in_range = g.overlap > 0.0;
  if (!all_lanes(in_range))
    in_range = in_range ||
               g.overlap > -with_model(adhesion, [](const auto& a) { return a.range(); });
  if (!any_lane(in_range)) {
    // Out of range: the contact is gone. Eq. 8 lets delta_p follow delta below zero; the Luding
    // 2008 history ends with the contact, as in MercuryDPM.
    s.in_contact = false;
    s.plastic_overlap = T(0.0);
    s.max_overlap = T(0.0);
    return out;
  }
  // A pack with contacts both in and out of range (one contact is either): the lanes out of range
  // end as in the branch above, their springs as they were (see the end).
  [[maybe_unused]] ContactState<T> before;
  if constexpr (is_pack<T>)
    if (!all_lanes(in_range)) before = s;
  s.reset_springs_where(!s.in_contact);
  s.in_contact = true;
  out.active = true;

  // Eq. 6: f^n = f_ep - gamma^n v^n - f_a
  out.repulsion = with_model(normal, [&](const auto& n) { return n.repulsion(g, s); });
  const T damping = choose(
      g.overlap > 0.0, with_model(normal, [&](const auto& n) { return n.damping_coefficient(g); }),
      T(0.0));
  out.adhesion = with_model(adhesion, [&](const auto& a) { return a.force(g); });
  const T non_adhesive = out.repulsion - damping * k.normal_velocity;
  out.normal_force = non_adhesive - out.adhesion;
  // Eq. 11a-b act on f^n + f_a; a dashpot pulling the surfaces together does not load them.
  out.normal_load = max_of(non_adhesive, T(0.0));

  out.force_on_i = out.normal_force * g.normal;
  out.torque_on_i.setZero();
  // The torque on j, negated: summed as i's is and negated at the end (the same bits as
  // subtracting each term, round to nearest being symmetric, but for the sign of a zero torque).
  // Written as "+= t on i, -= t on j", GCC 12's SLP vectorizer packs the two into one
  // multiply-add-subtract with the product that forms t, fused despite -ffp-contract=off, in the
  // builds with AVX-512 (vfmaddsub: it broke the bed's packed and one-contact loops' equality to
  // the bit; Build.PackedObjectsHoldNoFusedMultiplyAdd).
  Vec3<T> reaction_on_j = Vec3<T>::Zero();
  if (!slot_is_none(sliding)) {
    s.sliding_spring = rotate_into_tangent_plane(s.sliding_spring, g.normal);
    out.sliding_force = with_model(sliding, [&](const auto& m) {
      return m.force(g, k.sliding_velocity, Vec3<T>(moved.sliding_velocity * dt), out.normal_load,
                     s);
    });
    out.force_on_i += out.sliding_force;
    // (c - r_i) x f on i and -(c - r_j) x f on j, the levers along n (ContactGeometry).
    const Vec3<T> normal_cross_force = g.normal.cross(out.sliding_force);
    out.torque_on_i = -g.lever_i * normal_cross_force;
    reaction_on_j = g.lever_j * normal_cross_force;
  }
  if (!slot_is_none(rolling)) {
    s.rolling_spring = rotate_into_tangent_plane(s.rolling_spring, g.normal);
    out.rolling_torque = with_model(rolling, [&](const auto& m) {
      return m.torque(g, k.rolling_velocity, Vec3<T>(moved.rolling_velocity * dt), out.normal_load,
                      s.rolling_spring);
    });
    out.torque_on_i += out.rolling_torque;
    reaction_on_j += out.rolling_torque;
  }
  if (!slot_is_none(torsion)) {
    // The torsion spring, velocity and pseudo-force lie along n (Eq. 3c): the law runs on their
    // signed lengths, without the vectors' products and the square root of the yield.
    T twist = length_along_normal(s.torsion_spring, g.normal);
    out.torsion_torque = with_model(torsion, [&](const auto& m) {
      return m.torque(g, k.torsion_rate, T(moved.torsion_rate * dt), out.normal_load, twist);
    });
    s.torsion_spring = twist * g.normal;
    out.torque_on_i += out.torsion_torque;
    reaction_on_j += out.torsion_torque;
  }
  out.torque_on_j = -reaction_on_j;

  // Eq. 13, explicit in time, capped at delta_* (resolve() guarantees a chapter-form plastic law).
  if (!slot_is_none(sinter)) {
    const T pull_off = with_model(adhesion, [&](const auto& a) { return a.pull_off(g); });
    out.sinter_rate = with_model(
        sinter, [&](const auto& m) { return m.rate(g, out.repulsion, pull_off, temperature); });
    s.plastic_overlap = min_of(T(s.plastic_overlap + out.sinter_rate * dt),
                               T(detail::sinter_cap<T>(normal)));
  }
  if constexpr (is_pack<T>)
    if (!all_lanes(in_range)) detail::end_out_of_range(in_range, before, s, out);
  return out;
}

// Flattened: the slots' code inlined whole (left to its heuristics, GCC stops inlining Eigen's
// small functions part-way through this large body: 10-15% more instructions).
template <class T>
CONTACTCAL_FLATTEN ContactForces<T> ContactModel<T>::evaluate(const ContactGeometry<T>& g,
                                           const ContactKinematics<T>& k, ContactState<T>& s,
                                           double dt, double temperature,
                                           const ContactKinematics<T>* displacement) const {
  return evaluate_contact(normal, adhesion, sliding, rolling, torsion, sinter, g, k, s, dt,
                          temperature, displacement);
}

// Compiled once for double, in src/contact_model.cpp (the flattened body is large; the callers
// of the double law are the two-body integrator and tests, one call per contact and step).
extern template ContactForces<double> ContactModel<double>::evaluate(
    const ContactGeometry<double>&, const ContactKinematics<double>&, ContactState<double>&,
    double, double, const ContactKinematics<double>*) const;

// A law with its sub-models fixed (ContactModel::with_fixed_slots): evaluate_contact for them,
// and the kinematics it reads (no rolling and torsion velocities when both slots are off).
template <class T, class Normal, class Adhesion, class Sliding, class Rolling, class Torsion,
          class Sinter>
struct FixedSlotLaw {
  Normal normal;
  Adhesion adhesion;
  Sliding sliding;
  Rolling rolling;
  Torsion torsion;
  Sinter sinter;
  static constexpr bool uses_rolling_or_torsion =
      !(std::is_same_v<Rolling, NoTorque<T>> && std::is_same_v<Torsion, NoTorque<T>>);

  CONTACTCAL_INLINE ContactForces<T> operator()(const ContactGeometry<T>& g,
                                                const ContactKinematics<T>& k, ContactState<T>& s,
                                                double dt, double temperature,
                                                const ContactKinematics<T>* displacement) const {
    return evaluate_contact(normal, adhesion, sliding, rolling, torsion, sinter, g, k, s, dt,
                            temperature, displacement);
  }
  CONTACTCAL_INLINE ContactKinematics<T> kinematics(const ContactGeometry<T>& g,
                                                    const Vec3<T>& velocity_i, const Vec3<T>& spin_i,
                                                    const Vec3<T>& velocity_j,
                                                    const Vec3<T>& spin_j) const {
    return contact_kinematics<T, uses_rolling_or_torsion>(g, velocity_i, spin_i, velocity_j, spin_j);
  }
};

namespace detail {
// The sub-models with_fixed_slots compiles in: the linear and the chapter's law, each with or
// without adhesion, rolling plus torsion (together: both off or both linear), and sintering (the
// bed's stages switch adhesion and sintering).
template <class T>
using FixedNormals = TypeList<LinearNormal<T>, LudingPlasticNormal<T>>;
template <class T>
using FixedAdhesions = TypeList<NoAdhesion<T>, LinearReversibleAdhesion<T>>;
template <class T>
using FixedSlidings = TypeList<LinearSliding<T>>;
template <class T>
using FixedSinters = TypeList<NoSinter<T>, PowerLawSinter<T>>;
}  // namespace detail

template <class T>
bool ContactModel<T>::has_compiled_form() const {
  const bool torques_off = rolling.index() == 0 && torsion.index() == 0;
  const bool torques_linear = std::holds_alternative<LinearRolling<T>>(rolling) &&
                              std::holds_alternative<LinearTorsion<T>>(torsion);
  return detail::holds_one_of(normal, detail::FixedNormals<T>{}) &&
         detail::holds_one_of(adhesion, detail::FixedAdhesions<T>{}) &&
         detail::holds_one_of(sliding, detail::FixedSlidings<T>{}) &&
         detail::holds_one_of(sinter, detail::FixedSinters<T>{}) &&
         (torques_off || torques_linear);
}

template <class T>
template <class F>
void ContactModel<T>::with_fixed_slots(F&& f) const {
  using Normals = detail::FixedNormals<T>;
  using Adhesions = detail::FixedAdhesions<T>;
  using Slidings = detail::FixedSlidings<T>;
  using Sinters = detail::FixedSinters<T>;
  auto law_of = [](const auto& n, const auto& a, const auto& m, const auto& r, const auto& t,
                   const auto& si) {
    return FixedSlotLaw<T, std::decay_t<decltype(n)>, std::decay_t<decltype(a)>,
                        std::decay_t<decltype(m)>, std::decay_t<decltype(r)>,
                        std::decay_t<decltype(t)>, std::decay_t<decltype(si)>>{n, a, m, r, t, si};
  };
  if (!has_compiled_form()) {
    // Any other combination: the run-time slots, as evaluate().
    with_run_time_slots(std::forward<F>(f));
    return;
  }
  const bool torques_off = rolling.index() == 0 && torsion.index() == 0;
  detail::with_held(normal, Normals{}, [&](const auto& n) {
    detail::with_held(adhesion, Adhesions{}, [&](const auto& a) {
      detail::with_held(sliding, Slidings{}, [&](const auto& m) {
        detail::with_held(sinter, Sinters{}, [&](const auto& si) {
          if (torques_off)
            f(law_of(n, a, m, NoTorque<T>{}, NoTorque<T>{}, si));
          else
            f(law_of(n, a, m, std::get<LinearRolling<T>>(rolling),
                     std::get<LinearTorsion<T>>(torsion), si));
        });
      });
    });
  });
}

template <class T>
template <class F>
void ContactModel<T>::with_run_time_slots(F&& f) const {
  f(FixedSlotLaw<T, NormalSlot<T>, AdhesionSlot<T>, SlidingSlot<T>, RollingSlot<T>,
                 TorsionSlot<T>, SinterSlot<T>>{normal, adhesion, sliding, rolling, torsion,
                                                  sinter});
}

template <class T>
template <class U>
ContactModel<U> ContactModel<T>::cast() const {
  ContactModel<U> out;
  auto convert = [](const auto& slot, auto& target) {
    std::visit([&](const auto& model) { target = cast_model<U>(model); }, slot);
  };
  convert(normal, out.normal);
  convert(adhesion, out.adhesion);
  convert(sliding, out.sliding);
  convert(rolling, out.rolling);
  convert(torsion, out.torsion);
  convert(sinter, out.sinter);
  return out;
}

// The slot names of parameter files, in file order.
inline constexpr std::array<std::string_view, 6> kSlotNames{"normal",  "adhesion", "sliding",
                                                            "rolling", "torsion",  "sinter"};

// Builds the sub-model `model_name` of `slot` from the values a file gave for it.
// The SI unit of the number parameter `parameter` of sub-model `model_name` of `slot`; empty
// when the slot, the sub-model or such a number parameter does not exist.
std::string_view number_parameter_unit(std::string_view slot, std::string_view model_name,
                                       std::string_view parameter);

void set_slot(ContactModel<double>& model, std::string_view slot, std::string_view model_name,
              const NamedValues& values);

// The model's sub-model names and parameters, slot by slot, as a parameter file would state them.
struct SlotDescription {
  std::string slot;
  std::string model;
  std::vector<std::pair<std::string, double>> numbers;  // SI values
  std::vector<std::pair<std::string, std::string>> choices;
  std::vector<std::string> units;  // one per number
};
std::vector<SlotDescription> describe(const ContactModel<double>& model);

}  // namespace contactcal
