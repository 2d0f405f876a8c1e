#include "sweep/phase_diagram.hpp"

#include "app/run_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace chuteflow::sweep {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
    return std::isfinite(v) ? fmt::format("{}", v) : "";
}

bool supported(const analysis::Summary& s) {
    return s.regime && (s.regime->label == "C" || s.regime->label == "A");
}

io::JsonObject fit_json(const std::string& model, const analysis::LeastSquaresFit& fit,
                        const std::vector<std::string>& names) {
    io::JsonObject j;
    j.string("model", model);
    j.integer("points", fit.points);
    j.boolean("converged", fit.converged);
    for (std::size_t k = 0; k < names.size(); ++k) {
        const bool have = fit.converged && k < fit.params.size();
        j.number(names[k], have ? fit.params[k] : NAN);
        j.number(names[k] + "_err", have ? fit.errors[k] : NAN);
    }
    j.number("residual_rms", fit.converged ? fit.residual_rms : NAN);
    return j;
}

} // namespace

SweepTables collect_sweep(const SweepPlan& plan, const std::string& out_dir,
                          bool rewrite_summaries) {
    SweepTables t;
    std::vector<analysis::ScalingPoint> scaling;
    t.scaling_names.clear();
    for (const SweepPoint& p : plan.points) {
        PointRow row;
        row.point = &p;
        if (p.predecessor) row.start = plan.points[*p.predecessor].name;
        const std::string dir = plan.point_dir(out_dir, p);
        if (!fs::exists(fs::path(dir) / app::kTimeseriesFile)) {
            row.status = "not started";
        } else {
            try {
                row.summary = app::summarize_run_directory(dir);
                if (rewrite_summaries) app::write_summary(dir, *row.summary);
                row.status = point_finished(plan, p, out_dir) ? "finished" : "unfinished";
            } catch (const std::exception& e) {
                row.status = std::string("unreadable: ") + e.what();
            }
        }
        if (row.summary) {
            const analysis::Summary& s = *row.summary;
            scaling.push_back({p.angle_deg, p.mass_holdup, s.fit.v_limit, s.fit.tau, s.window_end,
                               s.fit.converged, s.com_z.value, supported(s)});
            t.scaling_names.push_back(p.name);
        }
        t.rows.push_back(std::move(row));
    }
    const io::Config& base = plan.points.front().config;
    t.scaling =
        analysis::analyze_scaling(scaling, base.geometry.width, base.wall.friction,
                                  {plan.spec.scaling_min_angle, plan.spec.scaling_max_angle});
    return t;
}

namespace {
// Why a finished point stopped: "steady" when run.stop_when_steady ended it before its
// run.duration (the energy steady over one window, then one more window averaged), "rest"
// when so ended with the bed at rest (analysis::at_rest_over_last), "duration"
// when it ran to its end (the cap).
std::string stop_reason(const SweepPoint& p, const analysis::Summary& s,
                        const std::string& status) {
    if (status != "finished") return "";
    // run.stop_when_known says it itself: saturated, rest or cap.
    if (s.stop) return analysis::stop_reason_name(s.stop->reason);
    const double duration = p.config.run.duration;
    if (s.window_end >= duration * (1.0 - 1e-9)) return "duration";
    return s.steady_at_rest ? "rest" : "steady";
}
} // namespace

