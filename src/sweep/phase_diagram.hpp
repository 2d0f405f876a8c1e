#pragma once
// The sweep's tables: phase_diagram.csv (one row per point, DESIGN.md's columns first, then
// error bars and the point's status) and scaling.json (analysis::analyze_scaling over the
// points), from the points' run directories: finished, unfinished (their summary so far)
// or not started (empty values).
#include "analysis/scaling.hpp"
#include "analysis/summary.hpp"
#include "sweep/sweep_plan.hpp"

#include <optional>
#include <string>
#include <vector>

namespace chuteflow::sweep {

struct PointRow {
    const SweepPoint* point = nullptr;
    std::string status; // finished, unfinished, not started, unreadable: <why>
    std::optional<analysis::Summary> summary;
    std::string start = "lattice"; // or the point it continued (a chain's predecessor)
};

struct SweepTables {
    std::vector<PointRow> rows;
    analysis::ScalingAnalysis scaling;
    std::vector<std::string> scaling_names; // the points given to the scaling analysis
};

// `rewrite_summaries`: also rewrite each point's summary.json from its files (as `analyze`
// does for a run), so that the points and the table agree after an analysis change.
SweepTables collect_sweep(const SweepPlan& plan, const std::string& out_dir,
                          bool rewrite_summaries = false);
std::string phase_diagram_csv(const SweepTables& tables);
std::string scaling_json(const SweepTables& tables);

// collect_sweep, then writes both files atomically into out_dir.
SweepTables write_sweep_tables(const SweepPlan& plan, const std::string& out_dir,
                               bool rewrite_summaries = false);

} // namespace chuteflow::sweep
