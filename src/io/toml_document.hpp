#pragma once
// TOML text to a table (toml++), a syntax error becoming one ConfigError line
// "file:line:column: what". Shared by the run configuration and the sweep file.
#include "io/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <string>

namespace chuteflow::io {

inline toml::table parse_toml(const std::string& text, const std::string& source_name) {
    try {
        return toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        throw ConfigError(fmt::format("{}:{}:{}: {}", source_name, e.source().begin.line,
                                      e.source().begin.column, e.description()));
    }
}

} // namespace chuteflow::io
