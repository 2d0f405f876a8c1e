#include "io/json_writer.hpp"

#include <fmt/format.h>

#include <cmath>

namespace chuteflow::io {

namespace {
// Marks an item whose value is the child object of that index.
constexpr const char* kChild = "\x01";
} // namespace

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

void JsonObject::object(const std::string& key, const JsonObject& child) {
    items_.emplace_back(key, kChild + std::to_string(children_.size()));
    children_.emplace_back(key, child);
}

std::string JsonObject::text_at(int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    std::string out = "{\n";
    for (std::size_t k = 0; k < items_.size(); ++k) {
        const auto& [key, value] = items_[k];
        const std::string v =
            value.rfind(kChild, 0) == 0
                ? children_[std::stoul(value.substr(1))].second.text_at(indent + 2)
                : value;
        out += fmt::format("{}\"{}\": {}{}\n", pad, key, v, k + 1 < items_.size() ? "," : "");
    }
    return out + std::string(static_cast<std::size_t>(indent), ' ') + "}";
}

std::string JsonObject::text() const {
    return text_at(0) + "\n";
}

} // namespace chuteflow::io
