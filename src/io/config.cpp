#include "io/config.hpp"

#include "core/skin_choice.hpp"
#include "core/time_step.hpp"

#include "io/toml_document.hpp"
#include "io/whole_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <system_error>
#include <variant>

namespace chuteflow::io {

namespace {

using Target = std::variant<double*, bool*, std::int64_t*, std::string*, std::optional<double>*,
                            std::optional<std::int64_t>*>;

// A check on a value; returns an empty string when it holds, else what is required.
using Check = std::function<std::string(double)>;

struct Binding {
    const char* section;
    const char* key;
    Target target;
    Check check;
};

Check positive() {
    return [](double v) { return v > 0.0 ? "" : std::string("must be positive"); };
}
Check non_negative() {
    return [](double v) { return v >= 0.0 ? "" : std::string("must be zero or positive"); };
}
Check restitution() {
    return [](double v) { return v > 0.0 && v <= 1.0 ? "" : std::string("must be in (0, 1]"); };
}
Check unit_interval_open() {
    return [](double v) { return v >= 0.0 && v < 1.0 ? "" : std::string("must be in [0, 1)"); };
}
Check poisson_ratio() {
    return [](double v) { return v >= 0.0 && v < 0.5 ? "" : std::string("must be in [0, 0.5)"); };
}
Check angle() {
    return [](double v) { return v >= 0.0 && v < 90.0 ? "" : std::string("must be in [0, 90)"); };
}
// Channel sizes: positive, and at most kMaxExtent (beyond, the lattice and the cell grid
// would not fit in memory; sizes come as doubles, counts are taken from them).
constexpr double kMaxExtent = 1.0e7;
Check extent() {
    return [](double v) {
        if (!(v > 0.0)) return std::string("must be positive");
        return v <= kMaxExtent
                   ? std::string()
                   : fmt::format("must be at most {:g} D (this version's limit)", kMaxExtent);
    };
}
// Bins finer than this are no coarse-graining (the finest the regime classifier reads is
// a quarter of a grain), and their grid outgrows memory: 1e-4 D bins of the paper's channel
// would be 7e5 columns (bad_alloc); at 0.05 D its maps stay under ~1 GB.
constexpr double kMinFieldBin = 0.05;
Check at_least(double least, const char* unit) {
    return [least, unit](double v) {
        return v >= least ? std::string() : fmt::format("must be at least {} {}", least, unit);
    };
}
Check any() {
    return [](double) { return std::string(); };
}

// The one list of keys: parsing, validation and writing all walk it.
std::vector<Binding> bindings(Config& c) {
    return {
        {"geometry", "length", &c.geometry.length, extent()},
        {"geometry", "width", &c.geometry.width, extent()},
        {"geometry", "periodic_y", &c.geometry.periodic_y, any()},
        {"flow", "angle_deg", &c.flow.angle_deg, angle()},
        {"flow", "mass_holdup", &c.flow.mass_holdup, positive()},
        {"flow", "particles", &c.flow.particles, positive()},
        {"grains", "diameter", &c.grains.diameter, positive()},
        {"grains", "polydispersity", &c.grains.polydispersity, unit_interval_open()},
        {"contact", "law", &c.contact.law, any()},
        {"contact", "stiffness", &c.contact.stiffness, positive()},
        {"contact", "youngs_modulus", &c.contact.youngs_modulus, positive()},
        {"contact", "poisson_ratio", &c.contact.poisson_ratio, poisson_ratio()},
        {"contact", "restitution_speed", &c.contact.restitution_speed, positive()},
        {"contact", "restitution", &c.contact.restitution, restitution()},
        {"contact", "friction", &c.contact.friction, non_negative()},
        {"contact", "tangential_stiffness_ratio", &c.contact.tangential_stiffness_ratio,
         positive()},
        {"contact", "tangential_damping_ratio", &c.contact.tangential_damping_ratio,
         non_negative()},
        {"contact", "rolling_friction", &c.contact.rolling_friction, non_negative()},
        {"base", "kind", &c.base.kind, any()},
        {"base", "grain_diameter", &c.base.grain_diameter, positive()},
        {"wall", "restitution", &c.wall.restitution, restitution()},
        {"wall", "friction", &c.wall.friction, non_negative()},
        {"wall", "rolling_friction", &c.wall.rolling_friction, non_negative()},
        {"run", "duration", &c.run.duration, positive()},
        {"run", "dt", &c.run.dt, non_negative()},
        {"run", "steps_per_contact", &c.run.steps_per_contact,
         at_least(core::kMinStepsPerContact, "steps")},
        {"run", "skin", &c.run.skin, non_negative()},
        {"run", "seed", &c.run.seed, non_negative()},
        {"run", "threads", &c.run.threads, non_negative()},
        {"run", "stop_when_steady", &c.run.stop_when_steady, any()},
        {"run", "stop_when_known", &c.run.stop_when_known, any()},
        {"init", "file", &c.init.file, any()},
        {"init", "temperature", &c.init.temperature, non_negative()},
        {"init", "packing", &c.init.packing, any()},
        {"init", "velocity_scale", &c.init.velocity_scale, positive()},
        {"output", "sample_interval", &c.output.sample_interval, positive()},
        {"output", "field_window", &c.output.field_window, non_negative()},
        {"output", "field_bin", &c.output.field_bin, at_least(kMinFieldBin, "D")},
        {"output", "temperature_window", &c.output.temperature_window, non_negative()},
        {"output", "snapshot_interval", &c.output.snapshot_interval, non_negative()},
        {"output", "frame_interval", &c.output.frame_interval, non_negative()},
        {"output", "checkpoint_interval", &c.output.checkpoint_interval, non_negative()},
    };
}

std::string type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a number";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    default:
        return "a date or time";
    }
}

