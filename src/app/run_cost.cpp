#include "app/run_cost.hpp"

#include "app/build_provenance.hpp"
#include "io/json_writer.hpp"
#include "io/run_files.hpp"

#include <cmath>

#include <sys/resource.h>

namespace chuteflow::app {

double process_cpu_s() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
}

namespace {

// The run's cost over all its segments: what each took, and the measured ones' core-seconds
// and rate (a run resumed from a checkpoint of an older build has an unmeasured first one).
void add_segments(io::JsonObject& j, const std::vector<io::RunSegment>& segments, double dt,
                  std::size_t grains) {
    std::vector<io::JsonObject> rows;
    double core_s = 0, cpu_s = 0;
    bool all_cpu = true; // every measured segment has its CPU time
    std::uint64_t measured_steps = 0, unmeasured_steps = 0;
    for (const io::RunSegment& s : segments) {
        io::JsonObject row;
        row.number("from_t", static_cast<double>(s.from_step) * dt);
        row.number("to_t", static_cast<double>(s.to_step) * dt);
        row.integer("steps", s.to_step - s.from_step);
        if (s.measured()) {
            row.integer("threads", s.threads);
            row.number("elapsed_s", s.elapsed_s);
            core_s += s.elapsed_s * s.threads;
            measured_steps += s.to_step - s.from_step;
            if (s.cpu_s >= 0) {
                row.number("cpu_s", s.cpu_s);
                cpu_s += s.cpu_s;
            } else {
                row.null("cpu_s");
                all_cpu = false;
            }
        } else {
            row.null("threads");
            row.null("elapsed_s");
            row.null("cpu_s");
            unmeasured_steps += s.to_step - s.from_step;
        }
        rows.push_back(row);
    }
    const auto per = [&](double seconds) {
        return seconds > 0
                   ? static_cast<double>(measured_steps) * static_cast<double>(grains) / seconds
                   : std::nan("");
    };
    j.array("segments", rows);
    j.number("core_s", core_s);
    j.number("grain_steps_per_core_s", per(core_s));
    // The CPU time's account (null unless every measured segment has it): the cost whatever
    // shared the machine.
    j.number("cpu_s", all_cpu ? cpu_s : std::nan(""));
    j.number("grain_steps_per_cpu_s", all_cpu ? per(cpu_s) : std::nan(""));
    j.integer("unmeasured_steps", unmeasured_steps);
}

} // namespace

std::string performance_json(const PreparedRun& run, const core::Engine& engine, double elapsed_s,
                             double grain_steps_per_s,
                             const std::vector<io::RunSegment>& segments) {
    io::JsonObject j;
    j.integer("threads", static_cast<std::size_t>(run.params.threads));
    j.integer("steps", engine.step());
    j.number("elapsed_s", elapsed_s);
    j.number("grain_steps_per_s", grain_steps_per_s);
    j.integer("neighbor_rebuilds", engine.rebuilds());
    j.number("list_skin", engine.list_skin()); // the last list's (run.skin 0: automatic)
    j.number("dt", run.params.dt);
    j.number("contact_time", run.contact_time);
    add_segments(j, segments, run.params.dt, engine.particles().size());
    io::provenance_json(j, build_provenance());
    return j.text();
}

} // namespace chuteflow::app
