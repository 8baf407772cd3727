#pragma once
// The estimators' options as a C++ header for the flight build (estimator/flight): how a
// scenario's or a tune's best.yaml `estimators:` block reaches the module's firmware.

#include <string>

#include "estimator/estimators.hpp"

namespace tunnelsim::sim {

/// A header defining tunnelsim::flight::kFlightOptions with every option of `options`;
/// `source` is named in its comment.
std::string flightOptionsHeader(const estimator::EstimatorsOptions& options, const std::string& source);

}  // namespace tunnelsim::sim