[[noreturn]] void fail(const Binding& b, const std::string& what) {
    throw ConfigError(fmt::format("{}.{}: {}", b.section, b.key, what));
}

double as_number(const Binding& b, const toml::node& n) {
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    if (auto d = n.value_exact<double>()) {
        if (!std::isfinite(*d)) fail(b, "must be finite");
        return *d;
    }
    fail(b, "expected a number, got " + type_name(n));
}

std::int64_t as_integer(const Binding& b, const toml::node& n) {
    if (auto i = n.value_exact<std::int64_t>()) return *i;
    fail(b, "expected an integer, got " + type_name(n));
}

void assign(const Binding& b, const toml::node& n) {
    auto checked = [&](double v) {
        if (const std::string problem = b.check(v); !problem.empty())
            fail(b, fmt::format("{}, got {}", problem, v));
        return v;
    };
    std::visit(
        [&](auto* target) {
            using T = std::remove_pointer_t<decltype(target)>;
            if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) {
                *target = checked(as_number(b, n));
            } else if constexpr (std::is_same_v<T, std::int64_t> ||
                                 std::is_same_v<T, std::optional<std::int64_t>>) {
                const std::int64_t v = as_integer(b, n);
                checked(static_cast<double>(v));
                *target = v;
            } else if constexpr (std::is_same_v<T, bool>) {
                auto v = n.value_exact<bool>();
                if (!v) fail(b, "expected true or false, got " + type_name(n));
                *target = *v;
            } else {
                auto v = n.value_exact<std::string>();
                if (!v) fail(b, "expected a string, got " + type_name(n));
                *target = *v;
            }
        },
        b.target);
}

void apply_override(toml::table& root, const std::string& assignment) {
    const auto eq = assignment.find('=');
    const auto dot = assignment.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq)
        throw ConfigError(fmt::format("--set {}: expected section.key=value", assignment));
    auto trim = [](std::string s) {
        const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
        return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    const std::string section = trim(assignment.substr(0, dot));
    const std::string key = trim(assignment.substr(dot + 1, eq - dot - 1));
    const std::string value = trim(assignment.substr(eq + 1));
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
        parsed.insert_or_assign("v", value); // a bare word: a string
    }
    if (!root.contains(section)) root.insert_or_assign(section, toml::table{});
    toml::table* tbl = root[section].as_table();
    if (!tbl)
        throw ConfigError(fmt::format("--set {}: '{}' is not a section", assignment, section));
    parsed["v"].node()->visit([&](auto&& v) { tbl->insert_or_assign(key, v); });
}

