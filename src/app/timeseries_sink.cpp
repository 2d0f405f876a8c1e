#include "app/timeseries_sink.hpp"

#include "analysis/steady_state.hpp"
#include "app/run_directory.hpp"
#include "io/csv_reader.hpp"

#include <vector>

namespace chuteflow::app {

namespace {
// A row's values in kTimeseriesColumns' order.
std::vector<double> row_values(const measure::TimeseriesRow& r) {
    const core::Vec3 walls = r.boundary.walls();
    return {r.t,     r.vx_mean,         r.kinetic_energy,          r.com_z,           r.median_z,
            r.com_y, r.boundary.base.x, r.boundary.base.y,         r.boundary.base.z, walls.x,
            walls.y, walls.z,           r.boundary.walls_normal(), r.core_y};
}
} // namespace

TimeseriesSink::TimeseriesSink(const std::string& path, bool append)
    : columns_(append ? io::read_csv_columns(path) : analysis::Columns{}),
      csv_(path, kTimeseriesColumns, append) {
    for (const auto& c : kTimeseriesColumns) columns_[c];
}

void TimeseriesSink::operator()(const measure::TimeseriesRow& r) {
    const auto values = row_values(r);
    csv_.row(values);
    csv_.flush();
    for (std::size_t c = 0; c < values.size(); ++c)
        columns_[kTimeseriesColumns[c]].push_back(values[c]);
}

bool TimeseriesSink::steady_over(double window, std::size_t grains) const {
    return analysis::steady_over_last(
        {columns_.at("t"), columns_.at("kinetic_energy"), columns_.at("vx_mean"), grains}, window);
}

} // namespace chuteflow::app
