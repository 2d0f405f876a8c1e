#pragma once
// The summary of a run (summary.json): what the paper reports for one point, from the time
// series and the centre profile, with error bars.
#include "analysis/atmosphere.hpp"
#include "analysis/blocking.hpp"
#include "analysis/fields.hpp"
#include "analysis/regime.hpp"
#include "analysis/saturation_fit.hpp"
#include "analysis/steady_state.hpp"
#include "analysis/stop_rule.hpp"

#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace chuteflow::analysis {

// A table of named columns (as read from timeseries.csv).
using Columns = std::map<std::string, std::vector<double>>;

struct SummaryInputs {
    std::size_t grains = 0;
    double mass_holdup = 0;
    double angle_deg = 0;
    double field_window = 0; // averages are over the last field_window of the series
    // Or over [window_start, window_stop] (run.stop_when_known: its window starts where
    // saturation was seen, and a half window ends before the series does).
    std::optional<double> window_start, window_stop;
    // run.stop_when_known's record of the run (stop.toml), copied into the summary.
    std::optional<StopState> stop;
    const Columns* timeseries = nullptr;
    // The centre profile (z, nu), when it was written.
    std::optional<std::pair<std::vector<double>, std::vector<double>>> profile;
    // The (y, z) maps, when they were written: the regime is classified from them.
    const FieldMaps* maps = nullptr;
    // The basal profile in fine bins (base_profile.csv), when it was written: the ordered
    // layers are sought in it.
    const Profile* base_profile = nullptr;
    double width = 0;
};

struct Summary {
    std::size_t grains = 0;
    double mass_holdup = 0, angle_deg = 0;
    double window_start = 0, window_end = 0;
    std::size_t window_samples = 0;
    SaturationFit fit;
    // The fit saw the saturation: converged with 0 < tau <= the series' span. Otherwise (a
    // run started in steady state, or one far too short) V_L and tau are extrapolations of
    // a near-linear drift and summary.json gives them as null.
    bool saturation_seen = false;
    // A value of the fit (V_L, tau, their errors) as the run's files report it: NaN (null in
    // summary.json, an empty cell in phase_diagram.csv) unless the fit saw the saturation.
    double if_saturation_seen(double fit_value) const {
        return saturation_seen ? fit_value : std::numeric_limits<double>::quiet_NaN();
    }
    Estimate mu_b, mu_w, com_z, median_z, com_y, wall_weight_ratio, kinetic_energy, vx_mean;
    SteadyState steady;
    // When run.stop_when_steady would have found the energy steady (NaN: never over this
    // series); with it the run would have stopped one field_window later.
    double steady_seen_at = 0;
    // The test passed there because the bed was at rest (analysis::at_rest_over_last).
    bool steady_at_rest = false;
    ProfileStructure profile;
    bool has_profile = false;
    std::optional<Regime> regime;
    std::optional<StopState> stop;
};

// Throws std::invalid_argument if the time series lacks a needed column or holds no row.
Summary summarize(const SummaryInputs& in);

} // namespace chuteflow::analysis