// The law's keys: its defaults filled in, the other law's refused.
void resolve_contact_law(Config::Contact& c) {
    const auto refuse = [&](const std::optional<double>& v, const char* key, const char* why) {
        if (v)
            throw ConfigError(
                fmt::format("contact.{}: not a key of contact.law = \"{}\" ({})", key, c.law, why));
    };
    if (c.law == "linear") {
        refuse(c.youngs_modulus, "youngs_modulus", "a key of law = \"hertz\"");
        refuse(c.poisson_ratio, "poisson_ratio", "a key of law = \"hertz\"");
        refuse(c.restitution_speed, "restitution_speed",
               "the linear law's restitution is the same at every impact speed");
        if (!c.stiffness) c.stiffness = kLinearStiffness;
        if (!c.tangential_stiffness_ratio)
            c.tangential_stiffness_ratio = kLinearTangentialStiffnessRatio;
    } else if (c.law == "hertz") {
        refuse(c.stiffness, "stiffness", "its stiffness comes from contact.youngs_modulus");
        refuse(c.tangential_stiffness_ratio, "tangential_stiffness_ratio",
               "Mindlin's k_t / k_n = 2 (1 - nu) / (2 - nu) comes from contact.poisson_ratio");
        if (!c.youngs_modulus) c.youngs_modulus = kHertzYoungsModulus;
        if (!c.poisson_ratio) c.poisson_ratio = kHertzPoissonRatio;
    } else {
        throw ConfigError(
            fmt::format("contact.law: must be \"linear\" or \"hertz\", got \"{}\"", c.law));
    }
}

// A bumpy base's glued grains default to the grains' size; a flat base has none.
void resolve_base(Config& c) {
    if (c.base.kind == "bumpy") {
        if (!c.base.grain_diameter) c.base.grain_diameter = c.grains.diameter;
    } else if (c.base.kind == "flat") {
        if (c.base.grain_diameter)
            throw ConfigError("base.grain_diameter: only with base.kind = \"bumpy\"");
    } else {
        throw ConfigError(
            fmt::format("base.kind: must be \"flat\" or \"bumpy\", got \"{}\"", c.base.kind));
    }
}

void cross_checks(Config& c) {
    resolve_contact_law(c.contact);
    resolve_base(c);
    if (c.flow.mass_holdup && c.flow.particles)
        throw ConfigError("flow.mass_holdup and flow.particles: give one of them, not both");
    if (c.run.stop_when_steady && c.run.stop_when_known)
        throw ConfigError("run.stop_when_known: one stopping rule at a time; remove "
                          "run.stop_when_steady");
    if (c.init.packing != "lattice" && c.init.packing != "random")
        throw ConfigError(fmt::format("init.packing: must be \"lattice\" or \"random\", got \"{}\"",
                                      c.init.packing));
    if (!c.init.file.empty() && c.init.packing != "lattice")
        throw ConfigError("init.packing: the grains come from init.file; remove init.packing");
    if (c.init.file.empty() && c.init.velocity_scale != 1.0)
        throw ConfigError("init.velocity_scale: scales the grains of an init.file; set init.file "
                          "or remove it");
    if (!c.init.file.empty() && (c.flow.mass_holdup || c.flow.particles))
        throw ConfigError(fmt::format("init.file: the grain count comes from the file; remove "
                                      "flow.{}",
                                      c.flow.mass_holdup ? "mass_holdup" : "particles"));
    const double d_max = c.grains.diameter * (1.0 + c.grains.polydispersity);
    // An automatic skin needs room for its smallest, core::SkinBounds::kMin.
    const double skin = c.run.skin > 0.0 ? c.run.skin : core::SkinBounds::kMin;
    const double range = 2.0 * (d_max + skin);
    if (c.geometry.length < range)
        throw ConfigError(fmt::format(
            "geometry.length: must be at least 2 (largest diameter + run.skin) = {}, got {}", range,
            c.geometry.length));
    if (c.geometry.periodic_y ? c.geometry.width < range : c.geometry.width < 1.05 * d_max)
        throw ConfigError(fmt::format("geometry.width: grains of diameter up to {} do not fit in "
                                      "a width of {}",
                                      d_max, c.geometry.width));
}

