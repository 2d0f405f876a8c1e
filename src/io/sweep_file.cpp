#include "io/sweep_file.hpp"

#include "io/config.hpp"
#include "io/toml_document.hpp"
#include "io/whole_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace chuteflow::io {

namespace {

[[noreturn]] void refuse(const std::string& source, const std::string& key,
                         const std::string& what) {
    throw ConfigError(fmt::format("{}: {}: {}", source, key, what));
}

double number(const toml::node& node, const std::string& source, const std::string& key) {
    if (auto v = node.value_exact<double>()) return *v;
    if (auto v = node.value_exact<std::int64_t>()) return static_cast<double>(*v);
    refuse(source, key, "must be a number");
}

// A list of values, or an inclusive range { start, stop, step }.
std::vector<double> values(const toml::node* node, const std::string& source,
                           const std::string& key) {
    if (!node) refuse(source, key, "missing (a list, or { start, stop, step })");
    std::vector<double> out;
    if (const auto* array = node->as_array()) {
        for (const auto& v : *array) out.push_back(number(v, source, key));
    } else if (const auto* range = node->as_table()) {
        for (const auto& [k, v] : *range)
            if (k != "start" && k != "stop" && k != "step")
                refuse(source, fmt::format("{}.{}", key, k.str()),
                       "unknown key (start, stop, step)");
        const auto get = [&](const char* k) {
            const toml::node* n = range->get(k);
            if (!n) refuse(source, fmt::format("{}.{}", key, k), "missing");
            return number(*n, source, fmt::format("{}.{}", key, k));
        };
        const double start = get("start"), stop = get("stop"), step = get("step");
        if (!(step > 0)) refuse(source, key + ".step", "must be positive");
        if (stop < start) refuse(source, key + ".stop", "must not be below start");
        const auto count = static_cast<long>(std::floor((stop - start) / step + 1e-9)) + 1;
        if (count > 100000) refuse(source, key, "more than 100000 values");
        // start + k step, not repeated additions: 0.1-steps stay exact at the ends.
        for (long k = 0; k < count; ++k) out.push_back(start + static_cast<double>(k) * step);
    } else {
        refuse(source, key, "must be a list or { start, stop, step }");
    }
    if (out.empty()) refuse(source, key, "is empty");
    for (std::size_t i = 0; i < out.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (out[i] == out[j]) refuse(source, key, fmt::format("{} appears twice", out[i]));
    return out;
}

} // namespace

SweepSpec parse_sweep(const std::string& text, const std::string& source_name,
                      const std::string& base_dir) {
    toml::table root = parse_toml(text, source_name);
    for (const auto& [k, v] : root)
        if (k != "base" && k != "angles_deg" && k != "mass_holdups" && k != "threads_per_point" &&
            k != "overrides" && k != "scaling_angles_deg" && k != "chain" &&
            k != "chain_velocity" && k != "refine" && k != "points")
            refuse(source_name, std::string(k.str()),
                   "unknown key (base, angles_deg, mass_holdups, threads_per_point, overrides, "
                   "scaling_angles_deg, chain, chain_velocity, refine, points)");
    SweepSpec s;
    s.source = source_name;
    const auto base = root["base"].value_exact<std::string>();
    if (!base || base->empty()) refuse(source_name, "base", "missing (a run configuration file)");
    std::filesystem::path p(*base);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    s.base = std::filesystem::absolute(p).lexically_normal().string();
    // The error_code overload: a name the system refuses (too long, a loop) is a refusal of
    // the key, not an exception of another type.
    std::error_code ec;
    if (!std::filesystem::exists(s.base, ec))
        refuse(source_name, "base",
               ec ? fmt::format("{} cannot be read: {}", s.base, ec.message())
                  : fmt::format("{} does not exist", s.base));
    s.angles_deg = values(root.get("angles_deg"), source_name, "angles_deg");
    for (double a : s.angles_deg)
        if (!(a >= 0 && a < 90))
            refuse(source_name, "angles_deg", fmt::format("{} is not in [0, 90)", a));
    s.mass_holdups = values(root.get("mass_holdups"), source_name, "mass_holdups");
    for (double h : s.mass_holdups)
        if (!(h > 0)) refuse(source_name, "mass_holdups", fmt::format("{} is not positive", h));
    if (const toml::node* t = root.get("threads_per_point")) {
        const auto v = t->value_exact<std::int64_t>();
        if (!v || *v < 0) refuse(source_name, "threads_per_point", "must be an integer >= 0");
        s.threads_per_point = *v;
    }
    if (const toml::node* o = root.get("overrides")) {
        const auto* array = o->as_array();
        if (!array) refuse(source_name, "overrides", "must be a list of \"section.key=value\"");
        for (const auto& v : *array) {
            const auto str = v.value_exact<std::string>();
            if (!str) refuse(source_name, "overrides", "must be a list of \"section.key=value\"");
            s.overrides.push_back(*str);
        }
    }
    if (const toml::node* r = root.get("scaling_angles_deg")) {
        const auto* array = r->as_array();
        std::vector<double> range;
        if (array)
            for (const auto& v : *array)
                if (const auto d = v.value<double>()) range.push_back(*d);
        if (!array || range.size() != 2 || array->size() != 2 || !(range[0] < range[1]))
            refuse(source_name, "scaling_angles_deg", "must be [lowest, highest] in degrees");
        s.scaling_min_angle = range[0];
        s.scaling_max_angle = range[1];
    }
    if (const toml::node* c = root.get("chain")) {
        const auto v = c->value_exact<std::string>();
        if (!v || (*v != "none" && *v != "ascending" && *v != "descending" && *v != "both"))
            refuse(source_name, "chain",
                   "must be \"none\", \"ascending\", \"descending\" or \"both\"");
        s.chain = *v;
    }
    if (const toml::node* c = root.get("chain_velocity")) {
        const auto v = c->value_exact<std::string>();
        if (!v || (*v != "kept" && *v != "paper_law"))
            refuse(source_name, "chain_velocity", "must be \"kept\" or \"paper_law\"");
        s.chain_velocity = *v;
    }
    if (const toml::node* r = root.get("refine")) {
        const auto* table = r->as_table();
        if (!table) refuse(source_name, "refine", "must be { angle_step, mass_holdups }");
        for (const auto& [k, v] : *table)
            if (k != "angle_step" && k != "mass_holdups")
                refuse(source_name, fmt::format("refine.{}", k.str()),
                       "unknown key (angle_step, mass_holdups)");
        const toml::node* step = table->get("angle_step");
        if (!step) refuse(source_name, "refine.angle_step", "missing");
        s.refine_angle_step = number(*step, source_name, "refine.angle_step");
        if (!(s.refine_angle_step > 0))
            refuse(source_name, "refine.angle_step", "must be positive");
        if (const toml::node* h = table->get("mass_holdups")) {
            s.refine_mass_holdups = values(h, source_name, "refine.mass_holdups");
            for (double v : s.refine_mass_holdups)
                if (!(v > 0))
                    refuse(source_name, "refine.mass_holdups",
                           fmt::format("{} is not positive", v));
        }
    }
    if (const toml::node* pts = root.get("points")) {
        const auto* array = pts->as_array();
        if (!array) refuse(source_name, "points", "must be a list of [angle_deg, mass_holdup]");
        for (const auto& v : *array) {
            const auto* pair = v.as_array();
            if (!pair || pair->size() != 2)
                refuse(source_name, "points", "must be a list of [angle_deg, mass_holdup]");
            const double a = number(*pair->get(0), source_name, "points");
            const double h = number(*pair->get(1), source_name, "points");
            if (!(a >= 0 && a < 90) || !(h > 0))
                refuse(source_name, "points", fmt::format("[{}, {}] is not a point", a, h));
            s.extra_points.emplace_back(a, h);
        }
    }
    return s;
}

SweepSpec load_sweep(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw ConfigError(fmt::format("{}: is a directory, not a configuration file", path));
    const auto text = read_whole_file(path);
    if (!text) throw ConfigError(fmt::format("{}: cannot open the sweep file", path));
    const auto dir = std::filesystem::absolute(path).parent_path().string();
    return parse_sweep(*text, path, dir);
}

std::string sweep_to_toml(const SweepSpec& s) {
    toml::table t;
    t.insert("base", s.base);
    toml::array angles, holdups, overrides;
    for (double a : s.angles_deg) angles.push_back(a);
    for (double h : s.mass_holdups) holdups.push_back(h);
    for (const auto& o : s.overrides) overrides.push_back(o);
    t.insert("angles_deg", angles);
    t.insert("mass_holdups", holdups);
    t.insert("threads_per_point", s.threads_per_point);
    t.insert("overrides", overrides);
    t.insert("scaling_angles_deg", toml::array{s.scaling_min_angle, s.scaling_max_angle});
    t.insert("chain", s.chain);
    t.insert("chain_velocity", s.chain_velocity);
    if (s.refine_angle_step > 0) {
        toml::table refine{{"angle_step", s.refine_angle_step}};
        toml::array fine;
        for (double h : s.refine_mass_holdups) fine.push_back(h);
        if (!fine.empty()) refine.insert("mass_holdups", fine); // an empty list is refused
        t.insert("refine", refine);
    }
    toml::array points;
    for (const auto& [a, h] : s.extra_points) points.push_back(toml::array{a, h});
    t.insert("points", points);
    std::ostringstream out;
    out << "# The resolved sweep (chuteflow sweep); `chuteflow analyze` on this directory reads "
           "it.\n"
        << t << '\n';
    return out.str();
}

} // namespace chuteflow::io
