// The history of one contact, carried from step to step by whoever integrates it.
#pragma once

#include "contactcal/contact/scalar.h"

namespace contactcal {

template <class T>
struct ContactState {
  // delta_p: overlap at which the repulsion vanishes (chapter Eq. 8; Luding 2008's delta_0).
  T plastic_overlap{0.0};
  // Largest overlap reached (Luding 2008 form of the plastic law).
  T max_overlap{0.0};
  // Elastic displacements of Eq. 5, kept perpendicular (sliding, rolling) or parallel (torsion)
  // to the normal as the contact rotates.
  Vec3<T> sliding_spring = Vec3<T>::Zero();
  Vec3<T> rolling_spring = Vec3<T>::Zero();
  Vec3<T> torsion_spring = Vec3<T>::Zero();
  // Mindlin-Deresiewicz: tangential force, carried incrementally, and the force at the last
  // reversal of the loading direction (Thornton, Cummins & Cleary 2013).
  Vec3<T> tangential_force = Vec3<T>::Zero();
  Vec3<T> reversal_force = Vec3<T>::Zero();
  // bool for one contact, a lane mask for a pack of contacts (pack.h).
  MaskOf<T> virgin_tangential_loading = true;
  MaskOf<T> sliding_yielded = false;
  MaskOf<T> in_contact = false;  // inside the interaction range at the last evaluation

  // Springs restart at zero when a contact closes again (chapter, after Eq. 5): in the contacts
  // (lanes) where `closing` holds.
  CONTACTCAL_INLINE void reset_springs_where(const MaskOf<T>& closing) {
    if (!any_lane(closing)) return;
    const Vec3<T> zero = Vec3<T>::Zero();
    sliding_spring = choose(closing, zero, sliding_spring);
    rolling_spring = choose(closing, zero, rolling_spring);
    torsion_spring = choose(closing, zero, torsion_spring);
    tangential_force = choose(closing, zero, tangential_force);
    reversal_force = choose(closing, zero, reversal_force);
    virgin_tangential_loading = choose(closing, MaskOf<T>(true), virgin_tangential_loading);
    sliding_yielded = choose(closing, MaskOf<T>(false), sliding_yielded);
  }
  void reset_springs() { reset_springs_where(MaskOf<T>(true)); }
};

}  // namespace contactcal
