#pragma once
// Mass holdup H = (volume of the grains) / (basal area L W), in grain diameters.
#include <cstddef>

namespace chuteflow::setup {

// Mean volume of a grain whose diameter is uniform in [d (1 - p), d (1 + p)].
double mean_grain_volume(double diameter, double polydispersity);
// N = round(H L W / mean volume); N pi / (6 L W) = H for monodisperse grains of diameter 1.
std::size_t grains_for_holdup(double holdup, double length, double width, double diameter,
                              double polydispersity);
// H of N grains of the given mean volume.
double holdup_of(std::size_t grains, double length, double width, double mean_volume);

} // namespace chuteflow::setup
