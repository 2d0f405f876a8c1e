#include "analysis/least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>

namespace chuteflow::analysis {

namespace {
struct Problem {
    const ResidualModel* model;
    std::size_t n, p;
    std::vector<double> residuals, jacobian;
    void evaluate(const gsl_vector* x) {
        residuals.assign(n, 0.0);
        jacobian.assign(n * p, 0.0);
        (*model)(std::span<const double>(x->data, p), residuals, jacobian);
    }
};

int gsl_residuals(const gsl_vector* x, void* data, gsl_vector* f) {
    auto* problem = static_cast<Problem*>(data);
    problem->evaluate(x);
    for (std::size_t i = 0; i < problem->n; ++i) gsl_vector_set(f, i, problem->residuals[i]);
    return GSL_SUCCESS;
}

int gsl_jacobian(const gsl_vector* x, void* data, gsl_matrix* j) {
    auto* problem = static_cast<Problem*>(data);
    problem->evaluate(x);
    for (std::size_t i = 0; i < problem->n; ++i)
        for (std::size_t k = 0; k < problem->p; ++k)
            gsl_matrix_set(j, i, k, problem->jacobian[i * problem->p + k]);
    return GSL_SUCCESS;
}
} // namespace

LeastSquaresFit fit_least_squares(std::size_t points, std::vector<double> start,
                                  const ResidualModel& model) {
    LeastSquaresFit out;
    const std::size_t p = start.size();
    out.points = points;
    out.params = start;
    out.errors.assign(p, 0.0);
    if (points < p || p == 0) return out;
    Problem problem{&model, points, p, {}, {}};

    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = gsl_residuals;
    fdf.df = gsl_jacobian;
    fdf.n = points;
    fdf.p = p;
    fdf.params = &problem;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace* w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, points, p);
    gsl_vector_view x0 = gsl_vector_view_array(start.data(), p);
    gsl_error_handler_t* previous = gsl_set_error_handler_off();
    gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
    int info = 0;
    const int status =
        gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w);
    gsl_matrix* cov = gsl_matrix_alloc(p, p);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
    const gsl_vector* f = gsl_multifit_nlinear_residual(w);
    double chisq = 0.0;
    gsl_blas_ddot(f, f, &chisq);
    const double dof = static_cast<double>(points) - static_cast<double>(p);
    const double scale = dof > 0 ? std::sqrt(chisq / dof) : 0.0;
    const gsl_vector* x = gsl_multifit_nlinear_position(w);
    bool finite = true;
    for (std::size_t k = 0; k < p; ++k) {
        out.params[k] = gsl_vector_get(x, k);
        out.errors[k] = scale * std::sqrt(gsl_matrix_get(cov, k, k));
        finite = finite && std::isfinite(out.params[k]);
    }
    out.residual_rms = std::sqrt(chisq / static_cast<double>(points));
    out.converged = status == GSL_SUCCESS && finite;
    gsl_set_error_handler(previous);
    gsl_matrix_free(cov);
    gsl_multifit_nlinear_free(w);
    return out;
}

} // namespace chuteflow::analysis
