#include "analysis/regime.hpp"

#include "analysis/atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <vector>

namespace chuteflow::analysis {

namespace {

// The map's mean lateral velocity, mass-weighted: a drift of the whole mass (a periodic-y
// run's sideways slide, a core moving across in the window) that no roll is.
double mean_lateral_velocity(const FieldMaps& m) {
    double mass = 0.0, flux = 0.0;
    for (std::size_t k = 0; k < m.bins.nu.size(); ++k) {
        mass += m.bins.nu[k];
        flux += m.bins.nu[k] * m.bins.vy[k];
    }
    return mass > 0.0 ? flux / mass : 0.0;
}

// psi at the top of each bin: int_0^{z} nu (v_y - drift) dz'.
std::vector<double> stream_function(const FieldMaps& m, double drift) {
    std::vector<double> psi(m.ny * m.nz);
    for (std::size_t iy = 0; iy < m.ny; ++iy) {
        double sum = 0.0;
        for (std::size_t iz = 0; iz < m.nz; ++iz) {
            const std::size_t k = iz * m.ny + iy;
            sum += m.bins.nu[k] * (m.bins.vy[k] - drift) * m.bin_z;
            psi[k] = sum;
        }
    }
    return psi;
}
// A connected region (4-neighbour bins) of a mask on the map, with its bounding box.
struct Region {
    std::vector<std::size_t> bins;
    std::size_t z_lo, z_hi, y_lo, y_hi;
};

std::vector<Region> connected_regions(const std::vector<char>& mask, const FieldMaps& m) {
    std::vector<char> seen(mask.size(), 0);
    std::vector<Region> regions;
    std::vector<std::size_t> stack;
    for (std::size_t start = 0; start < mask.size(); ++start) {
        if (seen[start] || !mask[start]) continue;
        Region r{{}, m.nz, 0, m.ny, 0};
        stack.assign(1, start);
        seen[start] = 1;
        while (!stack.empty()) {
            const std::size_t k = stack.back();
            stack.pop_back();
            const std::size_t iy = k % m.ny, iz = k / m.ny;
            r.bins.push_back(k);
            r.z_lo = std::min(r.z_lo, iz);
            r.z_hi = std::max(r.z_hi, iz);
            r.y_lo = std::min(r.y_lo, iy);
            r.y_hi = std::max(r.y_hi, iy);
            const auto visit = [&](std::size_t n) {
                if (!seen[n] && mask[n]) {
                    seen[n] = 1;
                    stack.push_back(n);
                }
            };
            if (iy > 0) visit(k - 1);
            if (iy + 1 < m.ny) visit(k + 1);
            if (iz > 0) visit(k - m.ny);
            if (iz + 1 < m.nz) visit(k + m.ny);
        }
        regions.push_back(std::move(r));
    }
    return regions;
}

using Roll = Region;

// Rolls: connected same-sign regions of |psi| >= level, of at least kRollMinBins bins.
std::vector<Roll> find_rolls(const std::vector<double>& psi, const FieldMaps& m, double level) {
    std::vector<Roll> rolls;
    for (const double sign : {1.0, -1.0}) {
        std::vector<char> mask(psi.size());
        for (std::size_t k = 0; k < psi.size(); ++k)
            mask[k] = sign * psi[k] > 0 && std::abs(psi[k]) >= level;
        for (Region& r : connected_regions(mask, m))
            if (static_cast<int>(r.bins.size()) >= kRollMinBins) rolls.push_back(std::move(r));
    }
    return rolls;
}

// Rows: rolls grouped by overlapping z extents (components of the overlap relation).
int count_rows(std::vector<Roll> rolls) {
    std::sort(rolls.begin(), rolls.end(),
              [](const Roll& a, const Roll& b) { return a.z_lo < b.z_lo; });
    int rows = 0;
    std::size_t top = 0;
    for (std::size_t i = 0; i < rolls.size(); ++i) {
        if (i == 0 || rolls[i].z_lo > top) ++rows;
        top = i == 0 ? rolls[i].z_hi : std::max(top, rolls[i].z_hi);
    }
    return rows;
}

void secondary_flow(const FieldMaps& m, double mean_vx, RegimeFeatures& f) {
    f.drift_vy = mean_lateral_velocity(m);
    std::vector<double> psi = stream_function(m, f.drift_vy);
    // Only the flow's body counts: in the dilute atmosphere the few grains' velocities are
    // noise, and psi there (the flux integrated through the body below) is no circulation.
    for (std::size_t k = 0; k < psi.size(); ++k)
        if (m.bins.nu[k] < kRollMinNu) psi[k] = 0.0;
    double psi_max = 0.0;
    for (double p : psi) psi_max = std::max(psi_max, std::abs(p));
    // The local holdup of the densest column sets the height the circulation spans.
    double holdup = 0.0;
    for (std::size_t iy = 0; iy < m.ny; ++iy) {
        double column = 0.0;
        for (std::size_t iz = 0; iz < m.nz; ++iz) column += m.bins.nu[iz * m.ny + iy] * m.bin_z;
        holdup = std::max(holdup, column);
    }
    f.secondary_speed = holdup > 0 ? 2.0 * psi_max / holdup : 0.0;
    f.secondary_flow = f.secondary_speed >= kRollMinSpeed &&
                       f.secondary_speed >= kRollMinFraction * std::abs(mean_vx);
    if (!f.secondary_flow) return;
    const std::vector<Roll> rolls = find_rolls(psi, m, kRollLevel * psi_max);
    f.rolls = static_cast<int>(rolls.size());
    f.roll_rows = count_rows(rolls);
}

double at(const FieldMaps& m, long iy, long iz) {
    if (iy < 0 || iz < 0 || iy >= static_cast<long>(m.ny) || iz >= static_cast<long>(m.nz))
        return 0.0;
    return m.bins.nu[static_cast<std::size_t>(iz) * m.ny + static_cast<std::size_t>(iy)];
}

std::size_t bins_within(double length, double bin) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(length / bin)));
}

