#include "analysis/least_squares.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <memory>

namespace rheo::analysis {
namespace {

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};
using VectorPtr = std::unique_ptr<gsl_vector, VectorDeleter>;
using MatrixPtr = std::unique_ptr<gsl_matrix, MatrixDeleter>;

// Large but finite residual for parameters where the model is not finite: the trust region
// rejects the step instead of GSL aborting the iteration.
constexpr double kPenaltyResidual = 1e50;

double to_natural(const ParameterSpec& p, double u) {
  switch (p.bound) {
    case Bound::kPositive: return std::exp(u);
    case Bound::kAbove: return p.lower + std::exp(u);
    case Bound::kNone: break;
  }
  return u;
}

double to_internal(const ParameterSpec& p, double theta) {
  switch (p.bound) {
    case Bound::kPositive: return std::log(std::max(theta, 1e-300));
    case Bound::kAbove: return std::log(std::max(theta - p.lower, 1e-300));
    case Bound::kNone: break;
  }
  return theta;
}

std::vector<double> natural(const LeastSquaresProblem& prob, const gsl_vector* u) {
  std::vector<double> theta(prob.parameters.size());
  for (std::size_t k = 0; k < theta.size(); ++k)
    theta[k] = to_natural(prob.parameters[k], gsl_vector_get(u, k));
  return theta;
}

int residuals(const gsl_vector* u, void* data, gsl_vector* f) {
  const auto& prob = *static_cast<const LeastSquaresProblem*>(data);
  const std::vector<double> theta = natural(prob, u);
  for (std::size_t i = 0; i < prob.x.size(); ++i) {
    const double r = prob.model(prob.x[i], theta) - prob.y[i];
    gsl_vector_set(f, i, std::isfinite(r) ? r : kPenaltyResidual);
  }
  return GSL_SUCCESS;
}

// Central differences in the internal parameters: forward differences leave the gradient
// too noisy for GSL's gradient test at an optimum with chi2 > 0, and the iteration would
// wander there until max_iterations.
int jacobian(const gsl_vector* u, void* data, gsl_matrix* jac) {
  const auto& prob = *static_cast<const LeastSquaresProblem*>(data);
  const std::size_t p = prob.parameters.size();
  VectorPtr shifted(gsl_vector_alloc(p));
  for (std::size_t k = 0; k < p; ++k) {
    gsl_vector_memcpy(shifted.get(), u);
    const double uk = gsl_vector_get(u, k);
    const double h = 1e-6 * std::max(std::abs(uk), 1.0);
    gsl_vector_set(shifted.get(), k, uk + h);
    const std::vector<double> plus = natural(prob, shifted.get());
    gsl_vector_set(shifted.get(), k, uk - h);
    const std::vector<double> minus = natural(prob, shifted.get());
    for (std::size_t i = 0; i < prob.x.size(); ++i) {
      const double d = (prob.model(prob.x[i], plus) - prob.model(prob.x[i], minus)) / (2 * h);
      gsl_matrix_set(jac, i, k, std::isfinite(d) ? d : 0.0);
    }
  }
  return GSL_SUCCESS;
}

struct GslErrorHandlerOff {
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  ~GslErrorHandlerOff() { gsl_set_error_handler(previous); }
};


// Central-difference Jacobian of the weighted residuals in the natural parameters; steps
// stay inside the bounds so the covariance is taken where the model is defined.
bool weighted_jacobian(const LeastSquaresProblem& prob, const std::vector<double>& theta,
                       gsl_matrix* jac) {
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const ParameterSpec& p = prob.parameters[k];
    double h = 1e-6 * std::max(std::abs(theta[k]), 1e-3);
    if (p.bound == Bound::kPositive) h = std::min(h, 0.25 * theta[k]);
    if (p.bound == Bound::kAbove) h = std::min(h, 0.25 * (theta[k] - p.lower));
    if (!(h > 0)) return false;
    std::vector<double> plus = theta, minus = theta;
    plus[k] += h;
    minus[k] -= h;
    for (std::size_t i = 0; i < prob.x.size(); ++i) {
      const double d = (prob.model(prob.x[i], plus) - prob.model(prob.x[i], minus)) / (2 * h);
      if (!std::isfinite(d)) return false;
      gsl_matrix_set(jac, i, k, d / prob.sigma[i]);
    }
  }
  return true;
}

