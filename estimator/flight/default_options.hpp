#pragma once
// Every estimator with its defaults (what `tunnelsim flight-options` writes from an empty block).
#include "flight_options.hpp"

namespace tunnelsim::flight {
inline constexpr FlightOptions kFlightOptions{};
}
