// The fitting core: Ceres least squares on scaled parameters, with standard errors from Ceres's
// covariance, Student-t (or normal) 95% intervals from GSL, correlations, AIC and BIC.
//
//   std::vector<FitParameter> p = {{"mu", "1", 0.3, 0.0}, {"f_adhesion", "N", 1e-5}};
//   FitProblem problem("coulomb", p, n_points, sigma);
//   problem.add_points<2>(CoulombResidual{&data});      // autodiff, one residual per point
//   FitResult result = problem.solve(options);
//
// Parameters are optimised as p / scale (scale = |initial|, or 1), so that the covariance of
// numbers of very different size (a friction coefficient and a force in N) stays well conditioned.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace contactcal {

struct FitParameter {
  std::string name;
  std::string unit;  // SI
  double initial = 0.0;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::string description;
};

// Ceres logs through glog; contactcal reports solver problems itself (warnings in FitResult).
// Call once, from main, before any fit.
void silence_solver_logging(const char* program);

enum class RobustLoss { none, huber, cauchy };
// The loss called `name` ("none", "huber" or "cauchy"); InputError prefixed by `where` otherwise.
RobustLoss robust_loss_named(const std::string& name, const std::string& where);

struct FitOptions {
  RobustLoss loss = RobustLoss::none;
  // Residual size beyond which the robust loss downweights a point, in units of the residual
  // (after dividing by sigma when sigmas are given). NaN: from the data, c times the robust
  // scatter (1.4826 median absolute deviation) of the least-squares residuals, c = 1.345 for
  // Huber and 2.385 for Cauchy (95% efficiency at normal errors; Holland & Welsch 1977). A fixed
  // default of 1 had left a Huber fit of forces in N, residuals of uN, plain least squares.
  double loss_scale = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 200;
  // By parameter name, SI: a starting value and bounds replacing the model's own (fit_model
  // refuses names the model does not have).
  std::map<std::string, double> start;
  std::map<std::string, std::pair<double, double>> bounds;
};

struct FitResult {
  std::string model;
  std::vector<FitParameter> parameters;
  Eigen::VectorXd values, stderrs, interval_low, interval_high;
  Eigen::MatrixXd covariance, correlation;
  double quantile = 0.0;        // t (or z with known sigmas) of the 95% intervals
  std::size_t n_points = 0;
  int dof = 0;
  bool weighted = false;        // sigmas given: chi2 and unscaled covariance
  double residual_sum = 0.0;    // sum of squared (weighted) residuals
  double rmse = 0.0;            // of the unweighted residuals, in the data's SI unit
  double aic = 0.0, bic = 0.0;
  // The robust loss's scale, in the residual's unit (of sigma when weighted); NaN without one.
  double loss_scale = std::numeric_limits<double>::quiet_NaN();
  bool loss_scale_from_data = false;
  bool converged = false;
  bool rank_deficient = false;
  std::string solver_message;
  std::string diagnosis;  // when not converged: which parameter, and what to try
  std::vector<std::string> warnings;
  std::vector<double> residuals;  // unweighted, one per point

  double value(const std::string& name) const;
  double stderr_of(const std::string& name) const;
};

class FitProblem {
 public:
  // sigma: one standard deviation per point (SI), or empty for unweighted data.
  FitProblem(std::string model, std::vector<FitParameter> parameters, std::size_t n_points,
             std::vector<double> sigma = {});

  // Adds one autodiff residual per point. Residual: template <class T> bool operator()(const T* p,
  // std::size_t i, T* r) const with p the physical (unscaled) parameters; r = model - data [SI].
  template <int N, class Residual>
  void add_points(const Residual& residual);
  // One cost function for all points with numeric (central) differences, for replay residuals
  // that run a protocol: bool operator()(const double* p, double* r) const, r of size n_points.
  template <class Residual>
  void add_replay(const Residual& residual);

  FitResult solve(const FitOptions& options = {});

