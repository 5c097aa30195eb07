#include "contactcal/fit/least_squares.h"

#include <glog/logging.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "contactcal/contact/error.h"
#include "contactcal/contact/parameters.h"
#include "contactcal/data/units.h"

namespace contactcal {

void silence_solver_logging(const char* program) {
  google::InitGoogleLogging(program);
  FLAGS_minloglevel = 3;  // fatal only
}

double FitResult::value(const std::string& name) const {
  for (std::size_t k = 0; k < parameters.size(); ++k)
    if (parameters[k].name == name) return values[static_cast<int>(k)];
  throw Error("fit " + model + " has no parameter " + name);
}

double FitResult::stderr_of(const std::string& name) const {
  for (std::size_t k = 0; k < parameters.size(); ++k)
    if (parameters[k].name == name) return stderrs[static_cast<int>(k)];
  throw Error("fit " + model + " has no parameter " + name);
}

FitProblem::FitProblem(std::string model, std::vector<FitParameter> parameters,
                       std::size_t n_points, std::vector<double> sigma)
    : model_(std::move(model)), parameters_(std::move(parameters)), n_points_(n_points),
      sigma_(std::move(sigma)) {
  // Without sigmas the scatter is estimated from the residuals and needs n > p; with known
  // sigmas n = p still gives a covariance.
  const bool enough = sigma_.empty() ? n_points_ > parameters_.size() : n_points_ >= parameters_.size();
  if (!enough)
    throw InputError(model_ + ": " + std::to_string(n_points_) + " data points for " +
                     std::to_string(parameters_.size()) + " parameters: expected " +
                     (sigma_.empty() ? "more points than parameters" : "at least as many points"));
  if (!sigma_.empty() && sigma_.size() != n_points_)
    throw std::logic_error("FitProblem: one sigma per point");
  for (const auto& p : parameters_) {
    const double scale = std::abs(p.initial) > 0.0 ? std::abs(p.initial) : 1.0;
    scales_.push_back(scale);
    scaled_.push_back(p.initial / scale);
  }
}

RobustLoss robust_loss_named(const std::string& name, const std::string& where) {
  if (name == "huber") return RobustLoss::huber;
  if (name == "cauchy") return RobustLoss::cauchy;
  if (name != "none")
    throw InputError(where + ": expected none, huber or cauchy, found \"" + name + "\"");
  return RobustLoss::none;
}

FitResult FitProblem::solve(const FitOptions& options) {
  const int n = static_cast<int>(parameters_.size());
  // The user's bounds and start replace the model's (names this problem lacks are for another
  // part of a side-by-side fit; fit_model checks that every name exists somewhere).
  for (int k = 0; k < n; ++k) {
    auto& p = parameters_[static_cast<std::size_t>(k)];
    if (const auto b = options.bounds.find(p.name); b != options.bounds.end()) {
      if (!(b->second.first < b->second.second))
        throw InputError("bounds of " + p.name + ": expected LOW < HIGH, found " +
                         detail::format_number(b->second.first) + " and " +
                         detail::format_number(b->second.second) + unit_suffix(p.unit));
      p.lower = b->second.first;
      p.upper = b->second.second;
    }
    if (const auto s = options.start.find(p.name); s != options.start.end()) p.initial = s->second;
    if (!(p.initial >= p.lower && p.initial <= p.upper)) {
      if (options.start.count(p.name))
        throw InputError("start of " + p.name + " = " + detail::format_number(p.initial) +
                         unit_suffix(p.unit) + ": expected a value within its bounds [" +
                         detail::format_number(p.lower) + ", " + detail::format_number(p.upper) +
                         "]");
      p.initial = std::clamp(p.initial, p.lower, p.upper);  // the model's start, moved inside
    }
    scaled_[static_cast<std::size_t>(k)] = p.initial / scales_[static_cast<std::size_t>(k)];
  }
  // Unweighted data: residuals in units of their starting rms, so that the solver's tolerances
  // mean the same for a neck radius in metres as for a friction coefficient. Weighted residuals
  // are already in units of sigma.
  double unit = 1.0;
  if (sigma_.empty()) {
    double sum = 0.0;
    std::size_t count = 0;
    const double* at[] = {scaled_.data()};
    for (auto& [cost, residuals] : pending_) {
      std::vector<double> r(residuals);
      if (!cost->Evaluate(at, r.data(), nullptr)) continue;
      for (const double v : r) sum += v * v;
      count += residuals;
    }
    const double rms = count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
    if (rms > 0.0 && std::isfinite(rms)) unit = 1.0 / rms;
  }
  *unit_ = unit;
  ceres::Problem problem;
  // A robust loss acts per point; for a replay block the whole curve is one block. Each block's
  // loss sits in a wrapper, empty (least squares) until its scale is known.
  const bool robust = options.loss != RobustLoss::none;
  if (robust && kind_ == 2)
    throw InputError(model_ +
                     ": a replay fit takes its whole curve as one residual, on which a "
                     "robust loss changes nothing: leave out --loss");
  std::vector<ceres::LossFunctionWrapper*> losses;
  for (auto& [cost, count] : pending_) {
    ceres::LossFunctionWrapper* loss = nullptr;
    if (robust)
      losses.push_back(loss = new ceres::LossFunctionWrapper(nullptr, ceres::TAKE_OWNERSHIP));
    problem.AddResidualBlock(cost.release(), loss, scaled_.data());
  }
  pending_.clear();
  for (int k = 0; k < n; ++k) {
    const auto& p = parameters_[static_cast<std::size_t>(k)];
    if (std::isfinite(p.lower)) problem.SetParameterLowerBound(scaled_.data(), k, p.lower / scales_[k]);
    if (std::isfinite(p.upper)) problem.SetParameterUpperBound(scaled_.data(), k, p.upper / scales_[k]);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  // The loss's scale in the solver's residual unit: given (in the residual's unit, of sigma when
  // weighted), or c times the robust scatter of the least-squares fit's residuals, from which the
  // robust fit then starts.
  double solver_loss_scale = options.loss_scale * unit;
  const bool scale_from_data = robust && !(options.loss_scale > 0.0);
  if (robust && !scale_from_data && !std::isfinite(solver_loss_scale))
    throw InputError(model_ + ": loss scale " + detail::format_number(options.loss_scale) +
                     ": expected a residual size > 0");
  const auto set_losses = [&](double scale) {
    for (ceres::LossFunctionWrapper* loss : losses) {
      if (options.loss == RobustLoss::huber)
        loss->Reset(new ceres::HuberLoss(scale), ceres::TAKE_OWNERSHIP);
      else
        loss->Reset(new ceres::CauchyLoss(scale), ceres::TAKE_OWNERSHIP);
    }
  };
  const auto set_losses_off = [&] {
    for (ceres::LossFunctionWrapper* loss : losses) loss->Reset(nullptr, ceres::TAKE_OWNERSHIP);
  };
  // c times the robust scatter (1.4826 MAD) of the residuals at the current parameters.
  const auto scale_of_residuals = [&] {
    ceres::Problem::EvaluateOptions plain;
    plain.apply_loss_function = false;
    std::vector<double> residuals;
    problem.Evaluate(plain, nullptr, &residuals, nullptr, nullptr);
    const auto median_of = [](std::vector<double> values) {
      const std::size_t middle = values.size() / 2;
      std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                       values.end());
      double m = values[middle];
      if (values.size() % 2 == 0)
        m = 0.5 * (m + *std::max_element(values.begin(),
                                         values.begin() + static_cast<std::ptrdiff_t>(middle)));
      return m;
    };
    const double centre = median_of(residuals);
    for (double& r : residuals) r = std::abs(r - centre);
    // 1.4826 MAD estimates sigma of normal errors; where most residuals are exactly zero (MAD
    // 0) the scale stays a tiny positive number, as no loss takes a scale of 0.
    const double scatter = 1.4826 * median_of(residuals);
    const double c = options.loss == RobustLoss::huber ? 1.345 : 2.385;
    return c * std::max(scatter, 1e-300);
  };
  if (scale_from_data) {
    // From the least-squares fit, then from each robust fit in turn: outliers that tilt the
    // least-squares line inflate its residuals' scatter (2.2 sigma for ten of 200 points 20
    // sigma high at the largest loads), and the robust fit with that scale stays tilted.
    ceres::Solve(solver_options, &problem, &summary);
    solver_loss_scale = scale_of_residuals();
    for (int pass = 0; pass < 20; ++pass) {
      set_losses(solver_loss_scale);
      ceres::Solve(solver_options, &problem, &summary);
      const double next = scale_of_residuals();
      const bool settled = std::abs(next - solver_loss_scale) <= 1e-3 * solver_loss_scale;
      solver_loss_scale = next;
      if (settled) break;
    }
  }
  set_losses(solver_loss_scale);
  ceres::Solve(solver_options, &problem, &summary);

  FitResult result;
  if (robust) {
    result.loss_scale = solver_loss_scale / unit;
    result.loss_scale_from_data = scale_from_data;
  }
  result.model = model_;
  result.parameters = parameters_;
  result.n_points = n_points_;
  result.dof = static_cast<int>(n_points_) - n;
  result.weighted = !sigma_.empty();
  result.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
  result.solver_message = summary.message;
  result.values.resize(n);
  for (int k = 0; k < n; ++k) result.values[k] = scaled_[k] * scales_[k];

  // Residuals without the robust loss: sum of squares, rmse in the data's unit, AIC and BIC.
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;
  std::vector<double> weighted_residuals;
  double cost = 0.0;
  problem.Evaluate(evaluate, &cost, &weighted_residuals, nullptr, nullptr);
  const double solver_residual_sum = 2.0 * cost;  // in the residual unit
  result.residual_sum = solver_residual_sum / (unit * unit);
  double unweighted_sum = 0.0;
  for (std::size_t i = 0; i < weighted_residuals.size(); ++i) {
    const double r = weighted_residuals[i] / unit * (sigma_.empty() ? 1.0 : sigma_[i]);
    result.residuals.push_back(r);
    unweighted_sum += r * r;
  }
  result.rmse = std::sqrt(unweighted_sum / static_cast<double>(n_points_));
  const double points = static_cast<double>(n_points_);
  // Gaussian likelihood: -2 ln L = chi2 (known sigmas) or n ln(RSS/n) (+ constants that cancel
  // between models of the same data).
  const double deviance =
      result.weighted ? result.residual_sum : points * std::log(result.residual_sum / points);
  result.aic = deviance + 2.0 * n;
  result.bic = deviance + n * std::log(points);

  // A robust fit's covariance: (J^T J)^-1 at its solution, without the loss, times Huber's
  // factor K^2 [sum psi^2 / (n - p)] / [sum psi' / n]^2, K = 1 + (p / n) var(psi') / mean(psi')^2
  // (Huber 1981, Robust Statistics, Sec. 7.6), psi the loss's influence function on each
  // residual. The sum of squares alone, which least squares scales by, counts the outliers the
  // loss turned down (mu +- 0.0085 against 0.0048 without them, on a set with one glitch).
  double robust_variance = std::numeric_limits<double>::quiet_NaN();
  if (robust && !weighted_residuals.empty()) {
    const double a = solver_loss_scale;
    double psi_squared = 0.0, slope_sum = 0.0, slope_squared = 0.0;
    for (const double r : weighted_residuals) {
      const double u = r / a;
      const bool huber = options.loss == RobustLoss::huber;
      // Huber: psi = r inside a, a sign(r) beyond; Cauchy: psi = r / (1 + (r / a)^2).
      const double psi =
          huber ? (std::abs(u) <= 1.0 ? r : a * (r > 0.0 ? 1.0 : -1.0)) : r / (1.0 + u * u);
      const double slope = huber ? (std::abs(u) <= 1.0 ? 1.0 : 0.0)
                                 : (1.0 - u * u) / ((1.0 + u * u) * (1.0 + u * u));
      psi_squared += psi * psi;
      slope_sum += slope;
      slope_squared += slope * slope;
    }
    const double count = static_cast<double>(weighted_residuals.size());
    const double mean_slope = slope_sum / count;
    const double slope_variance = slope_squared / count - mean_slope * mean_slope;
    const double k = 1.0 + (n / count) * slope_variance / (mean_slope * mean_slope);
    if (mean_slope > 0.0 && result.dof > 0)
      robust_variance = k * k * (psi_squared / result.dof) / (mean_slope * mean_slope);
    set_losses_off();
  }
  // Covariance of the scaled parameters from Ceres (J^T J)^-1; rank deficiency is reported and
  // the pseudo-inverse used.
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.min_reciprocal_condition_number = 1e-14;
  std::vector<std::pair<const double*, const double*>> blocks{{scaled_.data(), scaled_.data()}};
  Eigen::MatrixXd covariance(n, n);
  {
    ceres::Covariance ceres_covariance(covariance_options);
    if (ceres_covariance.Compute(blocks, &problem)) {
      ceres_covariance.GetCovarianceBlock(scaled_.data(), scaled_.data(), covariance.data());
    } else {
      result.rank_deficient = true;
      covariance_options.null_space_rank = -1;
      ceres::Covariance pseudo(covariance_options);
      if (pseudo.Compute(blocks, &problem))
        pseudo.GetCovarianceBlock(scaled_.data(), scaled_.data(), covariance.data());
      else
        covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
      result.warnings.push_back(
          model_ + ": the data cannot determine every parameter (rank-deficient Jacobian); their "
                   "standard errors are from a pseudo-inverse and the correlation shows which");
    }
  }
  // Ceres's covariance is the covariance only for unit-variance residuals: without sigmas, scale
  // by the residual variance s^2 = RSS / (n - p), in the unit the solver saw (the unit cancels).
  if (std::isfinite(robust_variance))
    covariance *= robust_variance;
  else if (!result.weighted && result.dof > 0)
    covariance *= solver_residual_sum / result.dof;
  Eigen::VectorXd scale(n);
  for (int k = 0; k < n; ++k) scale[k] = scales_[k];
  result.covariance = scale.asDiagonal() * covariance * scale.asDiagonal();
  result.stderrs = result.covariance.diagonal().cwiseSqrt();
  result.correlation = result.covariance;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      result.correlation(a, b) /= result.stderrs[a] * result.stderrs[b];
  // 95%: Student t with n - p degrees of freedom when the variance was estimated from the
  // residuals, the normal quantile when the sigmas are known.
  result.quantile = result.weighted || result.dof <= 0 ? gsl_cdf_ugaussian_Pinv(0.975)
                                                       : gsl_cdf_tdist_Pinv(0.975, result.dof);
  result.interval_low = result.values - result.quantile * result.stderrs;
  result.interval_high = result.values + result.quantile * result.stderrs;
  if (result.weighted && result.dof > 0) {
    const double reduced = result.residual_sum / result.dof;
    if (reduced > 3.0 || reduced < 1.0 / 3.0)
      result.warnings.push_back(model_ + ": reduced chi^2 = " + std::to_string(reduced) +
                                ": the given sigmas do not match the scatter of the data");
  }
  for (int k = 0; k < n; ++k) {
    const auto& p = parameters_[static_cast<std::size_t>(k)];
    const double v = result.values[k];
    if ((std::isfinite(p.lower) && std::abs(v - p.lower) <= 1e-9 * std::max(std::abs(p.lower), 1e-300)) ||
        (std::isfinite(p.upper) && std::abs(v - p.upper) <= 1e-9 * std::abs(p.upper)))
      result.warnings.push_back(
          model_ + ": " + p.name + " = " + detail::format_number(v) + unit_suffix(p.unit) +
          (options.bounds.count(p.name)
               ? " sits on the bound you gave it: the bound holds it there, not the data; its "
                 "standard error is not meaningful"
               : " sits on its bound: the data do not determine it; its standard error is not "
                 "meaningful"));
  }
  if (!result.converged) {
    // Name the parameter that moved furthest from its start (in units of its start): the one to
    // give a better start or bounds.
    int worst = 0;
    double largest = -1.0;
    for (int k = 0; k < n; ++k) {
      const auto& p = parameters_[static_cast<std::size_t>(k)];
      const double change = std::abs(result.values[k] - p.initial) / scales_[static_cast<std::size_t>(k)];
      if (change > largest) {
        largest = change;
        worst = k;
      }
    }
    const auto& p = parameters_[static_cast<std::size_t>(worst)];
    result.diagnosis = p.name + " moved furthest, from " + detail::format_number(p.initial) +
                       " to " + detail::format_number(result.values[worst]) +
                       (p.unit == "1" ? "" : " " + p.unit) + ": give it a start nearer the data (--start " + p.name +
                       "=VALUE, or \"start\" in a campaign) or bounds (--bounds " + p.name +
                       "=LOW:HIGH, or \"bounds\")";
    result.warnings.push_back(model_ + ": the fit did not converge (" + summary.message + "); " +
                              result.diagnosis);
  }
  return result;
}

}  // namespace contactcal
