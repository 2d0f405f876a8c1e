#pragma once
// A small writer of JSON objects (summary.json, performance figures, scaling.json): keys in
// insertion order, numbers in their shortest exact form, NaN and infinities as null.
#include "analysis/blocking.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace chuteflow::io {

class JsonObject {
public:
    void number(const std::string& key, double v);
    void integer(const std::string& key, std::size_t v);
    void boolean(const std::string& key, bool v);
    void null(const std::string& key);
    // Our strings are plain text; quotes, backslashes and control characters are escaped.
    void string(const std::string& key, const std::string& v);
    // key and key_err.
    void estimate(const std::string& key, const analysis::Estimate& e);
    void object(const std::string& key, const JsonObject& child);
    // An array of objects, one a line.
    void array(const std::string& key, const std::vector<JsonObject>& items);
    std::string one_line() const; // the object on a single line, without a newline
    std::string text() const;     // ends with a newline

private:
    std::vector<std::pair<std::string, std::string>> items_; // key, rendered value
};

} // namespace chuteflow::io
