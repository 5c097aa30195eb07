#include "contactcal/experiments/protocol_support.h"

#include <algorithm>
#include <limits>

namespace contactcal {

double path_mean(const std::vector<double>& x, const std::vector<double>& y, double low,
                 double high) {
  double integral = 0.0, length = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    double x0 = x[k - 1], x1 = x[k], y0 = y[k - 1], y1 = y[k];
    if (x0 == x1) continue;
    if (x0 > x1) {
      std::swap(x0, x1);
      std::swap(y0, y1);
    }
    const double a = std::max(x0, low), b = std::min(x1, high);
    if (!(b > a)) continue;
    // Linear interpolation of y on [x0, x1] evaluated at the clipped ends.
    auto at = [&](double s) { return y0 + (y1 - y0) * (s - x0) / (x1 - x0); };
    integral += 0.5 * (at(a) + at(b)) * (b - a);
    length += b - a;
  }
  return length > 0.0 ? integral / length : std::numeric_limits<double>::quiet_NaN();
}

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y,
                           std::size_t first, std::size_t last) {
  const double count = static_cast<double>(last - first);
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    mean_x += x[k] / count;
    mean_y += y[k] / count;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    sxy += (x[k] - mean_x) * (y[k] - mean_y);
    sxx += (x[k] - mean_x) * (x[k] - mean_x);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

DissipationRates dissipation_rates(const TwoBodySystem<double>& system) {
  DissipationRates rates;
  for (const auto& c : system.contacts()) {
    if (!c.last.active) continue;
    const auto& si = system.spheres()[c.sphere];
    const Vec3<double> relative_spin =
        c.with_plane ? si.spin : Vec3<double>(si.spin - system.spheres()[c.counterpart].spin);
    rates.sliding -= c.last.sliding_force.dot(c.kinematics.sliding_velocity);
    rates.rolling -= c.last.rolling_torque.dot(relative_spin);
    rates.torsion -= c.last.torsion_torque.dot(relative_spin);
  }
  return rates;
}

void drive_flat_indenter(TwoBodySystem<double>& system, std::size_t indenter,
                         const FlatIndenterSettings& drive, Curve& curve) {
  const int loading_steps = 10;
  const double dt = drive.travel / drive.speed / drive.step_count();
  const double loading_time = loading_steps * dt;
  auto& plane = system.planes()[indenter];
  plane.load = [=](double t) { return drive.normal_load * std::min(1.0, t / loading_time); };
  plane.prescribed_velocity = [=](double t) {
    return Vec3<double>(t > loading_time ? drive.speed : 0.0, 0.0, 0.0);
  };
  system.set_time_step(dt);
  for (int k = 0; k < loading_steps; ++k) system.quasi_static_step();

  const auto c_time = curve.add_column("time", "s");
  const auto c_displacement = curve.add_column("displacement", "m");
  const auto c_lateral = curve.add_column("lateral_force", "N");
  const auto c_sliding = curve.add_column("sliding_share", "N");
  const auto c_rolling = curve.add_column("rolling_share", "N");
  const auto c_torsion = curve.add_column("torsion_share", "N");
  const auto c_x = curve.add_column("particle_x", "m");
  const auto c_spin = curve.add_column("particle_spin_y", "rad/s");
  const double start_x = system.planes()[indenter].point.x();
  std::vector<double> slip(system.contacts().size(), 0.0);
  for (int k = 0; k < drive.step_count(); ++k) {
    system.quasi_static_step();
    const auto& top = system.planes()[indenter];
    const auto rates = dissipation_rates(system);
    for (std::size_t c = 0; c < slip.size(); ++c)
      slip[c] += system.contacts()[c].kinematics.sliding_velocity.norm() * dt;
    curve.columns[c_time].values.push_back(system.time());
    curve.columns[c_displacement].values.push_back(top.point.x() - start_x);
    curve.columns[c_lateral].values.push_back(-top.force.x());
    curve.columns[c_sliding].values.push_back(rates.sliding / drive.speed);
    curve.columns[c_rolling].values.push_back(rates.rolling / drive.speed);
    curve.columns[c_torsion].values.push_back(rates.torsion / drive.speed);
    curve.columns[c_x].values.push_back(system.spheres()[0].position.x());
    curve.columns[c_spin].values.push_back(system.spheres()[0].spin.y());
  }
  const auto& x = curve.columns[c_displacement].values;
  const double low = 0.5 * (1.0 - drive.averaging_fraction) * drive.travel;
  const double high = drive.travel - low;
  auto mean_of = [&](std::size_t column) { return path_mean(x, curve.columns[column].values, low, high); };
  curve.results.push_back({"mean_lateral_force", mean_of(c_lateral), "N",
                           "mean lateral force on the indenter over the central part"});
  curve.results.push_back({"mean_sliding_share", mean_of(c_sliding), "N",
                           "part of it dissipated by sliding"});
  curve.results.push_back({"mean_rolling_share", mean_of(c_rolling), "N",
                           "part of it dissipated by rolling torques"});
  curve.results.push_back({"mean_torsion_share", mean_of(c_torsion), "N",
                           "part of it dissipated by torsion torques"});
  curve.results.push_back({"max_slip_ratio", *std::max_element(slip.begin(), slip.end()) / drive.travel,
                           "1", "largest sliding path at a contact over the indenter travel"});
}

std::string setting_name(const std::string& protocol, const std::string& name) {
  return "protocol." + name + " (" + protocol + ")";
}

std::string time_scaling_note(std::string_view scaling) {
  std::string note = "time scaling: ";
  note.append(scaling);
  return note;
}

}  // namespace contactcal