std::string format_value(const Target& t) {
    return std::visit(
        [](auto* v) -> std::string {
            using T = std::remove_pointer_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>)
                return fmt::format("{}", *v);
            else if constexpr (std::is_same_v<T, bool>)
                return *v ? "true" : "false";
            else if constexpr (std::is_same_v<T, std::int64_t>)
                return fmt::format("{}", *v);
            else if constexpr (std::is_same_v<T, std::string>) {
                toml::table t{{"v", *v}};
                std::ostringstream s;
                s << t;
                return s.str().substr(4); // "v = ..."
            } else {
                return v->has_value() ? fmt::format("{}", **v) : std::string();
            }
        },
        t);
}

} // namespace

Config parse_config(const std::string& text, const std::string& source_name,
                    const std::string& base_dir, const std::vector<std::string>& overrides) {
    toml::table root = parse_toml(text, source_name);
    // A relative init.file in the file is relative to the file; one given by --set, to the
    // working directory.
    if (auto file = root["init"]["file"].value<std::string>(); file && !file->empty()) {
        const std::filesystem::path p(*file);
        if (p.is_relative())
            root["init"].as_table()->insert_or_assign(
                "file", (std::filesystem::path(base_dir) / p).lexically_normal().string());
    }
    for (const auto& o : overrides) apply_override(root, o);

    Config c;
    const auto binds = bindings(c);
    for (const auto& [section_key, section_node] : root) {
        const std::string section(section_key.str());
        const toml::table* table = section_node.as_table();
        if (!table) throw ConfigError(fmt::format("{}: expected a [{}] section", section, section));
        for (const auto& [key_node, node] : *table) {
            const std::string key(key_node.str()); // (clang 14 cannot capture a binding)
            const auto it = std::find_if(binds.begin(), binds.end(), [&](const Binding& b) {
                return section == b.section && key == b.key;
            });
            if (it == binds.end())
                throw ConfigError(fmt::format("{}.{}: unknown key", section, key));
            assign(*it, node);
        }
    }
    if (!c.init.file.empty())
        c.init.file = std::filesystem::absolute(c.init.file).lexically_normal().string();
    cross_checks(c);
    return c;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
    std::error_code ec; // a name the system refuses is refused below, by the open
    if (std::filesystem::is_directory(path, ec))
        throw ConfigError(fmt::format("{}: is a directory, not a configuration file", path));
    const auto text = read_whole_file(path);
    if (!text) throw ConfigError(fmt::format("{}: cannot be opened", path));
    const auto dir = std::filesystem::absolute(path).parent_path().string();
    return parse_config(*text, path, dir, overrides);
}

std::string to_toml(const Config& config, const std::string& derived_comment) {
    Config c = config;
    std::string out = "# chuteflow resolved configuration: every key, defaults filled in.\n";
    std::string section;
    for (const auto& b : bindings(c)) {
        if (section != b.section) {
            section = b.section;
            out += fmt::format("\n[{}]\n", section);
        }
        const std::string value = format_value(b.target);
        if (!value.empty()) out += fmt::format("{} = {}\n", b.key, value);
        if (section == "flow" && std::string(b.key) == "particles" && !derived_comment.empty())
            out += fmt::format("# {}\n", derived_comment);
    }
    return out;
}

} // namespace chuteflow::io
