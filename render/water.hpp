#pragma once
// A surface that moves (used water): its speed across the channel, and how its texture is
// carried and renewed. Where the speed varies across the channel a texture carried for ever
// would shear into streaks without end; a real surface's features live a while and are
// replaced by the turbulence. So the texture is carried in two phases, each reset every
// `flow_renewal_s` half a period apart and cross-faded (a flow map), each reset bringing an
// unrelated patch of the lattice. The renderer and the lidar read the same phases.

#include <Eigen/Core>
#include <array>

#include "render/scene.hpp"

namespace tunnelsim::render {

/// The surface's speed along the tunnel (m/s) at lateral position y: `flow_mps` on the channel's
/// centre line (y = 0), falling as 1 − (1 − bank_share)·(y/half_width)² to `flow_bank_share` of
/// it at ±`flow_half_width_m` and beyond.
double surfaceSpeed(const Material& m, double y_m);

/// Whether the speed varies across the channel (else the texture moves as one, no phases).
bool shears(const Material& m);

/// One phase of the carried texture: how long since it was reset, its weight in the blend
/// (the two sum to 1), and the lattice patch it shows since.
struct FlowPhase {
  double age_s = 0;
  double weight = 1;
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();
};
std::array<FlowPhase, 2> flowPhases(const Material& m, double time_s);

/// The texture coordinate of phase `p` at surface point `surface_m` (lateral position y) at t:
/// the centre line's motion carried exactly, the deviation from it for the phase's age.
Eigen::Vector2d carriedCoordinate(const Material& m, const FlowPhase& p, const Eigen::Vector2d& surface_m,
                                  double y_m, double time_s);

}  // namespace tunnelsim::render
