#pragma once
// The configuration reference (docs/configuration.md), written from the same description the
// loader reads with: every key of a scenario and of a scene, its default, what it allows and
// what it sets.

#include <string>

namespace tunnelsim::sim {

/// The whole reference as Markdown.
std::string configurationReference();

}  // namespace tunnelsim::sim
