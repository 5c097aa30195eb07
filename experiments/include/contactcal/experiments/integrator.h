// The two-body integrator: spheres with 6 degrees of freedom against planes (substrate, flat
// indenter, rail walls) or each other, advanced with velocity Verlet.
//
//   TwoBodySystem<double> system;
//   std::size_t ball = system.add_sphere(Sphere<double>::from(particle, position, velocity));
//   std::size_t floor = system.add_plane(Plane<double>::fixed(origin, up));
//   system.add_contact(ball, floor, /*with_plane=*/true, parameters.particle_wall());
//   system.set_time_step(system.collision_time_step(impact_speed));
//   while (...) system.step();
//
// All forces come from ContactModel::evaluate (contact/); the integrator only moves bodies.
// A plane is either displacement-controlled (a prescribed velocity as a function of time) or
// load-controlled along its normal (a servo body of given mass pushed by a prescribed load).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "contactcal/contact/contact_model.h"
#include "contactcal/contact/parameter_set.h"
#include <Eigen/Dense>

namespace contactcal {

template <class T>
struct Sphere {
  T radius{};
  T mass{};
  T moment_of_inertia{};  // solid sphere (2/5) m r^2
  Vec3<T> position = Vec3<T>::Zero();
  Vec3<T> velocity = Vec3<T>::Zero();
  Vec3<T> spin = Vec3<T>::Zero();  // angular velocity [rad/s]
  Vec3<T> rotation = Vec3<T>::Zero();  // integrated angle vector (small rotations; for output) [rad]
  bool free = true;  // a fixed sphere keeps its velocity and spin
  Vec3<T> force = Vec3<T>::Zero();   // last total force [N]
  Vec3<T> torque = Vec3<T>::Zero();  // last total torque [N m]
  Vec3<T> half_step_velocity = Vec3<T>::Zero();  // scratch of the integrator
  Vec3<T> half_step_spin = Vec3<T>::Zero();

  static Sphere from(const Particle& particle, const Vec3<T>& position,
                     const Vec3<T>& velocity = Vec3<T>::Zero()) {
    Sphere s;
    s.radius = T(particle.radius);
    s.mass = T(particle.mass());
    s.moment_of_inertia = T(particle.moment_of_inertia());
    s.position = position;
    s.velocity = velocity;
    return s;
  }
};

template <class T>
struct Plane {
  Vec3<T> point = Vec3<T>::Zero();
  Vec3<T> normal = Vec3<T>::UnitZ();  // outward unit normal, towards the spheres
  Vec3<T> velocity = Vec3<T>::Zero();
  // Displacement control: velocity(t) [m/s]; empty: the plane keeps its velocity.
  std::function<Vec3<double>(double)> prescribed_velocity;
  // Load control along the normal: the plane moves along n so that the spheres push back with
  // `load(t)` [N] (compressive > 0). Its servo mass [kg] and damping [N s/m] set how fast.
  std::function<double(double)> load;
  T servo_mass{0.0};
  T servo_damping{0.0};
  Vec3<T> force = Vec3<T>::Zero();  // last force the spheres exert on the plane [N]

  static Plane fixed(const Vec3<T>& point, const Vec3<T>& normal) {
    Plane p;
    p.point = point;
    p.normal = normal.normalized();
    return p;
  }
};

template <class T>
struct Contact {
  std::size_t sphere = 0;           // body i
  std::size_t counterpart = 0;      // a sphere or a plane index
  bool with_plane = false;
  ContactModel<T> model;
  ContactState<T> state;
  ContactForces<T> last;            // the last evaluation
  ContactGeometry<T> geometry;      // at the last evaluation
  ContactKinematics<T> kinematics;  // at the last evaluation
};

template <class T>
class TwoBodySystem {
 public:
  std::size_t add_sphere(const Sphere<T>& sphere) {
    spheres_.push_back(sphere);
    return spheres_.size() - 1;
  }
  std::size_t add_plane(const Plane<T>& plane) {
    planes_.push_back(plane);
    return planes_.size() - 1;
  }
  // A contact between sphere i and plane p (with_plane) or sphere j.
  std::size_t add_contact(std::size_t sphere, std::size_t counterpart, bool with_plane,
                          const ContactModel<T>& model) {
    contacts_.push_back({sphere, counterpart, with_plane, model, {}, {}, {}, {}});
    return contacts_.size() - 1;
  }

