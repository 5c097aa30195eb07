#include "contactcal/experiments/friction_loop.h"

#include <algorithm>
#include <cmath>

#include "contactcal/experiments/integrator.h"
#include "contactcal/experiments/protocol_support.h"

namespace contactcal {

namespace {

// The particle glued to the indenter, the surface under load control and moved sideways.
class FrictionRig {
 public:
  FrictionRig(const ParameterSet& parameters, const FrictionLoopConfig& config) : config_(config) {
    parameters.particle.check("particle");
    if (config.central_length > config.track_length)
      throw InputError("protocol.central_length = " + detail::format_number(config.central_length) +
                       " m must not exceed protocol.track_length = " +
                       detail::format_number(config.track_length) + " m");
    const double radius = parameters.particle.radius;
    Sphere<double> particle =
        Sphere<double>::from(parameters.particle, Vec3<double>(0.0, 0.0, radius));
    particle.free = false;
    const std::size_t i = system_.add_sphere(particle);
    Plane<double> surface = Plane<double>::fixed(Vec3<double>::Zero(), Vec3<double>::UnitZ());
    // The particle moves +x relative to the surface on a forward pass: the surface moves -x.
    surface.prescribed_velocity = [this](double) {
      return Vec3<double>(-direction_ * config_.speed, 0.0, 0.0);
    };
    loading_time_ = kLoadingSteps * config.step_length / config.speed;
    surface.load = [this](double t) {
      return config_.normal_load * std::min(1.0, t / loading_time_);
    };
    plane_ = system_.add_plane(surface);
    system_.add_contact(i, plane_, true, parameters.particle_wall());
    system_.set_time_step(config.step_length / config.speed);
    for (int k = 0; k < kLoadingSteps; ++k) system_.quasi_static_step();
  }

  // Moves the particle by `length` (> 0) in `direction` (+1 forward, -1 backward). After a change
  // of direction the steps restart at step_length / 1000 and grow by 5% per step. Calls
  // `on_step` after every step.
  template <class OnStep>
  void move(double direction, double length, OnStep on_step) {
    if (direction != direction_) step_ = config_.step_length / 1000.0;
    direction_ = direction;
    double travelled = 0.0;
    while (travelled < length * (1.0 - 1e-12)) {
      const double piece = std::min(step_, length - travelled);
      system_.set_time_step(piece / config_.speed);
      system_.quasi_static_step();
      travelled += piece;
      on_step();
      step_ = std::min(1.05 * step_, config_.step_length);
    }
  }

  double time() const { return system_.time(); }
  double displacement() const { return -system_.planes()[plane_].point.x(); }
  // What the indenter applies along x (> 0 when pushing forwards).
  double lateral_force() const { return system_.planes()[plane_].force.x(); }
  double normal_load() const { return system_.contacts().front().last.normal_force; }
  double contact_radius() const { return system_.contacts().front().geometry.contact_radius(); }

 private:
  static constexpr int kLoadingSteps = 20;
  FrictionLoopConfig config_;
  TwoBodySystem<double> system_;
  std::size_t plane_ = 0;
  double direction_ = 0.0;
  double step_ = 0.0;
  double loading_time_ = 0.0;
};

}  // namespace

std::vector<double> friction_loop_along(const ParameterSet& parameters,
                                        const FrictionLoopConfig& config,
                                        const std::vector<double>& path) {
  FrictionRig rig(parameters, config);
  std::vector<double> lateral;
  lateral.reserve(path.size());
  for (const double target : path) {
    const double gap = target - rig.displacement();
    if (gap != 0.0) rig.move(gap > 0.0 ? 1.0 : -1.0, std::abs(gap), [] {});
    lateral.push_back(rig.lateral_force());
  }
  return lateral;
}

Curve simulate_friction_loop(const ParameterSet& parameters, const FrictionLoopConfig& config) {
  FrictionRig rig(parameters, config);
  Curve curve;
  curve.protocol = "friction_loop";
  curve.notes.push_back(time_scaling_note(kFrictionLoopScaling));
  const auto c_time = curve.add_column("time", "s");
  const auto c_displacement = curve.add_column("displacement", "m");
  const auto c_lateral = curve.add_column("lateral_force", "N");
  const auto c_normal = curve.add_column("normal_load", "N");
  const auto c_pass = curve.add_column("pass", "1");
  int pass = 0;
  auto record = [&]() {
    curve.columns[c_time].values.push_back(rig.time());
    curve.columns[c_displacement].values.push_back(rig.displacement());
    curve.columns[c_lateral].values.push_back(rig.lateral_force());
    curve.columns[c_normal].values.push_back(rig.normal_load());
    curve.columns[c_pass].values.push_back(pass);
  };
  record();
  std::vector<std::size_t> pass_start;
  const int passes = 2 * static_cast<int>(std::lround(config.cycles));
  for (pass = 1; pass <= passes; ++pass) {
    pass_start.push_back(curve.rows() - 1);  // the reversal point belongs to both passes
    rig.move(pass % 2 == 1 ? 1.0 : -1.0, config.track_length, record);
  }
  pass_start.push_back(curve.rows());

  const auto& x = curve.columns[c_displacement].values;
  const auto& f = curve.columns[c_lateral].values;
  auto pass_slice = [&](int which, std::vector<double>& px, std::vector<double>& pf) {
    const std::size_t a = pass_start[which - 1], b = std::min(pass_start[which] + 1, x.size());
    px.assign(x.begin() + a, x.begin() + b);
    pf.assign(f.begin() + a, f.begin() + b);
  };
  // The chapter's reduction on the last cycle.
  std::vector<double> fx, ff, bx, bf;
  pass_slice(passes - 1, fx, ff);
  pass_slice(passes, bx, bf);
  const double middle = 0.5 * config.track_length;
  const double low = middle - 0.5 * config.central_length, high = middle + 0.5 * config.central_length;
  const double forward_mean = path_mean(fx, ff, low, high);
  const double backward_mean = path_mean(bx, bf, low, high);
  const double reduced = 0.5 * (forward_mean - backward_mean);
  // Slope after the last forward -> backward reversal: the points until the force has moved by
  // 20% of the way from the reversal force to minus itself (the elastic part of a Coulomb loop).
  const double reversal_force = bf.front();
  std::size_t last = 1;
  while (last < bf.size() && std::abs(bf[last] - reversal_force) <= 0.4 * std::abs(reversal_force))
    ++last;
  const double slope = last >= 3 ? least_squares_slope(bx, bf, 0, last) : NAN;
  const double contact_radius = rig.contact_radius();
  curve.results.push_back({"reduced_lateral_force", reduced, "N",
                           "half the forward-backward difference over the central part"});
  curve.results.push_back({"forward_lateral_force", forward_mean, "N",
                           "mean forward lateral force over the central part"});
  curve.results.push_back({"backward_lateral_force", backward_mean, "N",
                           "mean backward lateral force over the central part"});
  curve.results.push_back({"reversal_slope", slope, "N/m",
                           "slope of lateral force vs displacement after the last reversal"});
  curve.results.push_back({"contact_radius", contact_radius, "m", "a = sqrt(R* delta) at the load"});
  // Eq. 12 read backwards: G* = k^l / (8 a)
  curve.results.push_back({"shear_modulus_from_slope", slope / (8.0 * contact_radius), "Pa",
                           "reversal_slope / (8 a)"});
  return curve;
}

}  // namespace contactcal
