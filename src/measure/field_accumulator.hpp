#pragma once
// Time- and x-averaged fields on a (y, z) grid and the vertical profile at the channel
// centre, accumulated sample by sample (see coarse_graining.hpp for how a grain's volume,
// mass and momentum are shared among bins).
#include "analysis/fields.hpp"
#include "core/channel.hpp"
#include "core/particles.hpp"

#include <cstddef>
#include <vector>

namespace chuteflow::measure {

// Bin sums over samples and grains of share x (volume, mass, momentum, m |v|^2).
struct BinSums {
    std::vector<double> volume, mass, px, py, pz, mv2;
    void resize(std::size_t bins);
    std::size_t size() const { return volume.size(); }
    void add(std::size_t bin, double share, double vol, double m, double vx, double vy, double vz);
    void add(const BinSums& other); // other.size() <= size()
};

using analysis::BinAverages;
using analysis::FieldMaps;
using analysis::Profile;

class FieldAccumulator {
public:
    // Profile band: |y - W/2| <= half_band (the whole width if narrower).
    static constexpr double kProfileHalfBand = 5.0;

    // y bins tile the width: bin_y = W / round(W / bin); z bins are `bin` high from z = 0.
    FieldAccumulator(const core::Channel& channel, double bin, int threads);

    void add_sample(const core::Particles& p);
    void reset(); // forget every sample

    // The accumulated sums, for checkpoints.
    struct State {
        std::size_t samples = 0;
        BinSums grid, centre;
    };
    State state() const { return {samples_, grid_, centre_}; }
    // Throws std::invalid_argument if the state does not fit this grid.
    void restore(State s);
    std::size_t samples() const { return samples_; }
    FieldMaps maps() const;
    Profile profile() const;

private:
    BinAverages average(const BinSums& s, const std::vector<double>& bin_volume) const;
    core::Channel channel_;
    double bin_y_, bin_z_;
    std::size_t ny_;
    int threads_;
    std::size_t samples_ = 0;
    BinSums grid_, centre_;
    std::vector<BinSums> thread_grid_, thread_centre_;
};

} // namespace chuteflow::measure