  void set_gravity(const Vec3<T>& g) { gravity_ = g; }
  void set_temperature(std::function<double(double)> temperature) {
    temperature_ = std::move(temperature);
  }
  void set_time_step(double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw InputError("time step = " + std::to_string(dt) + " s: expected a finite value > 0");
    dt_ = dt;
  }
  double time_step() const { return dt_; }
  double time() const { return time_; }

  // Shortest collision time over the contacts [s] at `impact_speed` (Hertz needs a speed).
  double collision_time(double impact_speed) const;
  // The time-step rule: t_c / divisions, t_c/50 by default. Warns (see warnings()) above t_c/10.
  double collision_time_step(double impact_speed, double divisions = 50.0);
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Evaluates every contact at the current positions without advancing the time.
  void compute_forces() { compute_forces(0.0); }
  // Dynamic step: velocity Verlet with the mass of every body (impacts, real time).
  void step();
  // Quasi-static step (double only): inertia is dropped. The drivers advance by dt; then every
  // free sphere and every load-controlled plane moves to where the forces on it balance (Newton on
  // the contact forces, history updated once with the converged increment). Velocities are the
  // increments over dt, so dashpots and the sinter law see real rates. Returns the Newton
  // iterations; throws Error when no equilibrium is found (an unsupported body).
  int quasi_static_step();

  std::vector<Sphere<T>>& spheres() { return spheres_; }
  std::vector<Plane<T>>& planes() { return planes_; }
  std::vector<Contact<T>>& contacts() { return contacts_; }
  const std::vector<Sphere<T>>& spheres() const { return spheres_; }
  const std::vector<Plane<T>>& planes() const { return planes_; }
  const std::vector<Contact<T>>& contacts() const { return contacts_; }

  // Total kinetic energy of the free spheres [J].
  T kinetic_energy() const {
    T energy(0.0);
    for (const auto& s : spheres_)
      if (s.free)
        energy += 0.5 * s.mass * s.velocity.squaredNorm() +
                  0.5 * s.moment_of_inertia * s.spin.squaredNorm();
    return energy;
  }

 private:
  void compute_forces(double history_dt);
  void check_finite() const;

