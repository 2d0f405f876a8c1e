#include "io/run_files.hpp"

#include "io/json_writer.hpp"

#include "analysis/rheology.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace chuteflow::io {

namespace {
// The columns after the position: the fields, then (with a stress) its components, its
// kinetic part and the rheology read off them (analysis/rheology.hpp).
std::string header(const analysis::BinAverages& b) {
    std::string h = "nu,vx,vy,vz,T";
    if (!b.has_stress()) return h;
    for (const char* c : analysis::kStressNames) h += fmt::format(",s_{}", c);
    for (std::size_t k = 0; k < analysis::kKineticComponents; ++k)
        h += fmt::format(",s_kin_{}", analysis::kStressNames[k]);
    return h + ",pressure,shear_stress,mu_eff,shear_rate,inertial_number";
}

std::string bins_row(const analysis::BinAverages& b, const analysis::Rheology& r, std::size_t k) {
    std::string row = fmt::format("{},{},{},{},{}", b.nu[k], b.vx[k], b.vy[k], b.vz[k], b.T[k]);
    if (!b.has_stress()) return row;
    for (const auto& c : b.stress) row += fmt::format(",{}", c[k]);
    for (const auto& c : b.stress_kinetic) row += fmt::format(",{}", c[k]);
    return row + fmt::format(",{},{},{},{},{}", r.pressure[k], r.shear_stress[k], r.mu_eff[k],
                             r.shear_rate[k], r.inertial_number[k]);
}

// The stress columns of a file that has them (all or none).
void read_stress(const analysis::Columns& c, analysis::BinAverages& b) {
    if (!c.count("s_xx")) return;
    for (std::size_t k = 0; k < analysis::kStressComponents; ++k)
        b.stress[k] = c.at(std::string("s_") + analysis::kStressNames[k]);
    for (std::size_t k = 0; k < analysis::kKineticComponents; ++k)
        b.stress_kinetic[k] = c.at(std::string("s_kin_") + analysis::kStressNames[k]);
}
} // namespace

std::string fields_csv(const analysis::FieldMaps& m) {
    const analysis::Rheology r = analysis::rheology_of(m, m.periodic_y);
    std::string out = "y,z," + header(m.bins) + "\n";
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy)
            out += fmt::format("{},{},{}\n", m.y(iy), m.z(iz), bins_row(m.bins, r, iz * m.ny + iy));
    return out;
}

analysis::FieldMaps field_maps_from_columns(const analysis::Columns& c) {
    analysis::FieldMaps m;
    const auto& y = c.at("y");
    const auto& z = c.at("z");
    if (y.empty()) return m;
    // Rows run over y fastest: the first row with a new z ends the first line of bins.
    while (m.ny < y.size() && z[m.ny] == z[0]) ++m.ny;
    if (y.size() % m.ny != 0) throw std::runtime_error("fields.csv: not a full (y, z) grid");
    m.nz = y.size() / m.ny;
    m.bin_y = 2.0 * y[0];
    m.bin_z = 2.0 * z[0];
    m.bins.nu = c.at("nu");
    m.bins.vx = c.at("vx");
    m.bins.vy = c.at("vy");
    m.bins.vz = c.at("vz");
    m.bins.T = c.at("T");
    read_stress(c, m.bins);
    return m;
}

std::string profile_csv(const analysis::Profile& p) {
    const analysis::Rheology r = analysis::rheology_of(p);
    std::string out = "z," + header(p.bins) + "\n";
    for (std::size_t iz = 0; iz < p.bins.nu.size(); ++iz)
        out += fmt::format("{},{}\n", (iz + 0.5) * p.bin, bins_row(p.bins, r, iz));
    return out;
}

std::string wall_profile_csv(const analysis::WallProfile& w) {
    std::string out = "z,walls_fx,walls_fz,walls_normal\n";
    for (std::size_t iz = 0; iz < w.fx.size(); ++iz)
        out += fmt::format("{},{},{},{}\n", (iz + 0.5) * w.bin, w.fx[iz], w.fz[iz], w.normal[iz]);
    return out;
}

std::string base_profile_csv(const analysis::Profile& p) {
    std::string out = "z,nu,vx\n";
    for (std::size_t iz = 0; iz < p.bins.nu.size(); ++iz)
        out += fmt::format("{},{},{}\n", (iz + 0.5) * p.bin, p.bins.nu[iz], p.bins.vx[iz]);
    return out;
}

analysis::Profile base_profile_from_columns(const analysis::Columns& c, const std::string& source) {
    const auto column = [&](const char* name) -> const std::vector<double>& {
        const auto it = c.find(name);
        if (it == c.end()) throw std::runtime_error(source + ": no column '" + name + "'");
        return it->second;
    };
    const auto& z = column("z");
    analysis::Profile p;
    p.bins.nu = column("nu");
    p.bins.vx = column("vx");
    if (z.size() < 2 || p.bins.nu.size() != z.size() || p.bins.vx.size() != z.size() ||
        !(z[1] > z[0]))
        throw std::runtime_error(source + ": not a basal profile (rows of increasing z)");
    p.bin = z[1] - z[0];
    return p;
}

void provenance_json(JsonObject& j, const std::optional<Provenance>& p) {
    for (const auto& [key, field] : {std::pair{"chuteflow_version", &Provenance::version},
                                     {"chuteflow_commit", &Provenance::commit},
                                     {"build_compiler", &Provenance::compiler},
                                     {"build_flags", &Provenance::flags},
                                     {"build_isa", &Provenance::isa}}) {
        if (p)
            j.string(key, (*p).*field);
        else
            j.null(key);
    }
}

