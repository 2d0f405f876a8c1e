#include "analysis/saturation_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>

namespace chuteflow::analysis {

namespace {
struct Data {
    std::span<const double> t, v;
};

// Parameters (V_L, V_0, tau).
int residuals(const gsl_vector* p, void* d, gsl_vector* f) {
    const auto* data = static_cast<const Data*>(d);
    const double vl = gsl_vector_get(p, 0), v0 = gsl_vector_get(p, 1), tau = gsl_vector_get(p, 2);
    for (std::size_t i = 0; i < data->t.size(); ++i)
        gsl_vector_set(f, i, vl - (vl - v0) * std::exp(-data->t[i] / tau) - data->v[i]);
    return GSL_SUCCESS;
}

int jacobian(const gsl_vector* p, void* d, gsl_matrix* j) {
    const auto* data = static_cast<const Data*>(d);
    const double vl = gsl_vector_get(p, 0), v0 = gsl_vector_get(p, 1), tau = gsl_vector_get(p, 2);
    for (std::size_t i = 0; i < data->t.size(); ++i) {
        const double e = std::exp(-data->t[i] / tau);
        gsl_matrix_set(j, i, 0, 1.0 - e);
        gsl_matrix_set(j, i, 1, e);
        gsl_matrix_set(j, i, 2, -(vl - v0) * e * data->t[i] / (tau * tau));
    }
    return GSL_SUCCESS;
}
} // namespace

SaturationFit fit_saturation(std::span<const double> t, std::span<const double> v) {
    SaturationFit out;
    const std::size_t n = t.size();
    if (n < 4 || v.size() != n) return out;
    Data data{t, v};
    // Start: V_0 the first value, V_L the last, tau a third of the duration.
    const double span = std::max(t.back() - t.front(), 1e-12);
    double start[3] = {v.back(), v.front(), span / 3.0};

    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = residuals;
    fdf.df = jacobian;
    fdf.n = n;
    fdf.p = 3;
    fdf.params = &data;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace* w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 3);
    gsl_vector_view x0 = gsl_vector_view_array(start, 3);
    gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
    gsl_error_handler_t* previous = gsl_set_error_handler_off();
    int info = 0;
    const int status =
        gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w);
    gsl_matrix* cov = gsl_matrix_alloc(3, 3);
    gsl_matrix* jac = gsl_multifit_nlinear_jac(w);
    gsl_multifit_nlinear_covar(jac, 0.0, cov);
    const gsl_vector* f = gsl_multifit_nlinear_residual(w);
    double chisq = 0.0;
    gsl_blas_ddot(f, f, &chisq);
    const double dof = static_cast<double>(n) - 3.0;
    const double scale = dof > 0 ? std::sqrt(chisq / dof) : 0.0;
    const gsl_vector* p = gsl_multifit_nlinear_position(w);
    out.v_limit = gsl_vector_get(p, 0);
    out.v_initial = gsl_vector_get(p, 1);
    out.tau = gsl_vector_get(p, 2);
    out.v_limit_err = scale * std::sqrt(gsl_matrix_get(cov, 0, 0));
    out.v_initial_err = scale * std::sqrt(gsl_matrix_get(cov, 1, 1));
    out.tau_err = scale * std::sqrt(gsl_matrix_get(cov, 2, 2));
    out.residual_rms = std::sqrt(chisq / static_cast<double>(n));
    out.converged = status == GSL_SUCCESS && std::isfinite(out.v_limit) && std::isfinite(out.tau) &&
                    out.tau > 0.0;
    gsl_set_error_handler(previous);
    gsl_matrix_free(cov);
    gsl_multifit_nlinear_free(w);
    return out;
}

} // namespace chuteflow::analysis