  std::vector<Sphere<T>> spheres_;
  std::vector<Plane<T>> planes_;
  std::vector<Contact<T>> contacts_;
  Vec3<T> gravity_ = Vec3<T>::Zero();
  std::function<double(double)> temperature_;
  std::vector<std::string> warnings_;
  double dt_ = 0.0;
  double time_ = 0.0;
  bool forces_ready_ = false;
  Eigen::VectorXd last_increment_;  // converged unknowns of the last quasi-static step
  double largest_force_scale_ = 0.0;  // of all quasi-static steps so far [N]
  double pseudo_stiffness_ = 0.0;     // sigma of the pseudo-transient continuation [N/m]
  bool use_half_step_ = false;        // springs advance with the half-step velocities
};

template <class T>
double TwoBodySystem<T>::collision_time(double impact_speed) const {
  double shortest = kInfinity;
  for (const auto& c : contacts_) {
    const auto& si = spheres_[c.sphere];
    double mass = value_of(si.mass), reduced_radius = value_of(si.radius);
    if (!c.with_plane) {
      const auto& sj = spheres_[c.counterpart];
      const double mj = value_of(sj.mass);
      if (sj.free) mass = mass * mj / (mass + mj);
      reduced_radius = reduced_radius * value_of(sj.radius) / (reduced_radius + value_of(sj.radius));
    }
    shortest = std::min(shortest, c.model.collision_time(mass, reduced_radius, impact_speed));
  }
  return shortest;
}

template <class T>
double TwoBodySystem<T>::collision_time_step(double impact_speed, double divisions) {
  const double tc = collision_time(impact_speed);
  if (!std::isfinite(tc))
    throw InputError("the collision time is not finite (overdamped contact or no contact): "
                     "give the time step explicitly");
  if (divisions < 10.0)
    warnings_.push_back("time step t_c/" + std::to_string(divisions) +
                        " is above t_c/10: the collision is resolved by fewer than 10 steps and "
                        "forces and restitution will be inaccurate");
  set_time_step(tc / divisions);
  return dt_;
}

template <class T>
void TwoBodySystem<T>::compute_forces(double history_dt) {
  for (auto& s : spheres_) {
    s.force = s.mass * gravity_;
    s.torque.setZero();
  }
  for (auto& p : planes_) p.force.setZero();
  const double temperature = temperature_ ? temperature_(time_) : 293.15;
  for (auto& c : contacts_) {
    auto& si = spheres_[c.sphere];
    if (c.with_plane) {
      auto& plane = planes_[c.counterpart];
      c.geometry = sphere_wall_geometry(si.position, si.radius, si.mass, plane.point, plane.normal);
      const Vec3<T> no_spin = Vec3<T>::Zero();
      c.kinematics = contact_kinematics(c.geometry, si.velocity, si.spin, plane.velocity, no_spin);
      const auto moved = contact_kinematics(c.geometry, si.half_step_velocity, si.half_step_spin,
                                            plane.velocity, no_spin);
      c.last = c.model.evaluate(c.geometry, c.kinematics, c.state, history_dt, temperature,
                                use_half_step_ ? &moved : nullptr);
      si.force += c.last.force_on_i;
      si.torque += c.last.torque_on_i;
      plane.force -= c.last.force_on_i;
    } else {
      auto& sj = spheres_[c.counterpart];
      c.geometry =
          sphere_sphere_geometry(si.position, si.radius, si.mass, sj.position, sj.radius, sj.mass);
      if (!sj.free) c.geometry.effective_mass = si.mass;
      c.kinematics = contact_kinematics(c.geometry, si.velocity, si.spin, sj.velocity, sj.spin);
      const auto moved = contact_kinematics(c.geometry, si.half_step_velocity, si.half_step_spin,
                                            sj.half_step_velocity, sj.half_step_spin);
      c.last = c.model.evaluate(c.geometry, c.kinematics, c.state, history_dt, temperature,
                                use_half_step_ ? &moved : nullptr);
      si.force += c.last.force_on_i;
      si.torque += c.last.torque_on_i;
      sj.force -= c.last.force_on_i;
      sj.torque += c.last.torque_on_j;
    }
  }
  forces_ready_ = true;
}

template <class T>
void TwoBodySystem<T>::check_finite() const {
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const auto& s = spheres_[i];
    if (!std::isfinite(value_of(s.position.squaredNorm())) ||
        !std::isfinite(value_of(s.velocity.squaredNorm())))
      throw Error("simulation became unstable at t = " + std::to_string(time_) + " s: sphere " +
                  std::to_string(i) +
                  " has a non-finite position or velocity; reduce the time step or the stiffness");
  }
  for (const auto& c : contacts_)
    if (value_of(c.geometry.overlap) > value_of(spheres_[c.sphere].radius))
      throw Error("simulation became unstable at t = " + std::to_string(time_) +
                  " s: overlap exceeds the particle radius; reduce the time step or raise the "
                  "stiffness");
}

