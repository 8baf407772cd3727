// The world's keys: how the module is carried or flown down the tunnel.

#include "sim/config/keys.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tunnelsim::sim {

const std::vector<std::pair<std::string, Facing>>& facingNames() {
  static const std::vector<std::pair<std::string, Facing>> names = {
      {"floor", Facing::Floor}, {"left_wall", Facing::LeftWall}, {"right_wall", Facing::RightWall}, {"ceiling", Facing::Ceiling}};
  return names;
}

void bind(Binder& b, FacingStandoffs& f) {
  b.doc("camera to the floor when facing it (0: standoff_m)").field("floor", f.floor, Bounds::atLeast(0));
  b.doc("camera to the left wall when facing it (0: standoff_m)").field("left_wall", f.left_wall, Bounds::atLeast(0));
  b.doc("camera to the right wall when facing it (0: standoff_m)").field("right_wall", f.right_wall, Bounds::atLeast(0));
  b.doc("camera to the ceiling when facing it (0: standoff_m)").field("ceiling", f.ceiling, Bounds::atLeast(0));
}

void bind(Binder& b, QuadrotorOptions& f) {
  b.doc("hovering before the path starts and after it ends").field("hover_s", f.hover_s, Bounds::between(0, 3600));
  b.doc("position loop: RMS wander along and across the tunnel").field("drift_m", f.drift_m, Bounds::between(0, 1));
  b.doc("position loop: RMS wander in height").field("height_wander_m", f.height_wander_m, Bounds::between(0, 1));
  b.doc("the wanders' typical period").field("wander_period_s", f.wander_period_s, Bounds::positive());
  b.doc("attitude loop's limit cycle: amplitude about roll and pitch").field("attitude_oscillation_deg", f.attitude_oscillation_deg, Bounds::between(0, 10));
  b.doc("the attitude loop's limit cycle: its frequency").field("attitude_oscillation_hz", f.attitude_oscillation_hz, Bounds::atLeast(0));
  b.doc("the rotors' vibration of the airframe, about every axis").field("motor_vibration_deg", f.motor_vibration_deg, Bounds::between(0, 1));
  b.doc("the rotors' vibration: its frequency").field("motor_vibration_hz", f.motor_vibration_hz, Bounds::atLeast(0));
  b.doc("ventilation: mean push along the tunnel (drag per unit mass)").field("draught_mps2", f.draught_mps2, Bounds::between(-5, 5));
  b.doc("its slow variation, RMS, along and across the tunnel").field("gust_mps2", f.gust_mps2, Bounds::between(0, 5));
  b.doc("the gusts' typical period").field("gust_period_s", f.gust_period_s, Bounds::positive());
}

namespace {
/// The gait's keys move a walker; a quadrotor's motion is its flight's.
void requireNoGait(Binder& b, const TrajectoryOptions& t) {
  const std::vector<std::pair<const char*, double>> gait = {
      {"sway_amplitude_m", t.sway_amplitude_m}, {"heave_amplitude_m", t.heave_amplitude_m},
      {"roll_amplitude_deg", t.roll_amplitude_deg}, {"nod_amplitude_deg", t.nod_amplitude_deg},
      {"surge_fraction", t.surge_fraction}};
  for (const auto& [key, value] : gait) {
    if (value != 0) {
      b.issue(b.raw(key), key,
              t.carrier == Carrier::Quadrotor ? "expected 0 with carrier: quadrotor (a walker's gait; a flight's motion is set under flight:)"
                                              : "expected 0 with carrier: recorded (a walker's gait; the log sets the motion)");
    }
  }
}
}  // namespace

void bind(Binder& b, TrajectoryOptions& t) {
  b.doc("walked, flown, or the path a real vehicle flew (recorded)")
      .choice("carrier", t.carrier, {{"walker", Carrier::Walker}, {"quadrotor", Carrier::Quadrotor}, {"recorded", Carrier::Recorded}});
  b.doc("the quadrotor's (carrier: quadrotor)").section("flight", t.flight);
  b.doc("carrier recorded: a PX4 ULog or ArduPilot DataFlash log whose path is flown (relative to this file)").field("log", t.log);
  b.doc("carrier recorded: what in the log runs along the tunnel: its net travel, or its north")
      .choice("log_heading", t.log_heading, {{"travel", LogHeading::Travel}, {"north", LogHeading::North}});
  b.doc("surface looked at").choice("facing", t.facing, facingNames());
  b.doc("camera to that surface, along the optical axis").field("standoff_m", t.standoff_m, Bounds::positive());
  b.doc("overrides standoff_m for the surfaces it names").section("standoff_by_facing_m", t.standoff_by_facing_m);
  b.doc("start position along the tunnel").field("start_x_m", t.start_x_m, Bounds::atLeast(0));
  b.doc("the path's offset across the tunnel (world y) from its axis").field("lateral_offset_m", t.lateral_offset_m, Bounds::between(-1000, 1000));
  b.doc("travelled along the tunnel axis (carrier recorded: the log's)").field("distance_m", t.distance_m, Bounds::atLeast(0));
  b.doc("constant or cruise speed").field("speed_mps", t.speed_mps, Bounds::positive());
  b.doc("speed over time").choice("profile", t.profile, {{"constant", SpeedProfile::Constant}, {"trapezoid", SpeedProfile::Trapezoid}});
  b.doc("acceleration and braking (trapezoid)").field("accel_mps2", t.accel_mps2, Bounds::positive());
  b.doc("sideways oscillation, parallel to the surface").field("sway_amplitude_m", t.sway_amplitude_m, Bounds::atLeast(0));
  b.doc("the sway's frequency").field("sway_frequency_hz", t.sway_frequency_hz, Bounds::atLeast(0));
  b.doc("oscillation towards/away from the surface").field("heave_amplitude_m", t.heave_amplitude_m, Bounds::atLeast(0));
  b.doc("the heave's frequency").field("heave_frequency_hz", t.heave_frequency_hz, Bounds::atLeast(0));
  b.doc("rotation about the tunnel axis").field("roll_amplitude_deg", t.roll_amplitude_deg, Bounds::between(0, 45));
  b.doc("the roll's frequency").field("roll_frequency_hz", t.roll_frequency_hz, Bounds::atLeast(0));
  b.doc("rotation about camera y: tilts the view along the tunnel").field("nod_amplitude_deg", t.nod_amplitude_deg, Bounds::between(0, 45));
  b.doc("the nod's frequency").field("nod_frequency_hz", t.nod_frequency_hz, Bounds::atLeast(0));
  b.doc("speed modulation: v(t)·(1 + surge·sin 2πft), a carrier's gait").field("surge_fraction", t.surge_fraction, Bounds::between(0, 0.9));
  b.doc("the surge's frequency (the gait's steps: heel strikes come twice as often)").field("surge_frequency_hz", t.surge_frequency_hz, Bounds::atLeast(0));
  if (!b.reading()) return;
  if (t.carrier != Carrier::Walker) requireNoGait(b, t);
  const bool still = t.carrier == Carrier::Walker || (t.carrier == Carrier::Quadrotor && t.flight.hover_s == 0);
  if (t.distance_m == 0 && still) {
    b.issue(b.raw("distance_m"), "distance_m", "expected a distance > 0 (or a quadrotor's hover_s > 0)");
  }
}

}  // namespace tunnelsim::sim
