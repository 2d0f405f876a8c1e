#pragma once
// What an initial packing is asked for: the channel, the grains and their first velocities.
#include "core/channel.hpp"

#include <cstddef>
#include <cstdint>

namespace chuteflow::setup {

struct PackingSpec {
    core::Channel channel;
    std::size_t grains = 0;
    double diameter = 1.0;
    double polydispersity = 0.0; // diameters uniform in [d (1 - p), d (1 + p)]
    double temperature = 0.0;    // granular temperature of the initial velocities
    std::uint64_t seed = 1;
    double floor = 0.0; // where the base's top is: a bumpy base's glued grains' (2 r_b)
};

} // namespace chuteflow::setup
