#pragma once
// The run's time series as it is written (timeseries.csv), kept in memory for the stop tests
// and the summary.
#include "analysis/summary.hpp"
#include "io/csv_writer.hpp"
#include "measure/timeseries_observer.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace chuteflow::app {

class TimeseriesSink {
public:
    // A new file, or (append) the existing one, read back first.
    TimeseriesSink(const std::string& path, bool append);
    std::uint64_t bytes() const { return csv_.bytes(); }
    void operator()(const measure::TimeseriesRow& r); // a row, flushed
    const analysis::Columns& columns() const { return columns_; }
    // Kinetic energy over the last `window` of simulated time, or a bed of `grains` at rest.
    bool steady_over(double window, std::size_t grains) const;

private:
    analysis::Columns columns_;
    io::CsvWriter csv_;
};

} // namespace chuteflow::app