std::string phase_diagram_csv(const SweepTables& t) {
    std::string out = "angle_deg,mass_holdup,N,V_L,tau,mu_b,mu_w,com_z,median_z,"
                      "wall_weight_ratio,regime,steady,V_L_err,tau_err,mu_b_err,mu_w_err,"
                      "com_z_err,median_z_err,wall_weight_ratio_err,regime_ambiguous,t_end,"
                      "stop,status,dir,start,hysteretic\n";
    // Hysteresis: the ascending and the descending chain's points at one (angle, holdup) in
    // different regimes (1), the same (0); empty without both.
    const auto label = [](const PointRow& r) {
        return r.summary && r.summary->regime && r.status == "finished" ? r.summary->regime->label
                                                                        : std::string();
    };
    const auto hysteretic = [&](const PointRow& r) -> std::string {
        for (const PointRow& o : t.rows) {
            if (&o == &r || o.point->descending == r.point->descending ||
                o.point->angle_deg != r.point->angle_deg ||
                o.point->mass_holdup != r.point->mass_holdup)
                continue;
            if (label(r).empty() || label(o).empty()) return "";
            return label(r) != label(o) ? "1" : "0";
        }
        return "";
    };
    for (const PointRow& r : t.rows) {
        out += fmt::format("{},{},", r.point->angle_deg, r.point->mass_holdup);
        if (r.summary) {
            const analysis::Summary& s = *r.summary;
            out += fmt::format(
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", s.grains,
                num(s.if_saturation_seen(s.fit.v_limit)), num(s.if_saturation_seen(s.fit.tau)),
                num(s.mu_b.value), num(s.mu_w.value), num(s.com_z.value), num(s.median_z.value),
                num(s.wall_weight_ratio.value), s.regime ? s.regime->label : "",
                s.steady.steady ? 1 : 0, num(s.if_saturation_seen(s.fit.v_limit_err)),
                num(s.if_saturation_seen(s.fit.tau_err)), num(s.mu_b.error), num(s.mu_w.error),
                num(s.com_z.error), num(s.median_z.error), num(s.wall_weight_ratio.error),
                s.regime && s.regime->ambiguous ? 1 : 0, num(s.window_end));
            out += stop_reason(*r.point, s, r.status) + ",";
        } else {
            out += std::string(20, ',');
        }
        // Statuses and names hold no commas or quotes.
        out += fmt::format("{},{},{},{}\n", r.status, r.point->name, r.start, hysteretic(r));
    }
    return out;
}

std::string scaling_json(const SweepTables& t) {
    const analysis::ScalingAnalysis& s = t.scaling;
    io::JsonObject j;
    j.string("selection",
             fmt::format("velocity law: points that flow and saturate (V(t) fit converged, V_L > "
                         "0, tau > 0, run at least {} tau) with the angle in [{}, {}] deg; centre "
                         "of mass: those of them in regime C or A",
                         analysis::kSaturatedTaus, s.range.min_angle_deg, s.range.max_angle_deg));
    j.number("angle_min_deg", s.range.min_angle_deg);
    j.number("angle_max_deg", s.range.max_angle_deg);
    io::JsonObject selected;
    for (std::size_t k = 0; k < t.scaling_names.size() && k < s.velocity_exclusion.size(); ++k)
        selected.string(t.scaling_names[k],
                        s.velocity_exclusion[k].empty() ? "entered" : s.velocity_exclusion[k]);
    j.object("velocity_points_selection", selected);
    j.integer("velocity_points", s.velocity_points);
    j.boolean("alpha_determined", s.alpha_determined);
    j.object("velocity",
             fit_json("V_L = H^alpha (A sin(theta) + B)", s.velocity, {"alpha", "A", "B"}));
    j.object("velocity_alpha_quarter",
             fit_json("V_L = H^(1/4) (A sin(theta) + B)", s.velocity_quarter, {"A", "B"}));
    j.integer("supported_points", s.supported_points);
    j.object("centre_of_mass",
             fit_json("C_M = a tan(theta) + b(H), one b per holdup", s.com_line, {"a"}));
    io::JsonObject intercepts;
    for (const auto& h : s.intercepts) {
        io::JsonObject b;
        b.integer("points", h.points);
        b.number("b", h.b);
        b.number("b_err", h.b_err);
        intercepts.object(fmt::format("H{}", h.mass_holdup), b);
    }
    j.object("centre_of_mass_intercepts", intercepts);
    j.number("W_over_2mu_m", s.expected_com_slope);
    j.number("a_over_W_over_2mu_m",
             s.com_line.converged ? s.com_line.params[0] / s.expected_com_slope : NAN);
    return j.text();
}

SweepTables write_sweep_tables(const SweepPlan& plan, const std::string& out_dir,
                               bool rewrite_summaries) {
    SweepTables t = collect_sweep(plan, out_dir, rewrite_summaries);
    io::write_file_atomically((fs::path(out_dir) / kPhaseDiagramFile).string(),
                              phase_diagram_csv(t));
    io::write_file_atomically((fs::path(out_dir) / kScalingFile).string(), scaling_json(t));
    return t;
}

} // namespace chuteflow::sweep