  double* scaled() { return scaled_.data(); }
  const std::vector<double>& scales() const { return scales_; }

 private:
  std::string model_;
  std::vector<FitParameter> parameters_;
  std::size_t n_points_;
  std::vector<double> sigma_;
  std::vector<double> scales_, scaled_;
  // Cost functions not yet handed to a ceres::Problem (which then owns them), and their residual
  // counts; owned here so that a solve that throws early (bad bounds) leaks nothing.
  std::vector<std::pair<std::unique_ptr<ceres::CostFunction>, std::size_t>> pending_;
  int kind_ = 0;  // 1 points, 2 replay
  std::vector<std::shared_ptr<void>> keep_alive_;  // residual functors the costs point to
  // Unweighted residuals are in SI units, and a neck radius misfit of 1e-12 m has gradients far
  // below Ceres's tolerances and below round-off of the parameters (x - g == x): the fit would
  // stop short. solve() sets this to 1 / (rms of the starting residuals) for unweighted data.
  std::shared_ptr<double> unit_ = std::make_shared<double>(1.0);
};

// Each point's cost: the physical parameters from the scaled ones, residual / sigma, times the
// problem's residual unit (FitProblem::solve: 1 with sigmas, 1 / start rms without).
template <int N, class Residual>
struct ScaledPointCost {
  const Residual* residual;
  std::size_t index;
  double weight;
  std::array<double, N> scale;
  const double* unit = nullptr;
  template <class T>
  bool operator()(const T* scaled, T* r) const {
    T p[N];
    for (int k = 0; k < N; ++k) p[k] = scaled[k] * scale[k];
    if (!(*residual)(p, index, r)) return false;
    r[0] *= weight * (unit ? *unit : 1.0);
    return true;
  }
};

template <int N, class Residual>
void FitProblem::add_points(const Residual& residual) {
  if (static_cast<int>(parameters_.size()) != N)
    throw std::logic_error("FitProblem::add_points: parameter count mismatch");
  auto shared = std::make_shared<Residual>(residual);
  keep_alive_.push_back(shared);
  std::array<double, N> scale{};
  for (int k = 0; k < N; ++k) scale[k] = scales_[k];
  for (std::size_t i = 0; i < n_points_; ++i) {
    const double weight = sigma_.empty() ? 1.0 : 1.0 / sigma_[i];
    pending_.emplace_back(
        std::make_unique<ceres::AutoDiffCostFunction<ScaledPointCost<N, Residual>, 1, N>>(
            new ScaledPointCost<N, Residual>{shared.get(), i, weight, scale, unit_.get()}),
        1);
  }
  kind_ = 1;
}

template <class Residual>
struct ScaledReplayCost {
  Residual residual;
  std::vector<double> scale, weight;
  const double* unit;
  bool operator()(double const* const* scaled, double* r) const {
    std::vector<double> p(scale.size());
    for (std::size_t k = 0; k < scale.size(); ++k) p[k] = scaled[0][k] * scale[k];
    if (!residual(p.data(), r)) return false;
    for (std::size_t i = 0; i < weight.size(); ++i) r[i] *= weight[i] * *unit;
    return true;
  }
};

template <class Residual>
void FitProblem::add_replay(const Residual& residual) {
  std::vector<double> weight(n_points_, 1.0);
  if (!sigma_.empty())
    for (std::size_t i = 0; i < n_points_; ++i) weight[i] = 1.0 / sigma_[i];
  auto cost = std::make_unique<
      ceres::DynamicNumericDiffCostFunction<ScaledReplayCost<Residual>, ceres::CENTRAL>>(
      new ScaledReplayCost<Residual>{residual, scales_, weight, unit_.get()});
  cost->AddParameterBlock(static_cast<int>(parameters_.size()));
  cost->SetNumResiduals(static_cast<int>(n_points_));
  pending_.emplace_back(std::move(cost), n_points_);
  kind_ = 2;
}

}  // namespace contactcal
