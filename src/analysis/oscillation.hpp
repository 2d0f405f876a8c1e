#pragma once
// Oscillations of a sampled signal over the averaging window (the kinetic energy, com_y):
// the paper drew regime A and its transition bands partly from such oscillations.
//
// amplitude: the standard deviation about the least-squares line through the samples (a
// drift, such as a transient still in the window, is no oscillation); relative: over |mean|.
// period: the lag of the first maximum of the autocorrelation after it has gone below zero (a
// periodic signal of period P gives P; noise or a monotone drift gives none: 0), with the
// autocorrelation at that lag (`coherence`, 1 for a pure sine), and that autocorrelation's
// standard error by Bartlett's formula, sqrt((1 + 2 sum_{0<j<lag} r_j^2) / n): a slowly
// varying signal's autocorrelation wanders far from zero by chance, so a return counts
// (`returns`) only when it stands 2 standard errors above zero, as well as reaching
// `least_coherence`.
#include <span>

namespace chuteflow::analysis {

struct Oscillation {
    double mean = 0, amplitude = 0, relative = 0;
    double period = 0, coherence = 0, coherence_error = 0;
    bool returns(double least_coherence) const {
        return period > 0 && coherence >= least_coherence && coherence >= 2.0 * coherence_error;
    }
};

// `interval`: the time between samples. Fewer than 8 samples give zeros.
Oscillation measure_oscillation(std::span<const double> x, double interval);

} // namespace chuteflow::analysis
