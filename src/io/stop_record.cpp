#include "io/stop_record.hpp"
#include "io/whole_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace chuteflow::io {

namespace {
// TOML writes NaN as nan; full precision, so that the window read back is the run's.
std::string number(double v) {
    return std::isnan(v) ? "nan" : fmt::format("{:.17g}", v);
}
std::string label(const std::string& l) {
    return fmt::format("\"{}\"", l);
}
} // namespace

std::string stop_record_toml(const analysis::StopState& s) {
    std::string out = "# run.stop_when_known's record (analysis/stop_rule.hpp, docs/sweeps.md)\n";
    out += fmt::format("stop = \"{}\"\n", analysis::stop_reason_name(s.reason));
    out += fmt::format("averaging = {}\n", s.averaging);
    out += fmt::format("at_rest = {}\n", s.at_rest);
    out += fmt::format("saturated_at = {}\n", number(s.saturated_at));
    out += fmt::format("saturation_seen_at = {}\n", number(s.seen_at));
    out += fmt::format("half_window = {}\n", number(s.half));
    out += fmt::format("remaining_transient = {}\n", number(s.remaining));
    out += fmt::format("transient_tolerance = {}\n", number(s.tolerance));
    out += fmt::format("unmet = \"{}\"\n", s.unmet);
    out += fmt::format("first_half_regime = {}\n", label(s.first_half));
    out += fmt::format("second_half_regime = {}\n", label(s.second_half));
    out += fmt::format("least_window = {}\n", number(s.least_window));
    return out;
}

analysis::StopState parse_stop_record(const std::string& text, const std::string& source) {
    toml::table t;
    try {
        t = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        throw std::runtime_error(fmt::format("{}: {}", source, e.description()));
    }
    const auto need = [&](const char* key) -> const toml::node& {
        const toml::node* n = t.get(key);
        if (!n) throw std::runtime_error(fmt::format("{}: no key '{}'", source, key));
        return *n;
    };
    const auto num = [&](const char* key) {
        const toml::node& n = need(key);
        if (auto d = n.value<double>()) return *d;
        throw std::runtime_error(fmt::format("{}: {} is not a number", source, key));
    };
    const auto flag = [&](const char* key) {
        if (auto b = need(key).value_exact<bool>()) return *b;
        throw std::runtime_error(fmt::format("{}: {} is not a boolean", source, key));
    };
    const auto str = [&](const char* key) {
        if (auto s = need(key).value_exact<std::string>()) return *s;
        throw std::runtime_error(fmt::format("{}: {} is not a string", source, key));
    };
    analysis::StopState s;
    const std::string reason = str("stop");
    for (auto r : {analysis::StopReason::none, analysis::StopReason::saturated,
                   analysis::StopReason::rest, analysis::StopReason::cap})
        if (reason == analysis::stop_reason_name(r)) s.reason = r;
    if (reason != analysis::stop_reason_name(s.reason))
        throw std::runtime_error(
            fmt::format("{}: stop = \"{}\" is not a stop reason", source, reason));
    s.averaging = flag("averaging");
    s.at_rest = flag("at_rest");
    s.saturated_at = num("saturated_at");
    // Absent from the records of builds before a window could move on: there, the same.
    s.seen_at = t.get("saturation_seen_at") ? num("saturation_seen_at") : s.saturated_at;
    s.half = num("half_window");
    s.remaining = num("remaining_transient");
    s.tolerance = num("transient_tolerance");
    s.unmet = str("unmet");
    const std::string a = str("first_half_regime"), b = str("second_half_regime");
    s.first_half = a;
    s.second_half = b;
    s.least_window = num("least_window");
    return s;
}

std::optional<analysis::StopState> load_stop_record(const std::string& dir) {
    const auto path = std::filesystem::path(dir) / kStopRecordFile;
    if (!std::filesystem::exists(path)) return std::nullopt;
    return parse_stop_record(read_whole_file(path.string()).value_or(""), path.string());
}

} // namespace chuteflow::io
