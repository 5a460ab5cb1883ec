#pragma once
// Weighted nonlinear least squares y_i ~ f(x_i; theta), weights 1/sigma_i^2, with GSL's
// multifit_nlinear (Levenberg-Marquardt trust region). Bounds are enforced by
// reparametrisation, so the minimiser never evaluates the model outside its domain.
#include <functional>
#include <string>
#include <vector>

namespace rheo::analysis {

enum class Bound {
  kNone,      // theta = u
  kPositive,  // theta = exp(u)
  kAbove,     // theta = lower + exp(u)
};

struct ParameterSpec {
  std::string name;
  double initial = 0;
  Bound bound = Bound::kNone;
  double lower = 0;  // for kAbove
};

using ModelFunction = std::function<double(double x, const std::vector<double>& theta)>;

struct LeastSquaresProblem {
  std::vector<double> x, y, sigma;
  std::vector<ParameterSpec> parameters;
  ModelFunction model;
  std::size_t max_iterations = 500;
};

struct LeastSquaresSolution {
  std::vector<double> theta;
  // (J^T W J)^{-1} at the solution, in the natural parameters, NOT scaled by chi2/dof.
  std::vector<std::vector<double>> covariance;
  double chi2 = 0;
  bool converged = false;
  std::string message;
  std::size_t iterations = 0;
};

// Never throws for bad data: failures come back with converged = false and a message.
LeastSquaresSolution solve_least_squares(const LeastSquaresProblem& problem);

}  // namespace rheo::analysis