// The Gauss-Newton step -(J^T W J)^{-1} J^T W r from theta (natural parameters).
std::vector<double> newton_step(const LeastSquaresProblem& prob, const std::vector<double>& theta,
                                const gsl_matrix* weighted_jac,
                                const std::vector<std::vector<double>>& covariance) {
  const std::size_t n = prob.x.size(), p = theta.size();
  std::vector<double> gradient(p, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (prob.model(prob.x[i], theta) - prob.y[i]) / prob.sigma[i];
    if (!std::isfinite(r)) return {};
    for (std::size_t k = 0; k < p; ++k) gradient[k] += gsl_matrix_get(weighted_jac, i, k) * r;
  }
  std::vector<double> step(p, 0.0);
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) step[a] -= covariance[a][b] * gradient[b];
  return step;
}

}  // namespace

LeastSquaresSolution solve_least_squares(const LeastSquaresProblem& prob) {
  LeastSquaresSolution sol;
  const std::size_t n = prob.x.size(), p = prob.parameters.size();
  if (p == 0 || n < p || prob.y.size() != n || prob.sigma.size() != n || !prob.model) {
    sol.message = "fewer data points than parameters (or malformed problem)";
    return sol;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(prob.x[i]) || !std::isfinite(prob.y[i]) || !(prob.sigma[i] > 0) ||
        !std::isfinite(prob.sigma[i])) {
      sol.message = "non-finite data or non-positive error";
      return sol;
    }
  }
  const GslErrorHandlerOff handler_off;

  VectorPtr u(gsl_vector_alloc(p)), weights(gsl_vector_alloc(n));
  for (std::size_t k = 0; k < p; ++k)
    gsl_vector_set(u.get(), k, to_internal(prob.parameters[k], prob.parameters[k].initial));
  for (std::size_t i = 0; i < n; ++i)
    gsl_vector_set(weights.get(), i, 1.0 / (prob.sigma[i] * prob.sigma[i]));

  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = const_cast<LeastSquaresProblem*>(&prob);

  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
  if (!w) {
    sol.message = "GSL workspace allocation failed";
    return sol;
  }
  if (gsl_multifit_nlinear_winit(u.get(), weights.get(), &fdf, w.get()) != GSL_SUCCESS) {
    sol.message = "GSL initialisation failed";
    return sol;
  }
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(prob.max_iterations, 1e-8, 1e-8, 0.0,
                                                 nullptr, nullptr, &info, w.get());
  sol.iterations = gsl_multifit_nlinear_niter(w.get());
  sol.theta = natural(prob, gsl_multifit_nlinear_position(w.get()));

  double chi2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (prob.model(prob.x[i], sol.theta) - prob.y[i]) / prob.sigma[i];
    chi2 += r * r;
  }
  sol.chi2 = chi2;
  if (!std::isfinite(chi2) || chi2 >= kPenaltyResidual) {
    sol.message = "model not finite at the solution";
    return sol;
  }

  MatrixPtr jac(gsl_matrix_alloc(n, p)), jtj(gsl_matrix_alloc(p, p));
  if (!weighted_jacobian(prob, sol.theta, jac.get())) {
    sol.message = "Jacobian not finite at the solution";
    return sol;
  }
  gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, jac.get(), jac.get(), 0.0, jtj.get());
  if (gsl_linalg_cholesky_decomp1(jtj.get()) != GSL_SUCCESS ||
      gsl_linalg_cholesky_invert(jtj.get()) != GSL_SUCCESS) {
    sol.message = "singular normal matrix: the data do not determine every parameter";
    return sol;
  }
  sol.covariance.assign(p, std::vector<double>(p));
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) sol.covariance[a][b] = gsl_matrix_get(jtj.get(), a, b);
  for (std::size_t k = 0; k < p; ++k) {
    if (!(sol.covariance[k][k] >= 0) || !std::isfinite(sol.covariance[k][k])) {
      sol.message = "covariance not finite";
      return sol;
    }
  }

  if (status != GSL_SUCCESS) {
    // GSL reports "no progress" (as max iterations when it happens on the first step) when
    // it starts at the optimum. Accept a point whose remaining Gauss-Newton step is
    // negligible against the parameters' statistical errors; anything else failed.
    std::vector<double> step = newton_step(prob, sol.theta, jac.get(), sol.covariance);
    bool stationary = !step.empty();
    for (std::size_t k = 0; k < step.size(); ++k)
      stationary = stationary && std::abs(step[k]) <= 1e-3 * std::sqrt(sol.covariance[k][k]);
    if (!stationary) {
      sol.covariance.clear();
      sol.message = std::string("minimiser did not converge: ") + gsl_strerror(status);
      return sol;
    }
  }
  sol.converged = true;
  sol.message = "converged";
  return sol;
}

}  // namespace rheo::analysis