// Centred running mean over `width` bins (fewer at the ends).
std::vector<double> running_mean(const std::vector<double>& v, std::size_t width) {
    const long half = static_cast<long>(width / 2), n = static_cast<long>(v.size());
    std::vector<double> out(v.size());
    for (long k = 0; k < n; ++k) {
        double sum = 0.0;
        int count = 0;
        for (long j = std::max(0L, k - half); j <= std::min(n - 1, k + half); ++j) {
            sum += v[static_cast<std::size_t>(j)];
            ++count;
        }
        out[static_cast<std::size_t>(k)] = sum / count;
    }
    return out;
}

// nu averaged over kDenseSmoothing x kDenseSmoothing bins, so that one noisy bin does not
// decide.
std::vector<double> smoothed(const FieldMaps& m) {
    constexpr long half = kDenseSmoothing / 2;
    std::vector<double> smooth(m.ny * m.nz, 0.0);
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) {
            double s = 0.0;
            for (long dz = -half; dz <= half; ++dz)
                for (long dy = -half; dy <= half; ++dy)
                    s += at(m, static_cast<long>(iy) + dy, static_cast<long>(iz) + dz);
            smooth[iz * m.ny + iy] = s / static_cast<double>(kDenseSmoothing * kDenseSmoothing);
        }
    return smooth;
}

void dense_core(const FieldMaps& m, RegimeFeatures& f) {
    const DenseCore core = find_dense_core(m);
    f.dense_region = core.found;
    f.dense_regions = core.regions;
    f.core_y = core.found ? core.y : 0.5 * static_cast<double>(m.ny) * m.bin_y;
    const auto by = static_cast<std::size_t>(
        std::clamp(std::lround(f.core_y / m.bin_y - 0.5), 0L, static_cast<long>(m.ny) - 1));
    // The column through the core: is the core lifted over a dilute layer?
    const long half = static_cast<long>(bins_within(0.5 * kCoreColumn, m.bin_y));
    std::vector<double> z(m.nz), nu(m.nz, 0.0);
    for (std::size_t iz = 0; iz < m.nz; ++iz) {
        z[iz] = m.z(iz);
        int count = 0;
        for (long dy = -half; dy <= half; ++dy) {
            const long iy = static_cast<long>(by) + dy;
            if (iy < 0 || iy >= static_cast<long>(m.ny)) continue;
            nu[iz] += at(m, iy, static_cast<long>(iz));
            ++count;
        }
        nu[iz] /= std::max(count, 1);
    }
    const ProfileStructure p =
        analyze_profile(z, running_mean(nu, bins_within(kColumnSmoothing, m.bin_z)));
    f.core_nu = p.core_nu_max;
    f.core_z = p.core_z;
    f.basal_nu = p.basal_nu_min;
    f.core_lifted = p.dense_core;
    // Gas between the core and each wall, at the core's height.
    const std::size_t wall_bins = bins_within(kWallGasWidth, m.bin_y);
    const auto iz_core = static_cast<std::size_t>(std::lround(p.core_z / m.bin_z - 0.5));
    double left = 0, right = 0;
    int count = 0;
    for (std::size_t k = 0; k < std::min(wall_bins, m.ny); ++k) {
        left += at(m, static_cast<long>(k), static_cast<long>(iz_core));
        right += at(m, static_cast<long>(m.ny - 1 - k), static_cast<long>(iz_core));
        ++count;
    }
    // Gas at both walls: the denser side decides.
    f.wall_nu = std::max(left, right) / std::max(count, 1);
    f.core_off_walls = f.wall_nu < kGasFraction * f.core_nu;
}

