#include "analysis/summary.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

namespace chuteflow::analysis {

namespace {
const std::vector<double>& column(const Columns& c, const std::string& name) {
    const auto it = c.find(name);
    if (it == c.end()) throw std::invalid_argument("the time series has no column '" + name + "'");
    return it->second;
}
} // namespace

Summary summarize(const SummaryInputs& in) {
    const Columns& ts = *in.timeseries;
    const auto& t = column(ts, "t");
    if (t.empty()) throw std::invalid_argument("the time series holds no row");
    Summary s;
    s.grains = in.grains;
    s.mass_holdup = in.mass_holdup;
    s.angle_deg = in.angle_deg;
    s.fit = fit_saturation(t, column(ts, "vx_mean"));
    s.saturation_seen = s.fit.converged && s.fit.tau > 0 && s.fit.tau <= t.back() - t.front();

    // The window: rows with t >= t_end - field_window (or within the given bounds),
    // excluding the t = 0 row (its forces are instantaneous, not interval averages).
    std::size_t end = t.size();
    if (in.window_stop)
        while (end > 1 && t[end - 1] > *in.window_stop + 1e-9) --end;
    s.window_end = t[end - 1];
    const double from = in.window_start ? *in.window_start : s.window_end - in.field_window;
    std::size_t first = 1;
    while (first < end && t[first] < from - 1e-9) ++first;
    if (first >= end) first = end - 1;
    s.window_start = t[first];
    s.window_samples = end - first;
    s.stop = in.stop;
    auto win = [&](const std::string& name) {
        const auto& c = column(ts, name);
        return std::span<const double>(c).subspan(first, end - first);
    };

    s.vx_mean = mean_with_error(win("vx_mean"));
    s.com_z = mean_with_error(win("com_z"));
    s.median_z = mean_with_error(win("median_z"));
    s.com_y = mean_with_error(win("com_y"));
    s.kinetic_energy = mean_with_error(win("kinetic_energy"));
    s.steady = kinetic_energy_steady(win("kinetic_energy"));
    const EnergySeries series{t, column(ts, "kinetic_energy"), column(ts, "vx_mean"), in.grains};
    if (end == t.size() && at_rest_through(series, first)) s.steady.steady = true;
    s.steady_seen_at = first_steady_time(series, in.field_window);
    if (!std::isnan(s.steady_seen_at)) {
        const auto row = std::lower_bound(t.begin(), t.end(), s.steady_seen_at) - t.begin();
        s.steady_at_rest = at_rest_over_last(series.first(static_cast<std::size_t>(row) + 1));
    }
    // Effective frictions: tangential over normal force, of the window-averaged forces.
    s.mu_b = function_of_means({win("base_fx"), win("base_fy"), win("base_fz")}, [](const auto& m) {
        return std::hypot(m[0], m[1]) / std::abs(m[2]);
    });
    s.mu_w =
        function_of_means({win("walls_fx"), win("walls_fz"), win("walls_fn")}, [](const auto& m) {
            return m[2] > 0.0 ? std::hypot(m[0], m[1]) / m[2] : NAN;
        });
    // Vertical force of the grains on the walls over that on the base: positive when the
    // grains push down on the walls (both forces then point down).
    s.wall_weight_ratio = function_of_means({win("walls_fz"), win("base_fz")},
                                            [](const auto& m) { return m[0] / m[1]; });
    if (in.profile) {
        s.has_profile = true;
        s.profile = analyze_profile(in.profile->first, in.profile->second);
    }
    // The rows' spacing (the sample interval).
    const double interval =
        t.size() > 1 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 0.0;
    if (in.maps && in.maps->ny > 0 && in.maps->nz > 0) {
        RegimeInputs r;
        r.maps = in.maps;
        r.width = in.width;
        r.mean_vx = s.vx_mean.value;
        r.com_y = win("com_y");
        r.kinetic_energy = win("kinetic_energy");
        r.sample_interval = interval;
        // The dense core's own position, where the run recorded it.
        if (ts.count("core_y")) r.core_y = win("core_y");
        r.base_profile = in.base_profile;
        r.at_rest = at_rest_through(series.first(end), first);
        s.regime = classify_regime(r);
    }
    return s;
}

} // namespace chuteflow::analysis