std::string summary_json(const analysis::Summary& s, const std::optional<Provenance>& run) {
    JsonObject j;
    j.integer("N", s.grains);
    j.number("mass_holdup", s.mass_holdup);
    j.number("angle_deg", s.angle_deg);
    j.number("V_L", s.if_saturation_seen(s.fit.v_limit)); // NaN is written as null
    j.number("V_L_err", s.if_saturation_seen(s.fit.v_limit_err));
    j.number("V_0", s.fit.v_initial);
    j.number("V_0_err", s.fit.v_initial_err);
    j.number("tau", s.if_saturation_seen(s.fit.tau));
    j.number("tau_err", s.if_saturation_seen(s.fit.tau_err));
    j.boolean("fit_converged", s.fit.converged);
    j.boolean("saturation_seen", s.saturation_seen);
    j.number("fit_residual_rms", s.fit.residual_rms);
    j.estimate("mu_b", s.mu_b);
    j.estimate("mu_w", s.mu_w);
    j.estimate("com_z", s.com_z);
    j.estimate("median_z", s.median_z);
    j.estimate("com_y", s.com_y);
    j.estimate("wall_weight_ratio", s.wall_weight_ratio);
    j.estimate("kinetic_energy", s.kinetic_energy);
    j.estimate("vx_mean", s.vx_mean);
    j.boolean("steady", s.steady.steady);
    j.number("steady_relative_change", s.steady.relative_change);
    j.number("steady_seen_at", s.steady_seen_at); // NaN is written as null
    j.boolean("steady_at_rest", s.steady_at_rest);
    if (s.regime) {
        const analysis::RegimeFeatures& f = s.regime->features;
        j.string("regime", s.regime->label);
        j.boolean("regime_ambiguous", s.regime->ambiguous);
        j.string("regime_note", s.regime->note);
        j.number("regime_secondary_speed", f.secondary_speed);
        j.integer("regime_rolls", static_cast<std::size_t>(f.rolls));
        j.integer("regime_roll_rows", static_cast<std::size_t>(f.roll_rows));
        j.boolean("regime_core_lifted", f.core_lifted);
        j.boolean("regime_core_off_walls", f.core_off_walls);
        j.number("regime_core_nu", f.core_nu);
        j.number("regime_core_y", f.core_y);
        j.number("regime_core_z", f.core_z);
        j.number("regime_basal_nu", f.basal_nu);
        j.boolean("regime_asymmetric", f.asymmetric);
        j.number("regime_com_y_std", f.com_y_std);
        j.boolean("regime_core_tracked", f.core_tracked);
        j.number("regime_core_offset", f.core_offset);
        j.number("regime_core_y_std", f.core_y_std);
        j.number("regime_core_swing_period", f.core_swing.period);
        j.number("regime_core_swing_coherence", f.core_swing.coherence);
        j.number("regime_core_swing_coherence_err", f.core_swing.coherence_error);
        j.boolean("regime_average_symmetric", f.average_symmetric);
        j.number("regime_drift_vy", f.drift_vy);
        j.number("regime_mirror_asymmetry", f.mirror_asymmetry);
        j.boolean("regime_dense_region", f.dense_region);
        j.integer("regime_dense_regions", static_cast<std::size_t>(f.dense_regions));
        j.number("regime_wall_nu", f.wall_nu);
        j.number("regime_energy_oscillation", f.energy.relative);
        j.number("regime_energy_period", f.energy.period);
        j.number("regime_energy_coherence", f.energy.coherence);
        j.boolean("regime_energy_oscillates", f.energy_oscillates);
        j.number("regime_com_y_period", f.lateral.period);
        j.number("regime_com_y_coherence", f.lateral.coherence);
        j.integer("regime_basal_layers", static_cast<std::size_t>(f.basal_layers));
        j.boolean("regime_layering_resolved", f.layering_resolved);
        j.number("regime_layer_shear", f.layer_shear);
        j.boolean("regime_layers_sheared", f.layers_sheared);
    } else {
        j.null("regime"); // no field maps (a run shorter than its first sample)
    }
    if (s.stop) {
        // run.stop_when_known's verdict (stop.toml): why the run ended, where its window began.
        const analysis::StopState& r = *s.stop;
        j.string("stop", analysis::stop_reason_name(r.reason));
        j.number("stop_saturated_at", r.saturated_at);  // NaN (never saturated) is null
        j.number("stop_saturation_seen_at", r.seen_at); // before the window moved on
        j.boolean("stop_at_rest", r.at_rest);
        j.number("stop_remaining_transient", r.remaining);
        j.number("stop_transient_tolerance", r.tolerance);
        j.string("stop_unmet", r.unmet);
        j.string("stop_first_half_regime", r.first_half);
        j.string("stop_second_half_regime", r.second_half);
        j.number("stop_least_window", r.least_window);
    }
    j.number("window_start", s.window_start);
    j.number("window_end", s.window_end);
    j.integer("window_samples", s.window_samples);
    if (s.has_profile) {
        j.boolean("dense_core", s.profile.dense_core);
        j.number("nu_core_max", s.profile.core_nu_max);
        j.number("z_core", s.profile.core_z);
        j.number("nu_basal_min", s.profile.basal_nu_min);
        j.number("H_C", s.profile.scale_height);
        j.number("H_C_err", s.profile.scale_height_err);
    }
    provenance_json(j, run);
    return j.text();
}

} // namespace chuteflow::io
