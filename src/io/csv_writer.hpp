#pragma once
// A CSV file written row by row; numbers are printed in their shortest exact form, so a
// reader gets back the doubles the run computed.
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace chuteflow::io {

class CsvWriter {
public:
    // Starts a new file with the header, or (append) continues an existing one.
    CsvWriter(const std::string& path, const std::vector<std::string>& columns,
              bool append = false);
    void row(std::span<const double> values);
    void row(std::initializer_list<double> values) {
        row(std::span(values.begin(), values.size()));
    }
    void flush();
    std::uint64_t bytes() const { return bytes_; } // the file's length once flushed
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::size_t columns_;
    std::uint64_t bytes_ = 0;
    std::ofstream out_;
};

} // namespace chuteflow::io
