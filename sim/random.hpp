#pragma once
// Named random streams: each consumer derives its own seed from the scenario seed and its
// name, so adding a sensor does not change another sensor's noise.

#include <cstdint>
#include <string_view>

namespace tunnelsim::sim {

/// SplitMix64 of the scenario seed mixed with the FNV-1a hash of the stream's name.
uint64_t streamSeed(uint64_t scenario_seed, std::string_view stream_name);

}  // namespace tunnelsim::sim