double mean_of(std::span<const double> x) {
    double sum = 0.0;
    for (double v : x) sum += v;
    return x.empty() ? 0.0 : sum / static_cast<double>(x.size());
}

double std_of(std::span<const double> x) {
    const double mean = mean_of(x);
    double var = 0.0;
    for (double v : x) var += (v - mean) * (v - mean);
    return x.empty() ? 0.0 : std::sqrt(var / static_cast<double>(x.size()));
}

void asymmetry(const FieldMaps& m, const RegimeInputs& in, RegimeFeatures& f) {
    if (!in.com_y.empty()) {
        f.com_y_offset = mean_of(in.com_y) - 0.5 * in.width;
        f.com_y_std = std_of(in.com_y);
    }
    f.lateral = measure_oscillation(in.com_y, in.sample_interval);
    f.energy = measure_oscillation(in.kinetic_energy, in.sample_interval);
    f.energy_oscillates =
        f.energy.relative >= kEnergyOscillation && f.energy.returns(kOscillationCoherence);
    // The core's own lateral position (the whole mass's, which the gas dilutes, where the run
    // did not record it).
    f.core_tracked = !in.core_y.empty();
    const std::span<const double> core_y = f.core_tracked ? in.core_y : in.com_y;
    if (!core_y.empty()) {
        f.core_offset = mean_of(core_y) - 0.5 * in.width;
        f.core_y_std = std_of(core_y);
    }
    f.core_swing = f.core_tracked ? measure_oscillation(core_y, in.sample_interval) : f.lateral;
    // The lateral mass distribution (column holdups), smoothed over kAsymmetryScale: the
    // core's position, not the lattice-scale columns of an ordered packing.
    std::vector<double> column(m.ny, 0.0);
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy)
            column[iy] += at(m, static_cast<long>(iy), static_cast<long>(iz)) * m.bin_z;
    column = running_mean(column, bins_within(kAsymmetryScale, m.bin_y) | 1);
    double diff = 0.0, total = 0.0;
    for (std::size_t iy = 0; iy < m.ny; ++iy) {
        diff += std::abs(column[iy] - column[m.ny - 1 - iy]);
        total += 2.0 * column[iy];
    }
    f.mirror_asymmetry = total > 0 ? diff / total : 0.0;
    f.average_symmetric = f.mirror_asymmetry < kMirrorAsymmetry;
    const double bound = kAsymmetryOffset * in.width;
    f.asymmetric =
        std::abs(f.core_offset) >= bound || f.core_y_std >= bound || !f.average_symmetric;
}

// The width-averaged basal profile, nu and v_x by height, from the run's fine profile or,
// without one, from the map's rows (kWallGasWidth at each wall left out); empty when neither
// resolves layers.
struct BasalProfile {
    std::vector<double> nu, vx;
};

BasalProfile basal_profile(const FieldMaps& m, const Profile* fine) {
    BasalProfile b;
    if (fine && fine->bin > 0 && fine->bin <= kMaxLayerBin) {
        b.nu = fine->bins.nu;
        b.vx = fine->bins.vx;
        return b;
    }
    if (m.bin_z > kMaxLayerBin) return b;
    const std::size_t skip = std::min(bins_within(kWallGasWidth, m.bin_y), m.ny / 4);
    b.nu.assign(m.nz, 0.0);
    b.vx.assign(m.nz, 0.0);
    for (std::size_t iz = 0; iz < m.nz; ++iz) {
        for (std::size_t iy = skip; iy < m.ny - skip; ++iy) {
            const std::size_t k = iz * m.ny + iy;
            b.nu[iz] += m.bins.nu[k];
            b.vx[iz] += m.bins.nu[k] * m.bins.vx[k];
        }
        b.vx[iz] = b.nu[iz] > 0.0 ? b.vx[iz] / b.nu[iz] : 0.0;
        b.nu[iz] /= static_cast<double>(m.ny - 2 * skip);
    }
    return b;
}

