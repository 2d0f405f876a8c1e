#include "sweep/sweep.hpp"

#include "app/run_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/sweep_file.hpp"
#include "sweep/local_pool.hpp"
#include "sweep/mpi_session.hpp"
#include "sweep/phase_diagram.hpp"
#include "sweep/point_runner.hpp"
#include "sweep/refinement.hpp"
#include "sweep/slurm_scripts.hpp"
#include "sweep/sweep_progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace chuteflow::sweep {

namespace fs = std::filesystem;

namespace {

int cores() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Threads per point for MPI ranks, SLURM tasks and --point: the sweep file's, or where it
// leaves it to us (0) a SLURM task's CPUs, else one (ranks and array tasks are usually laid
// out one per core).
std::int64_t threads_per_point(const io::SweepSpec& spec) {
    if (spec.threads_per_point > 0) return spec.threads_per_point;
    if (const char* c = std::getenv("SLURM_CPUS_PER_TASK")) return std::max(1, std::atoi(c));
    return 1;
}

void write_resolved_sweep(const SweepPlan& plan, const std::string& out_dir) {
    fs::create_directories(out_dir);
    io::write_file_atomically((fs::path(out_dir) / kSweepFile).string(),
                              io::sweep_to_toml(plan.spec));
}

void report_tables(const SweepTables& t, const std::string& out_dir, std::ostream* log) {
    if (!log) return;
    std::size_t finished = 0;
    for (const auto& r : t.rows) finished += r.status == "finished";
    *log << fmt::format("chuteflow sweep: {}/{} points finished; wrote {}/{} and {}/{}\n", finished,
                        t.rows.size(), out_dir, kPhaseDiagramFile, out_dir, kScalingFile);
}

// The refinement's next points (sweep/refinement.hpp), from the regimes of the finished
// points of the primary chain (a descending chain's points are its hysteresis check).
std::vector<std::pair<double, double>> next_refinement(const SweepPlan& plan,
                                                       const std::string& out_dir) {
    if (plan.spec.refine_angle_step <= 0) return {};
    const SweepTables t = collect_sweep(plan, out_dir);
    const bool only_down = plan.spec.chain == "descending";
    std::vector<LabelledPoint> points;
    for (const PointRow& r : t.rows) {
        if (r.point->descending != only_down) continue;
        const std::string label = r.status == "finished" && r.summary && r.summary->regime
                                      ? r.summary->regime->label
                                      : std::string();
        points.push_back({r.point->angle_deg, r.point->mass_holdup, label});
    }
    const double origin =
        *std::min_element(plan.spec.angles_deg.begin(), plan.spec.angles_deg.end());
    return refinement(points, {plan.spec.refine_angle_step, origin, plan.spec.refine_mass_holdups});
}

// Adds the refinement's next points to the sweep; false when there are none.
bool refine(io::SweepSpec& spec, const SweepPlan& plan, const std::string& out_dir,
            std::ostream* log) {
    const auto added = next_refinement(plan, out_dir);
    if (added.empty()) return false;
    std::string names;
    for (const auto& [a, h] : added) {
        spec.extra_points.emplace_back(a, h);
        names += fmt::format(" theta{}_H{}", a, h);
    }
    if (log)
        *log << fmt::format("chuteflow sweep: refinement adds {} points:{}\n", added.size(), names);
    return true;
}

SweepResult run_one_point(const SweepPlan& plan, const SweepOptions& o) {
    if (*o.point >= plan.points.size())
        throw io::ConfigError(fmt::format("--point {}: the sweep has {} points (0 to {})", *o.point,
                                          plan.points.size(), plan.points.size() - 1));
    const SweepPoint& p = plan.points[*o.point];
    const PointResult r = run_point(plan, p, o.out_dir, o.stop_requested);
    SweepResult out;
    out.interrupted = r.outcome == PointOutcome::interrupted;
    out.failed = r.outcome == PointOutcome::failed;
    if (o.log)
        *o.log << fmt::format("chuteflow sweep: point {} ({}): {}\n", *o.point, p.name,
                              r.outcome == PointOutcome::failed             ? "error: " + r.message
                              : r.outcome == PointOutcome::interrupted      ? "interrupted"
                              : r.outcome == PointOutcome::already_finished ? "already finished"
                                                                            : "finished");
    return out;
}

SweepResult run_mpi(io::SweepSpec spec, const SweepOptions& o) {
    MpiSession mpi;
    SweepResult out;
    // The grid, then each refinement round (every rank plans it alike from the same files).
    while (true) {
        const SweepPlan plan = plan_sweep(spec, threads_per_point(spec));
        if (mpi.rank() == 0) write_resolved_sweep(plan, o.out_dir);
        mpi.barrier();
        // Round-robin over the grid: neighbouring points (similar cost) go to different ranks; a
        // chain's points stay on one rank, in their order.
        std::vector<double> work;
        std::vector<std::size_t> mine;
        const auto groups = plan.groups();
        for (std::size_t g = static_cast<std::size_t>(mpi.rank()); g < groups.size();
             g += static_cast<std::size_t>(mpi.size()))
            for (std::size_t i : groups[g]) {
                mine.push_back(i);
                work.push_back(point_work(plan.points[i]));
            }
        if (mpi.rank() == 0 && o.log)
            *o.log << fmt::format("chuteflow sweep: {} points over {} MPI ranks x {} threads -> {} "
                                  "(rank 0 reports its own points; each point's run.log has its "
                                  "progress)\n",
                                  plan.points.size(), mpi.size(), plan.spec.threads_per_point,
                                  o.out_dir);
        SweepProgress progress(mpi.rank() == 0 ? o.log : nullptr, false, mine.size(), work);
        int failed = 0, interrupted = 0;
        for (std::size_t k = 0; k < mine.size(); ++k) {
            if (o.stop_requested && o.stop_requested->load()) break;
            const SweepPoint& p = plan.points[mine[k]];
            const PointResult r = run_point(plan, p, o.out_dir, o.stop_requested);
            failed += r.outcome == PointOutcome::failed;
            interrupted += r.outcome == PointOutcome::interrupted;
            if (r.outcome == PointOutcome::failed && o.log)
                *o.log << fmt::format("chuteflow sweep: rank {}: {} FAILED: {}\n", mpi.rank(),
                                      p.name, r.message);
            // A point finished earlier took no time now: it does not count towards the rate.
            const char* what = r.outcome == PointOutcome::failed             ? "FAILED"
                               : r.outcome == PointOutcome::interrupted      ? "interrupted"
                               : r.outcome == PointOutcome::already_finished ? "already finished"
                                                                             : "done";
            progress.done(k, p.name, fmt::format("{} on rank {}", what, mpi.rank()), 0,
                          r.outcome == PointOutcome::finished);
        }
        out.failed += static_cast<std::size_t>(mpi.sum(failed));
        out.interrupted = mpi.sum(interrupted) > 0;
        mpi.barrier();
        if (mpi.rank() == 0) report_tables(write_sweep_tables(plan, o.out_dir), o.out_dir, o.log);
        if (out.interrupted || !refine(spec, plan, o.out_dir, mpi.rank() == 0 ? o.log : nullptr))
            return out;
    }
}

SweepResult run_local(io::SweepSpec spec, const SweepOptions& o) {
    std::int64_t threads = spec.threads_per_point;
    int jobs = o.jobs;
    if (jobs <= 0)
        jobs = std::max(1, cores() / static_cast<int>(std::max<std::int64_t>(1, threads)));
    if (threads <= 0) threads = std::max(1, cores() / jobs);
    SweepResult out;
    // The sweep planned as it now stands, written down, and its points still to run.
    const auto resolve = [&] {
        PoolGrowth g{plan_sweep(spec, threads), {}};
        write_resolved_sweep(g.plan, o.out_dir);
        for (std::size_t i = 0; i < g.plan.points.size(); ++i)
            if (!point_finished(g.plan, g.plan.points[i], o.out_dir)) g.indices.push_back(i);
        return g;
    };
    // The grid, then each refinement round, until the refinement adds nothing.
    while (true) {
        SweepPlan plan = plan_sweep(spec, threads);
        // Resumed: what finished before may already ask for points.
        while (refine(spec, plan, o.out_dir, o.log)) plan = plan_sweep(spec, threads);
        PoolGrowth round = resolve();
        plan = std::move(round.plan);
        const std::vector<std::size_t>& todo = round.indices;
        if (o.log)
            *o.log << fmt::format(
                "chuteflow sweep: {} points ({} already finished), {} workers x {} "
                "threads -> {}\n",
                plan.points.size(), plan.points.size() - todo.size(), jobs, threads, o.out_dir);
        PoolOptions pool{o.executable,    (fs::path(o.out_dir) / kSweepFile).string(),
                         o.out_dir,       jobs,
                         o.log,           o.log_is_terminal,
                         o.stop_requested};
        // A refinement round after each point, on what has finished: the pairs that differ
        // get their points at once (a holdup's, while another holdup's chain still runs), the
        // pairs waiting for a label later.
        const GrowPool grow = [&](const SweepPlan& current) -> std::optional<PoolGrowth> {
            if (!refine(spec, current, o.out_dir, o.log)) return std::nullopt;
            return resolve();
        };
        const PoolResult r = run_local_pool(plan, todo, pool, grow);
        const SweepPlan grown = plan_sweep(spec, threads);
        report_tables(write_sweep_tables(grown, o.out_dir), o.out_dir, o.log);
        if (o.log)
            for (const auto& f : r.failures) *o.log << "chuteflow sweep: failed: " << f << '\n';
        out.interrupted = r.stopped;
        out.failed += r.failed;
        if (r.stopped || !refine(spec, grown, o.out_dir, o.log)) return out;
    }
}

} // namespace

