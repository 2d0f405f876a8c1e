#include "io/csv_writer.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace chuteflow::io {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, bool append)
    : path_(path), columns_(columns.size()) {
    if (append) {
        out_.open(path, std::ios::app);
        std::ifstream existing(path, std::ios::ate | std::ios::binary);
        bytes_ = static_cast<std::uint64_t>(existing.tellg());
    } else {
        out_.open(path, std::ios::trunc);
    }
    if (!out_) throw std::runtime_error(path + ": cannot be written");
    if (append) return;
    std::string header;
    for (std::size_t c = 0; c < columns.size(); ++c) header += (c ? "," : "") + columns[c];
    out_ << header << '\n';
    bytes_ = header.size() + 1;
}

void CsvWriter::row(std::span<const double> values) {
    if (values.size() != columns_) throw std::logic_error(path_ + ": row of the wrong width");
    std::string line;
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (c) line += ',';
        line += fmt::format("{}", values[c]);
    }
    line += '\n';
    out_ << line;
    bytes_ += line.size();
    if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
}

void CsvWriter::flush() {
    out_.flush();
}

} // namespace chuteflow::io