void basal_layers(const FieldMaps& m, const Profile* fine, RegimeFeatures& f) {
    const BasalProfile b = basal_profile(m, fine);
    f.layering_resolved = !b.nu.empty();
    if (!f.layering_resolved) return;
    const std::vector<double>& nu = b.nu;
    // Walk up from the base: peak, trough, peak, ... counting peaks that stand out.
    std::size_t k = 0, first_peak = 0, last_peak = 0;
    int layers = 0;
    while (k + 1 < nu.size()) {
        while (k + 1 < nu.size() && nu[k + 1] >= nu[k]) ++k; // climb to a peak
        const std::size_t peak_at = k;
        const double peak = nu[k];
        while (k + 1 < nu.size() && nu[k + 1] <= nu[k]) ++k; // descend to a trough
        const double trough = nu[k];
        if (layers == 0 && peak < kDenseCore) break;
        if (peak <= 0.0 || (peak - trough) < kLayerContrast * peak) break;
        if (layers == 0) first_peak = peak_at;
        last_peak = peak_at;
        ++layers;
    }
    f.basal_layers = layers;
    if (layers < 2) return;
    // Sheared: v_x of the top counted layer against the first's.
    const double top = b.vx[last_peak];
    f.layer_shear = top != 0.0 ? std::abs(top - b.vx[first_peak]) / std::abs(top) : 0.0;
    f.layers_sheared = f.layer_shear >= kLayerShear;
}

} // namespace

DenseCore find_dense_core(const FieldMaps& m) {
    DenseCore core;
    if (m.ny == 0 || m.nz == 0) return core;
    const std::vector<double> smooth = smoothed(m);
    const auto densest =
        static_cast<std::size_t>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
    core.nu_max = smooth[densest];
    core.found = core.nu_max >= kDenseCore;
    std::vector<char> dense(smooth.size());
    for (std::size_t k = 0; k < smooth.size(); ++k) dense[k] = smooth[k] >= kDenseCore;
    const std::vector<Region> regions = connected_regions(dense, m);
    core.regions = static_cast<int>(regions.size());
    for (const Region& r : regions) {
        if (std::find(r.bins.begin(), r.bins.end(), densest) == r.bins.end()) continue;
        double w = 0.0, wy = 0.0, wz = 0.0;
        for (std::size_t k : r.bins) {
            w += smooth[k];
            wy += smooth[k] * m.y(k % m.ny);
            wz += smooth[k] * m.z(k / m.ny);
        }
        core.y = wy / w;
        core.z = wz / w;
    }
    return core;
}

Regime classify_regime(const RegimeInputs& in) {
    if (!in.maps || in.maps->ny == 0 || in.maps->nz == 0)
        throw std::invalid_argument("the regime needs the (y, z) field maps");
    const FieldMaps& m = *in.maps;
    Regime r;
    RegimeFeatures& f = r.features;
    secondary_flow(m, in.mean_vx, f);
    dense_core(m, f);
    asymmetry(m, in, f);
    basal_layers(m, in.base_profile, f);

    const bool ordered = f.basal_layers >= kOrderedLayers;
    // Supported: one dense core, lifted over basal gas, with gas between it and both walls.
    const bool supported = f.core_lifted && f.core_off_walls && f.dense_regions == 1;
    const bool swings = f.core_swing.returns(kOscillationCoherence);
    std::vector<std::string> conflicts;
    const char* label = "U";
    if (in.at_rest) {
        label = "rest";
    } else if (!f.dense_region) {
        label = "G";
    } else if (supported) {
        label = f.asymmetric ? "A" : "C";
        if (ordered) conflicts.push_back("an ordered base under a dense core");
        if (!f.asymmetric && swings)
            conflicts.push_back(fmt::format(
                "{} swings (period {:.0f}, coherence {:.2f} +- {:.2f}) by less than the "
                "asymmetry bound",
                f.core_tracked ? "the core" : "the centre of mass (the core not recorded)",
                f.core_swing.period, f.core_swing.coherence, f.core_swing.coherence_error));
    } else {
        if (f.core_lifted && !f.core_off_walls)
            conflicts.push_back("a lifted dense core touches a side wall");
        if (f.core_lifted && f.core_off_walls)
            conflicts.push_back(
                fmt::format("a lifted core among {} dense regions", f.dense_regions));
        if (ordered && f.layers_sheared) {
            label = "B";
            if (f.rolls == 0) conflicts.push_back("an ordered base without rolls");
        } else {
            if (ordered) conflicts.push_back("an ordered base that is not sheared");
            label = f.rolls == 0 ? "U" : f.roll_rows >= 2 ? "S" : "R";
        }
    }
    r.label = std::string(label);
    // The paper's transition bands: an energy that oscillates in a flow that does not swing.
    if (r.label != "rest" && r.label != "A" && f.energy_oscillates)
        conflicts.push_back(fmt::format(
            "the kinetic energy oscillates (period {:.0f}): a transition", f.energy.period));
    if (f.asymmetric && !supported && f.dense_region && !in.at_rest)
        conflicts.push_back("asymmetric without a supported core");
    r.ambiguous = !conflicts.empty();
    for (std::size_t i = 0; i < conflicts.size(); ++i) r.note += (i ? "; " : "") + conflicts[i];
    return r;
}

} // namespace chuteflow::analysis
