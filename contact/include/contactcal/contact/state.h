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
  bool virgin_tangential_loading = true;
  bool sliding_yielded = false;
  bool in_contact = false;  // inside the interaction range at the last evaluation

  // Springs restart at zero when a contact closes again (chapter, after Eq. 5).
  void reset_springs() {
    sliding_spring.setZero();
    rolling_spring.setZero();
    torsion_spring.setZero();
    tangential_force.setZero();
    reversal_force.setZero();
    virgin_tangential_loading = true;
    sliding_yielded = false;
  }
};

}  // namespace contactcal