SweepResult run_sweep(SweepOptions o) {
    io::SweepSpec spec = io::load_sweep(o.sweep_file);
    if (o.out_dir.empty()) o.out_dir = (fs::path("runs") / fs::path(o.sweep_file).stem()).string();
    if (o.point) {
        return run_one_point(plan_sweep(spec, threads_per_point(spec)), o);
    }
    if (o.emit_slurm) {
        // One refinement round from what has finished (emit again after the array ends).
        io::SweepSpec refined = spec;
        refine(refined, plan_sweep(spec, threads_per_point(spec)), o.out_dir, o.log);
        const SweepPlan plan = plan_sweep(refined, threads_per_point(refined));
        write_resolved_sweep(plan, o.out_dir);
        write_slurm_scripts(plan, o.out_dir, o.executable);
        if (o.log)
            *o.log << fmt::format("chuteflow sweep: wrote {0}/sweep.slurm ({1} array tasks), "
                                  "{0}/aggregate.slurm and {0}/submit.sh; submit with: bash "
                                  "{0}/submit.sh\n",
                                  o.out_dir, plan.groups().size());
        return {};
    }
    if (launched_by_mpi()) return run_mpi(spec, o);
    return run_local(spec, o);
}

bool is_sweep_directory(const std::string& dir) {
    return fs::exists(fs::path(dir) / kSweepFile);
}

std::size_t analyze_sweep_directory(const std::string& dir, std::ostream* log) {
    const io::SweepSpec spec = io::load_sweep((fs::path(dir) / kSweepFile).string());
    const SweepTables t = write_sweep_tables(plan_sweep(spec, spec.threads_per_point), dir, true);
    report_tables(t, dir, log);
    std::size_t with_results = 0;
    for (const auto& r : t.rows) with_results += r.summary.has_value();
    return with_results;
}

} // namespace chuteflow::sweep
