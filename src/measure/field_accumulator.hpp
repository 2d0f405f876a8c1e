#pragma once
// Time- and x-averaged fields on a (y, z) grid and the vertical profile at the channel
// centre, accumulated sample by sample (see coarse_graining.hpp for how a grain's volume,
// mass and momentum are shared among bins).
//
// Granular temperature measures agitation only. Samples are grouped in short blocks
// (`block_samples` samples, output.temperature_window); within a block, each bin's
// velocities are fitted by the mass-weighted linear field u(y, z) = a + b (y - y_c) +
// c (z - z_c) of the grains' positions in the bin. T is the residual m |v - u|^2 summed over
// the window's blocks over 3 x their degrees of freedom (the weighted sum minus the fit's
// trace term: the unbiased variance, so that a bin holding few grains per block is not
// biased low). So the mean shear across a bin (u's gradient) and slow swings of the mean
// (a core oscillating sideways: u changes from block to block) do not count. A bin's block
// with too few grains, or grains all at one position, is fitted by its mean alone; one with
// at most one grain's worth of mass carries no information on the spread and is skipped.
//
// The stress (docs/rheology.md) is the same residual as a tensor (its kinetic part: the bin's
// mass per volume times <v'_a v'_b>, whose trace / 3 is rho_p nu T) plus the contacts' part:
// each contact's -f_a l_b (f the force on grain i, l the branch from i, see
// core::ContactForce) shared among the bins its branch crosses in proportion to the length
// in each (measure/coarse_graining.hpp), over the bin's volume. Samples given no contacts
// (a single-time map) leave the stress out of the averages.
#include "analysis/fields.hpp"
#include "core/channel.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace chuteflow::measure {

using analysis::kKineticComponents;
using analysis::kStressComponents; // their order: analysis::kStressNames

// Sums over the window, per bin: volume, mass and momentum shares (samples x grains x
// share); from the blocks already closed the residual m (v - u)_a (v - u)_b (the stress
// components' order, the symmetric six) and its degrees of freedom (in mass units); the
// contacts' -f_a l_b shares.
struct BinSums {
    std::vector<double> volume, mass, px, py, pz, dof;
    std::array<std::vector<double>, kKineticComponents> kinetic;
    std::array<std::vector<double>, kStressComponents> contact;
    void resize(std::size_t bins);
    std::size_t size() const { return volume.size(); }
    bool consistent() const;        // every array of size()
    void add(const BinSums& other); // other.size() <= size()
};

// The moments of one block, per bin, for the local linear fit of the velocity (w = mass
// share, d = (y - y_c, z - z_c) the grain's offset from the bin centre).
struct BlockMoments {
    // Per bin: w, w^2, w d (2), w d d^T (3), w^2 d (2), w^2 d d^T (3), then for each velocity
    // component v: w v, w v d (2), w v^2, then w vx vy, w vx vz, w vy vz.
    static constexpr std::size_t kPerBin = 27;
    std::vector<double> m; // bin-major
    void resize(std::size_t bins) { m.resize(bins * kPerBin, 0.0); }
    std::size_t size() const { return m.size() / kPerBin; }
    void add(std::size_t bin, double w, double dy, double dz, double vx, double vy, double vz);
    void add(const BlockMoments& other); // other.size() <= size()
};

// The basal profile's sums per bin: volume, mass and streamwise momentum shares.
struct BaseSums {
    std::vector<double> volume, mass, px;
    void assign(std::size_t bins) {
        for (auto* v : {&volume, &mass, &px}) v->assign(bins, 0.0);
    }
    bool fits(std::size_t bins) const {
        return volume.size() == bins && mass.size() == bins && px.size() == bins;
    }
};

using analysis::BinAverages;
using analysis::FieldMaps;
using analysis::Profile;
using analysis::WallProfile;

// The side walls' load by height (WallProfile's fx, fz, normal), summed over samples.
using WallSums = std::array<std::vector<double>, 3>;

class FieldAccumulator {
public:
    // Profile band: |y - W/2| <= half_band (the whole width if narrower).
    static constexpr double kProfileHalfBand = 5.0;
    // The maps' top (D): far above any flow's atmosphere (validation/theta48_H8's gas reaches
    // z = 1518), low enough that the grid stays bounded (68 x 10^4 bins of 1 D, ~170 MB of
    // sums, only if grains go that high).
    static constexpr double kMaxHeight = 1.0e4;
    // The basal profile (base_profile.csv: the regime classifier's ordered layers): bins of
    // kBaseProfileBin from the base to kBaseProfileHeight, over the width less
    // analysis::kWallGasWidth at each side wall (the whole width when y is periodic), fine
    // enough to resolve layers ~0.8-1 D apart whatever the maps' bin.
    static constexpr double kBaseProfileBin = 0.1;     // D
    static constexpr double kBaseProfileHeight = 12.0; // D

    // y bins tile the width: bin_y = W / round(W / bin); z bins are `bin` high from z = 0.
    // Temperature blocks hold `block_samples` samples (at least 1).
    FieldAccumulator(const core::Channel& channel, double bin, int threads,
                     std::size_t block_samples = 1);

    // `contacts`: every contact of the force evaluation at this state (null: the sample
    // carries no stress, see maps()).
    void add_sample(const core::Particles& p,
                    const std::vector<core::ContactForce>* contacts = nullptr);
    void reset(); // forget every sample

    // The accumulated sums, for checkpoints.
    struct State {
        std::size_t samples = 0, contact_samples = 0; // of which given their contacts
        BinSums grid, centre;
        std::size_t block_samples_seen = 0; // samples in the open block
        BlockMoments grid_block, centre_block;
        WallSums walls;
        // The basal profile's sums over base_samples samples (fewer than `samples` when a
        // checkpoint of an older build was resumed).
        std::size_t base_samples = 0;
        BaseSums base;
    };
    State state() const;
    // Throws std::invalid_argument if the state does not fit this grid.
    void restore(State s);
    std::size_t samples() const { return samples_; }
    // The averages so far (the open block's residuals included); the stress only if every
    // sample came with its contacts.
    FieldMaps maps() const;
    Profile profile() const;
    Profile base_profile() const;     // nu and v_x only
    WallProfile wall_profile() const; // empty unless every sample had its contacts

private:
    // span_y: the y extent the bins' offsets spread over (a bin, or the profile's band).
    BinAverages average(const BinSums& s, const BlockMoments& open, double span_y,
                        const std::vector<double>& bin_volume) const;
    core::Channel channel_;
    double bin_y_, bin_z_;
    std::size_t ny_;
    int threads_;
    std::size_t block_samples_;
    // One sample's contacts into the threads' sums (nz rows of bins).
    void add_contacts(const core::Particles& p, const std::vector<core::ContactForce>& contacts,
                      std::size_t nz);
    std::size_t samples_ = 0, contact_samples_ = 0, block_seen_ = 0, base_samples_ = 0;
    std::size_t base_bins_;
    BaseSums base_;
    void add_to_base_profile(const core::Particles& p);
    double base_band_lo() const;
    double base_band_hi() const;
    BinSums grid_, centre_;
    BlockMoments grid_block_, centre_block_;
    WallSums walls_;
    std::vector<BinSums> thread_grid_, thread_centre_;
    std::vector<BlockMoments> thread_grid_block_, thread_centre_block_;
    std::vector<std::vector<double>> thread_cuts_; // scratch of the contacts' splitting
};

} // namespace chuteflow::measure
