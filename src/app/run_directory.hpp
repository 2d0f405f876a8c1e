#pragma once
// The files of a run directory, and the summary computed from them (used by `run` at the
// end and by `analyze` on a finished or interrupted run).
#include "analysis/fields.hpp"
#include "analysis/summary.hpp"
#include "app/prepared_run.hpp"
#include "measure/field_accumulator.hpp"

#include <optional>
#include <string>
#include <vector>

namespace chuteflow::app {

inline constexpr const char* kConfigFile = "config.toml";
inline constexpr const char* kTimeseriesFile = "timeseries.csv";
inline constexpr const char* kFieldsFile = "fields.csv";
inline constexpr const char* kFieldsHdf5File = "fields.h5";
inline constexpr const char* kWallProfileFile = "wall_profile.csv";
inline constexpr const char* kBaseProfileFile = "base_profile.csv";

// timeseries.csv's columns (DESIGN.md), in order.
inline const std::vector<std::string> kTimeseriesColumns = {
    "t",       "vx_mean", "kinetic_energy", "com_z",    "median_z", "com_y",    "base_fx",
    "base_fy", "base_fz", "walls_fx",       "walls_fy", "walls_fz", "walls_fn", "core_y"};
inline constexpr const char* kProfileFile = "profile.csv";
// The x-averaged maps of the run's last sample alone (fields.csv's columns): the paper's
// single-time panels (Fig. 5, right).
inline constexpr const char* kFinalMapFile = "fields_final.csv";
inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kPerformanceFile = "performance.json";

// The first key (as "section.key") in which `requested` differs from the configuration
// `stored` in a run directory, ignoring what a continuation may change (run.duration,
// run.threads, output.checkpoint_interval, and output.field_window when run.duration changes);
// empty when `requested` continues that run.
std::string continuation_difference(io::Config stored, const io::Config& requested);

// Whether `dir` holds a finished run of the resolved configuration `requested` (its
// performance.json is written last; run.threads and output.checkpoint_interval aside).
bool run_finished(const std::string& dir, const io::Config& requested);

// Writes fields.csv, fields.h5, profile.csv, base_profile.csv and (if it has rows)
// wall_profile.csv of the accumulated window (atomically).
void write_fields(const std::string& dir, const measure::FieldAccumulator& fields);

// Where a summary averages: by default the last output.field_window; with run.stop_when_known
// the window its rule chose (from the record's saturated_at), or explicit bounds (a half).
struct SummaryWindow {
    std::optional<double> start, stop;
    std::optional<analysis::StopState> record; // stop.toml, copied into the summary
};

// The summary from the time series, the centre profile, the (y, z) maps and the basal
// profile (the last three when they exist; the regime needs the maps).
analysis::Summary summarize_run(const PreparedRun& run, const analysis::Columns& timeseries,
                                const std::optional<analysis::Profile>& profile,
                                const analysis::FieldMaps* maps,
                                const analysis::Profile* base_profile, SummaryWindow window = {});

// Writes summary.json atomically.
void write_summary(const std::string& dir, const analysis::Summary& summary);

// The summary of the run in `dir` from its files (config.toml, timeseries.csv, and
// profile.csv and fields.csv if present), without writing anything. Throws io::ConfigError
// or std::runtime_error naming the file.
analysis::Summary summarize_run_directory(const std::string& dir);

// `chuteflow analyze DIR` on a run: summarize_run_directory, then write_summary.
analysis::Summary analyze_run_directory(const std::string& dir);

} // namespace chuteflow::app