// Velocity Verlet (Allen & Tildesley 1987): half kick, drift, forces at the new positions, half
// kick. Velocity-dependent forces see a predicted full-step velocity (see below).
template <class T>
void TwoBodySystem<T>::step() {
  if (!(dt_ > 0.0)) throw Error("TwoBodySystem::step: no time step set");
  if (!forces_ready_) compute_forces(0.0);
  const double half = 0.5 * dt_;
  for (auto& s : spheres_) {
    if (!s.free) continue;
    s.velocity += (half / s.mass) * s.force;
    s.spin += (half / s.moment_of_inertia) * s.torque;
  }
  for (auto& p : planes_) {
    if (p.load) {
      // Servo along n: M a = load - (force of the spheres on the plane) . n - C v_n
      const T normal_speed = p.velocity.dot(p.normal);
      const T push = T(p.load(time_)) + p.force.dot(p.normal) - p.servo_damping * normal_speed;
      p.velocity += ((half / p.servo_mass) * push) * p.normal;
    }
  }
  for (auto& s : spheres_) {
    s.position += dt_ * s.velocity;
    s.rotation += dt_ * s.spin;
  }
  const double next_time = time_ + dt_;
  for (auto& p : planes_) {
    if (p.prescribed_velocity) {
      const Vec3<double> v = p.prescribed_velocity(time_ + half);
      Vec3<T> tangential = v.cast<T>();
      if (p.load) {
        // Load control keeps its normal motion; the prescription moves it sideways only.
        tangential -= tangential.dot(p.normal) * p.normal;
        p.velocity = tangential + p.velocity.dot(p.normal) * p.normal;
      } else {
        p.velocity = tangential;
      }
    }
    p.point += dt_ * p.velocity;
  }
  time_ = next_time;
  // Dashpots need the velocity at t + dt, not the half-step one (which would make the restitution
  // wrong at first order in dt): evaluate the contacts with the predictor v + dt/2 a(t).
  for (auto& s : spheres_) {
    s.half_step_velocity = s.velocity;
    s.half_step_spin = s.spin;
    if (!s.free) continue;
    s.velocity += (half / s.mass) * s.force;
    s.spin += (half / s.moment_of_inertia) * s.torque;
  }
  // The springs advance by the displacement of this step, i.e. the half-step velocities.
  use_half_step_ = true;
  compute_forces(dt_);
  use_half_step_ = false;
  for (auto& s : spheres_) {
    s.velocity = s.half_step_velocity;
    s.spin = s.half_step_spin;
  }
  for (auto& s : spheres_) {
    if (!s.free) continue;
    s.velocity += (half / s.mass) * s.force;
    s.spin += (half / s.moment_of_inertia) * s.torque;
  }
  for (auto& p : planes_) {
    if (p.load) {
      const T normal_speed = p.velocity.dot(p.normal);
      const T push = T(p.load(time_)) + p.force.dot(p.normal) - p.servo_damping * normal_speed;
      p.velocity += ((half / p.servo_mass) * push) * p.normal;
    }
  }
  check_finite();
}

