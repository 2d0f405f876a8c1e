#include "io/json_writer.hpp"

#include <fmt/format.h>

#include <cmath>

namespace chuteflow::io {

void JsonObject::number(const std::string& key, double v) {
    items_.emplace_back(key, std::isfinite(v) ? fmt::format("{}", v) : "null");
}
void JsonObject::integer(const std::string& key, std::size_t v) {
    items_.emplace_back(key, std::to_string(v));
}
void JsonObject::boolean(const std::string& key, bool v) {
    items_.emplace_back(key, v ? "true" : "false");
}
void JsonObject::null(const std::string& key) {
    items_.emplace_back(key, "null");
}

void JsonObject::string(const std::string& key, const std::string& v) {
    std::string quoted = "\"";
    for (char c : v) {
        if (c == '"' || c == '\\') {
            quoted += '\\';
            quoted += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            quoted += fmt::format("\\u{:04x}", static_cast<int>(c));
        } else {
            quoted += c;
        }
    }
    items_.emplace_back(key, quoted + "\"");
}

void JsonObject::estimate(const std::string& key, const analysis::Estimate& e) {
    number(key, e.value);
    number(key + "_err", e.error);
}

// The child rendered now, its lines indented one level more.
void JsonObject::object(const std::string& key, const JsonObject& child) {
    std::string text = child.text();
    text.pop_back(); // its final newline
    std::string nested;
    for (char c : text) nested += c == '\n' ? std::string("\n  ") : std::string(1, c);
    items_.emplace_back(key, nested);
}

void JsonObject::array(const std::string& key, const std::vector<JsonObject>& items) {
    std::string out = "[";
    for (std::size_t k = 0; k < items.size(); ++k)
        out += fmt::format("\n    {}{}", items[k].one_line(), k + 1 < items.size() ? "," : "");
    items_.emplace_back(key, out + (items.empty() ? "]" : "\n  ]"));
}

std::string JsonObject::one_line() const {
    std::string out = "{";
    for (std::size_t k = 0; k < items_.size(); ++k)
        out += fmt::format("{}\"{}\": {}", k ? ", " : "", items_[k].first, items_[k].second);
    return out + "}";
}

std::string JsonObject::text() const {
    std::string out = "{\n";
    for (std::size_t k = 0; k < items_.size(); ++k)
        out += fmt::format("  \"{}\": {}{}\n", items_[k].first, items_[k].second,
                           k + 1 < items_.size() ? "," : "");
    return out + "}\n";
}

} // namespace chuteflow::io
