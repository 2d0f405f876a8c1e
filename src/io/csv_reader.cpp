#include "io/csv_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace chuteflow::io {

analysis::Columns read_csv_columns(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be opened");
    return parse_csv_columns(in, path);
}

analysis::Columns parse_csv_columns(std::istream& in, const std::string& path) {
    std::string line, cell;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": is empty");
    std::vector<std::string> names;
    std::istringstream h(line);
    while (std::getline(h, cell, ',')) names.push_back(cell);
    std::vector<std::vector<double>> data(names.size());
    std::size_t number = 1;
    while (std::getline(in, line)) {
        ++number;
        const bool complete = !in.eof(); // the last line had its newline
        std::vector<double> row;
        std::size_t start = 0;
        bool ok = true;
        while (start <= line.size()) {
            const std::size_t end = std::min(line.find(',', start), line.size());
            double v = 0;
            const auto [ptr, ec] = std::from_chars(line.data() + start, line.data() + end, v);
            if (ec != std::errc() || ptr != line.data() + end) ok = false;
            row.push_back(v);
            start = end + 1;
        }
        if (!ok || row.size() != names.size()) {
            if (!complete) break; // a half-written last line
            throw std::runtime_error(fmt::format("{}: line {}: malformed row", path, number));
        }
        for (std::size_t c = 0; c < names.size(); ++c) data[c].push_back(row[c]);
    }
    analysis::Columns out;
    for (std::size_t c = 0; c < names.size(); ++c) out[names[c]] = std::move(data[c]);
    return out;
}

} // namespace chuteflow::io