// Quasi-static step. Unknowns: per free sphere its displacement and r times its rotation increment
// (both in m), per load-controlled plane its displacement along its normal. Residuals: per free
// sphere the force and torque / r on it, per load-controlled plane load + (force on it) . n, all in
// N. The stiffness is by forward differences (the yield laws are piecewise smooth) and the solve
// is pseudo-transient continuation (see below). The previous step's increment is the predictor.
template <class T>
int TwoBodySystem<T>::quasi_static_step() {
  static_assert(std::is_same_v<T, double>, "the quasi-static step is for double only");
  if (!(dt_ > 0.0)) throw Error("TwoBodySystem::quasi_static_step: no time step set");
  const std::vector<Sphere<T>> saved_spheres = spheres_;
  const std::vector<Plane<T>> saved_planes = planes_;
  std::vector<ContactState<T>> saved_states;
  saved_states.reserve(contacts_.size());
  for (const auto& c : contacts_) saved_states.push_back(c.state);
  const double start_time = time_;
  const double mid_time = start_time + 0.5 * dt_;
  time_ = start_time + dt_;

  // Driver increments of the planes over this step.
  std::vector<Vec3<T>> drive(planes_.size(), Vec3<T>::Zero());
  for (std::size_t p = 0; p < planes_.size(); ++p) {
    const auto& plane = planes_[p];
    Vec3<T> v = plane.prescribed_velocity ? Vec3<T>(plane.prescribed_velocity(mid_time)) : plane.velocity;
    if (plane.load) v -= v.dot(plane.normal) * plane.normal;
    drive[p] = dt_ * v;
  }
  std::vector<std::size_t> free_spheres, loaded_planes;
  double length_scale = kInfinity;
  for (std::size_t i = 0; i < spheres_.size(); ++i)
    if (spheres_[i].free) {
      free_spheres.push_back(i);
      length_scale = std::min(length_scale, value_of(spheres_[i].radius));
    }
  for (std::size_t p = 0; p < planes_.size(); ++p)
    if (planes_[p].load) loaded_planes.push_back(p);
  if (!std::isfinite(length_scale))
    for (const auto& s : spheres_) length_scale = std::min(length_scale, value_of(s.radius));
  if (!std::isfinite(length_scale)) length_scale = 1e-6;
  const int n = static_cast<int>(6 * free_spheres.size() + loaded_planes.size());

  double force_scale = 0.0;
  // Places the bodies at the trial increments u, restores the history and evaluates the contacts.
  auto residual = [&](const Eigen::VectorXd& u) {
    spheres_ = saved_spheres;
    for (std::size_t p = 0; p < planes_.size(); ++p) {
      planes_[p].point = saved_planes[p].point + drive[p];
      planes_[p].velocity = drive[p] / dt_;
    }
    for (std::size_t c = 0; c < contacts_.size(); ++c) contacts_[c].state = saved_states[c];
    int k = 0;
    for (const std::size_t i : free_spheres) {
      auto& s = spheres_[i];
      const Vec3<T> shift = u.segment<3>(k);
      const Vec3<T> turn = u.segment<3>(k + 3) / value_of(s.radius);
      s.position += shift;
      s.rotation += turn;
      s.velocity = shift / dt_;
      s.spin = turn / dt_;
      k += 6;
    }
    for (const std::size_t p : loaded_planes) {
      planes_[p].point += u[k] * planes_[p].normal;
      planes_[p].velocity += (u[k] / dt_) * planes_[p].normal;
      ++k;
    }
    compute_forces(dt_);
    Eigen::VectorXd r(n);
    k = 0;
    force_scale = 0.0;
    for (const std::size_t i : free_spheres) {
      const auto& s = spheres_[i];
      r.segment<3>(k) = s.force;
      r.segment<3>(k + 3) = s.torque / value_of(s.radius);
      force_scale = std::max(force_scale, value_of(s.mass) * gravity_.norm());
      k += 6;
    }
    for (const std::size_t p : loaded_planes) {
      const double load = planes_[p].load(time_);
      r[k++] = load + planes_[p].force.dot(planes_[p].normal);
      force_scale = std::max(force_scale, std::abs(load));
    }
    for (const auto& c : contacts_)
      force_scale = std::max({force_scale, std::abs(c.last.repulsion), std::abs(c.last.adhesion)});
    return r;
  };

  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  if (last_increment_.size() == n) u = last_increment_;
  Eigen::VectorXd r = residual(u);
  const double tolerance = 1e-10;
  const double step_limit = 0.05 * length_scale;
  const double h = 1e-8 * length_scale;
  // Relative to the largest force of the run, so that a load ramped back to zero converges.
  auto converged = [&](const Eigen::VectorXd& res) {
    largest_force_scale_ = std::max(largest_force_scale_, force_scale);
    return res.size() == 0 ||
           res.lpNorm<Eigen::Infinity>() <= tolerance * std::max(force_scale, largest_force_scale_);
  };
  // The step t delta, t in (0, 1], of the smallest residual met in a bisection on
  // g(t) = r(u + t delta) . delta, which falls from g(0) > 0 to g(1) < 0; `trial` holds its residual.
  auto bisect_stick_window = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& delta,
                                 Eigen::VectorXd& trial) {
    double low = 0.0, high = 1.0, best_t = 1.0, best = trial.norm();
    for (int k = 0; k < 60; ++k) {
      const double t = 0.5 * (low + high);
      const Eigen::VectorXd at_t = residual(Eigen::VectorXd(from + t * delta));
      if (at_t.norm() < best) {
        best = at_t.norm();
        best_t = t;
        trial = at_t;
        if (converged(at_t)) break;
      }
      (at_t.dot(delta) > 0.0 ? low : high) = t;
    }
    return Eigen::VectorXd(best_t * delta);
  };
  // Pseudo-transient continuation (Kelley & Keyes 1998, SIAM J. Numer. Anal. 35:508): solve
  // (K + sigma I) du = r with the stiffness K = -dr/du. A large sigma moves each body a little
  // along the force on it (overdamped relaxation), which is safe where a contact has no stiffness
  // yet (Hertz at zero overlap, a flat adhesive plateau); sigma shrinks as steps succeed,
  // recovering Newton's convergence near the solution.
  if (!(pseudo_stiffness_ > 0.0))
    pseudo_stiffness_ = std::max(largest_force_scale_, force_scale) / (1e-4 * length_scale);
  double sigma = pseudo_stiffness_;
  int iteration = 0;
  Eigen::MatrixXd stiffness(n, n);
  // Set once a step lowers the residual by less than a thousandth of itself (see below).
  bool stalled = false;
  double previous_stiffness = 0.0;  // the largest diagonal stiffness of the last iteration [N/m]
  for (; !converged(r); ++iteration) {
    if (iteration == 300)
      throw Error("no quasi-static equilibrium at t = " + detail::format_number(time_) +
                  " s (largest force imbalance " +
                  detail::format_number(r.lpNorm<Eigen::Infinity>()) + " N against forces of " +
                  detail::format_number(force_scale) + " N after 300 iterations): a body is "
                  "unsupported, or the load exceeds what the contacts can carry; check the load "
                  "and that every free particle touches something");
    // One-sided differences towards the force on each unknown, the side the body will move to
    // (at a contact's opening kink the other side has the adhesive tail's negative stiffness).
    // Once the residual asks for a move far below the difference step, the step shrinks with it
    // (to a hundredth of the move, down to 1e-14 of the particle size): a yield kink inside a
    // difference step much longer than the Newton step gave a slope the step did not see (the
    // rail at 80 degrees stalled at 1e-8 of the forces).
    const double step_h =
        iteration == 0 || !(previous_stiffness > 0.0)
            ? h
            : std::clamp(1e-2 * r.lpNorm<Eigen::Infinity>() / previous_stiffness,
                         1e-14 * length_scale, h);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd trial = u;
      const double signed_h = r[j] < 0.0 ? -step_h : step_h;
      trial[j] += signed_h;
      stiffness.col(j) = (r - residual(trial)) / signed_h;
    }
    const double largest_stiffness = stiffness.diagonal().cwiseAbs().maxCoeff();
    previous_stiffness = largest_stiffness;
    sigma = std::max(sigma, 1e-9 * largest_stiffness);
    // Trust-region control of sigma: a step is taken when the residual falls by at least a tenth
    // of what the linear model predicts (a yield kink inside the step breaks the model: the step
    // shrinks until it stays on one side of it).
    const double residual_before = r.norm();
    bool stepped = false;
    for (int attempt = 0; attempt < 60; ++attempt) {
      Eigen::MatrixXd system_matrix = stiffness;
      system_matrix.diagonal().array() += sigma;
      Eigen::VectorXd delta = system_matrix.colPivHouseholderQr().solve(r);
      const double largest = delta.lpNorm<Eigen::Infinity>();
      if (largest > step_limit) delta *= step_limit / largest;
      Eigen::VectorXd trial_residual = residual(u + delta);
      // A stalled solve swings between two yielded states: a contact sliding at its limit one way
      // and the other, with a narrow stick window between them along a direction in which the
      // stiffness seen on either side is zero (a sliding contact between two rolling ones). No
      // step length of the Newton-Kelley sequence lands in the window; the force along the step
      // changes sign across it, so the window is found by bisection on that component.
      if (stalled && r.dot(delta) > 0.0 && trial_residual.dot(delta) < 0.0)
        delta = bisect_stick_window(u, delta, trial_residual);
      const double predicted = r.norm() - (r - stiffness * delta).norm();
      const double actual = r.norm() - trial_residual.norm();
      if (actual > 0.0 && actual >= 0.1 * predicted) {
        if (actual >= 0.75 * predicted) sigma *= 0.2;
        u += delta;
        r = trial_residual;
        stepped = true;
        break;
      }
      sigma = std::max(4.0 * sigma, 1e-3 * largest_stiffness);
    }
    // No step of the 60 lowered the residual: sigma grew by 4^60 (to 1e40 and on to infinity on
    // the rail at 80 degrees), and every later iteration would take a null step. The next
    // iteration starts again from Newton's end, with its new stiffness (the difference step
    // follows the residual) and the bisection for the stick window (it counts as stalled).
    if (!stepped) {
      sigma = 1e-9 * largest_stiffness;
      stalled = true;
    }
    r = residual(u);
    if (r.norm() > (1.0 - 1e-3) * residual_before) stalled = true;
  }
  pseudo_stiffness_ = sigma;
  last_increment_ = u;
  forces_ready_ = true;
  check_finite();
  return iteration;
}

// Compiled once, in src/integrator.cpp: every protocol uses the double system, and each of their
// files compiling it (with the flattened contact law inside) again took 10-15 s of the build.
extern template class TwoBodySystem<double>;

}  // namespace contactcal
