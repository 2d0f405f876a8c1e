#pragma once
// Oscillations of a sampled signal over the averaging window (the kinetic energy, com_y):
// the paper drew regime A and its transition bands partly from such oscillations.
//
// amplitude: the standard deviation about the least-squares line through the samples (a
// drift, such as a transient still in the window, is no oscillation); relative: over |mean|.
// period: the lag of the first maximum of the autocorrelation after it has gone below zero (a
// periodic signal of period P gives P; noise or a monotone drift gives none: 0), with the
// autocorrelation at that lag
// (`coherence`, 1 for a pure sine).
#include <span>

namespace chuteflow::analysis {

struct Oscillation {
    double mean = 0, amplitude = 0, relative = 0;
    double period = 0, coherence = 0;
};

// `interval`: the time between samples. Fewer than 8 samples give zeros.
Oscillation measure_oscillation(std::span<const double> x, double interval);

} // namespace chuteflow::analysis
