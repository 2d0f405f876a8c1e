#include "app/run_directory.hpp"

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/csv_reader.hpp"
#include "io/fields_hdf5.hpp"
#include "io/run_files.hpp"
#include "io/stop_record.hpp"
#include "io/whole_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {
// The first line where two TOML texts differ, as "section.key" (or the line itself).
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream sa(a), sb(b);
    std::string la, lb, section;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(sa, la));
        const bool gb = static_cast<bool>(std::getline(sb, lb));
        if (!ga && !gb) return {};
        if (ga && !la.empty() && la.front() == '[') section = la.substr(1, la.find(']') - 1);
        if (la != lb) {
            const std::string line = ga ? la : lb;
            const auto eq = line.find(" =");
            return eq == std::string::npos ? line : section + "." + line.substr(0, eq);
        }
    }
}
} // namespace

std::string continuation_difference(io::Config stored, const io::Config& requested) {
    // Another duration moves the averaging window (its sums start over), so it may also
    // resize it (a duration shorter than what was simulated is refused by the run).
    if (requested.run.duration != stored.run.duration)
        stored.output.field_window = requested.output.field_window;
    stored.run.duration = requested.run.duration;
    stored.run.threads = requested.run.threads;
    // The skin is numerics only, like the thread count (runs started before the automatic
    // skin, with the then default 0.1, continue with today's default): the engine keeps the
    // checkpointed list's own skin until its next rebuild (core::Engine).
    stored.run.skin = requested.run.skin;
    stored.output.checkpoint_interval = requested.output.checkpoint_interval;
    return first_difference(io::to_toml(stored), io::to_toml(requested));
}

bool run_finished(const std::string& dir, const io::Config& requested) {
    const fs::path d(dir);
    if (!fs::exists(d / kPerformanceFile) || !fs::exists(d / kConfigFile)) return false;
    const io::Config stored = io::load_config((d / kConfigFile).string());
    return stored.run.duration == requested.run.duration &&
           continuation_difference(stored, requested).empty();
}

void write_fields(const std::string& dir, const measure::FieldAccumulator& fields) {
    const analysis::FieldMaps maps = fields.maps();
    const analysis::WallProfile walls = fields.wall_profile();
    io::write_file_atomically((fs::path(dir) / kFieldsFile).string(), io::fields_csv(maps));
    io::write_fields_hdf5((fs::path(dir) / kFieldsHdf5File).string(), maps);
    io::write_file_atomically((fs::path(dir) / kProfileFile).string(),
                              io::profile_csv(fields.profile()));
    io::write_file_atomically((fs::path(dir) / kBaseProfileFile).string(),
                              io::base_profile_csv(fields.base_profile()));
    if (!walls.fx.empty())
        io::write_file_atomically((fs::path(dir) / kWallProfileFile).string(),
                                  io::wall_profile_csv(walls));
}

analysis::Summary summarize_run(const PreparedRun& run, const analysis::Columns& timeseries,
                                const std::optional<analysis::Profile>& profile,
                                const analysis::FieldMaps* maps,
                                const analysis::Profile* base_profile, SummaryWindow window) {
    analysis::SummaryInputs in;
    in.grains = run.particles.size();
    in.mass_holdup = run.mass_holdup;
    in.angle_deg = run.config.flow.angle_deg;
    in.field_window = run.config.output.field_window;
    in.timeseries = &timeseries;
    if (window.record && window.record->averaging && !window.start)
        window.start = window.record->saturated_at;
    in.window_start = window.start;
    in.window_stop = window.stop;
    in.stop = window.record;
    if (profile) {
        std::vector<double> z(profile->bins.nu.size());
        for (std::size_t k = 0; k < z.size(); ++k) z[k] = (k + 0.5) * profile->bin;
        in.profile = std::make_pair(z, profile->bins.nu);
    }
    in.maps = maps;
    in.base_profile = base_profile;
    in.width = run.params.channel.width;
    return analysis::summarize(in);
}

void write_summary(const std::string& dir, const analysis::Summary& summary) {
    // The run's provenance, from its config.toml (written when the run, or its last
    // segment, began): the same whichever build writes the summary.
    const std::string text =
        io::read_whole_file((fs::path(dir) / kConfigFile).string()).value_or("");
    io::write_file_atomically((fs::path(dir) / kSummaryFile).string(),
                              io::summary_json(summary, io::provenance_from_comment(text)));
}

namespace {
// The run of `dir` as its summary needs it (N, the holdup, the channel). A run started from
// an init file (a chain's point) whose file is no longer beside it (a copy in validation/)
// is prepared with the grain count its config.toml records ("derived from N grains").
PreparedRun prepare_for_analysis(const std::string& dir) {
    const fs::path config_file = fs::path(dir) / kConfigFile;
    io::Config c = io::load_config(config_file.string());
    if (c.init.file.empty() || fs::exists(c.init.file)) return prepare_run(c);
    const std::string text = io::read_whole_file(config_file.string()).value_or("");
    const std::string marker = "(derived from ";
    const auto at = text.find(marker);
    if (at == std::string::npos)
        throw std::runtime_error(c.init.file + ": missing, and " + config_file.string() +
                                 " does not record the grain count");
    c.flow.particles = std::stoll(text.substr(at + marker.size()));
    c.init.file.clear();
    return prepare_run(c);
}
} // namespace

analysis::Summary summarize_run_directory(const std::string& dir) {
    const fs::path d(dir);
    if (!fs::exists(d / kConfigFile))
        throw std::runtime_error(dir + ": holds no run (no " + kConfigFile + ")");
    const PreparedRun run = prepare_for_analysis(dir);
    const analysis::Columns ts = io::read_csv_columns((d / kTimeseriesFile).string());
    // A run never writes a value that is not finite (it stops with a fault first): one is a
    // damaged file, refused by its place rather than averaged into the summary.
    for (const auto& [name, values] : ts)
        for (std::size_t k = 0; k < values.size(); ++k)
            if (!std::isfinite(values[k]))
                throw std::runtime_error(fmt::format("{}: row {}: {} is not a finite number",
                                                     (d / kTimeseriesFile).string(), k + 2, name));
    std::optional<analysis::Profile> profile;
    if (fs::exists(d / kProfileFile)) {
        const analysis::Columns p = io::read_csv_columns((d / kProfileFile).string());
        analysis::Profile pr;
        const auto& z = p.at("z");
        pr.bin = z.size() > 1 ? z[1] - z[0] : 2.0 * (z.empty() ? 0.0 : z[0]);
        pr.bins.nu = p.at("nu");
        profile = pr;
    }
    std::optional<analysis::FieldMaps> maps;
    if (fs::exists(d / kFieldsFile))
        maps = io::field_maps_from_columns(io::read_csv_columns((d / kFieldsFile).string()));
    std::optional<analysis::Profile> base;
    if (fs::exists(d / kBaseProfileFile)) {
        const std::string file = (d / kBaseProfileFile).string();
        base = io::base_profile_from_columns(io::read_csv_columns(file), file);
    }
    SummaryWindow window;
    window.record = io::load_stop_record(dir);
    return summarize_run(run, ts, profile, maps ? &*maps : nullptr, base ? &*base : nullptr,
                         window);
}

analysis::Summary analyze_run_directory(const std::string& dir) {
    const analysis::Summary s = summarize_run_directory(dir);
    write_summary(dir, s);
    return s;
}

} // namespace chuteflow::app
