#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "estimator/measurement.hpp"
#include "sim/run/scenario.hpp"
#include "sim/world/quadrotor.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

/// A flight with nothing but its path: no wander, gusts, oscillation or vibration.
TrajectoryOptions calmFlight() {
  TrajectoryOptions o;
  o.carrier = Carrier::Quadrotor;
  o.profile = SpeedProfile::Trapezoid;
  o.distance_m = 20;
  o.speed_mps = 2.0;
  o.accel_mps2 = 0.5;  // 4 s and 4 m to reach cruise
  o.flight = {};
  o.flight.hover_s = 2.0;
  o.flight.drift_m = o.flight.height_wander_m = 0;
  o.flight.attitude_oscillation_deg = o.flight.motor_vibration_deg = 0;
  return o;
}

TEST(Quadrotor, HoversTakesOffCruisesStopsAndHovers) {
  const Quadrotor f(calmFlight(), {0, 0, 1}, 1);
  EXPECT_DOUBLE_EQ(f.duration_s(), 2 + 4 + 6 + 4 + 2);
  EXPECT_DOUBLE_EQ(f.alongTrack(1.0), 0.0);
  EXPECT_NEAR(f.alongTrack(2.0 + 4.0), 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.speed(9.0), 2.0);
  EXPECT_NEAR(f.alongTrack(f.duration_s()), 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.speed(f.duration_s() - 1), 0.0);
  for (double t = 0.05; t < f.duration_s(); t += 0.31) {  // speed is the derivative of distance
    const double h = 1e-5;
    EXPECT_NEAR((f.alongTrack(t + h) - f.alongTrack(t - h)) / (2 * h), f.speed(t), 1e-6) << "t = " << t;
  }
}

TEST(Quadrotor, TiltsItsThrustAlongTheForceItNeeds) {
  // Accelerating, the airframe pitches forward by atan(a/g); an accelerometer on it then reads
  // the thrust alone, along its own z axis. Holding against a draught it leans into it.
  TrajectoryOptions o = calmFlight();
  const Quadrotor f(o, {0, 0, 1}, 1);
  const double t = 2.0 + 2.0;  // mid-ramp: the raised cosine's peak, 2 × the mean acceleration
  const Eigen::Vector3d thrust_axis = f.tilt(t).col(2);
  EXPECT_NEAR(std::atan2(thrust_axis.x(), thrust_axis.z()), std::atan(1.0 / kGravity_mps2), 1e-9);
  const Eigen::Vector3d body_force = f.tilt(t).transpose() * f.T_world_camera(t).linear() *
                                     f.specificForce_camera(t);
  EXPECT_NEAR(body_force.head<2>().norm(), 0.0, 1e-4 * body_force.norm());
  o.flight.draught_mps2 = 0.8;
  const Quadrotor held(o, {0, 0, 1}, 1);
  const Eigen::Vector3d leaning = held.tilt(1.0).col(2);
  EXPECT_NEAR(std::atan2(-leaning.x(), leaning.z()), std::atan(0.8 / kGravity_mps2), 1e-9);
  EXPECT_NEAR(held.T_world_camera(1.0).translation().x(), 0.0, 1e-12);  // held in place
}

TEST(Quadrotor, AttitudeLoopAndRotorsShowInTheGyroTruth) {
  TrajectoryOptions o = calmFlight();
  o.flight.attitude_oscillation_deg = 2.0;
  o.flight.attitude_oscillation_hz = 4.0;
  const Quadrotor f(o, {0, 0, 1}, 7);
  double peak = 0;
  for (double t = 0.0; t < 1.0; t += 1e-4) peak = std::max(peak, std::abs(f.omega_camera(t).y()));
  EXPECT_NEAR(peak, 2.0 * M_PI / 180 * 2 * M_PI * 4.0, 0.01 * peak);  // A·ω about the nod axis
  o.flight.attitude_oscillation_deg = 0;
  o.flight.motor_vibration_deg = 0.02;
  o.flight.motor_vibration_hz = 150;
  const Quadrotor shaken(o, {0, 0, 1}, 7);
  double rms = 0;
  int n = 0;
  for (double t = 0.0; t < 0.5; t += 1e-4, ++n) rms += shaken.omega_camera(t).squaredNorm();
  // Three axes of amplitude A·ω: an RMS rate of √(3/2)·A·ω.
  EXPECT_NEAR(std::sqrt(rms / n), std::sqrt(1.5) * 0.02 * M_PI / 180 * 2 * M_PI * 150, 0.03 * std::sqrt(rms / n));
}

TEST(Quadrotor, WandersDifferentlyForEachSeedAndIdenticallyForOne) {
  TrajectoryOptions o = calmFlight();
  o.flight.drift_m = 0.1;
  o.flight.height_wander_m = 0.05;
  const Quadrotor a(o, {0, 0, 1}, 1), b(o, {0, 0, 1}, 1), c(o, {0, 0, 1}, 2);
  EXPECT_TRUE(a.T_world_camera(0.0).translation().isApprox(Eigen::Vector3d(0, 0, 1)));  // starts at the standoff
  EXPECT_EQ(a.T_world_camera(5.5).matrix(), b.T_world_camera(5.5).matrix());
  EXPECT_GT((a.T_world_camera(5.5).translation() - c.T_world_camera(5.5).translation()).norm(), 1e-3);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (double t = 0; t < 600; t += 0.1, ++n) {
    const double z = a.T_world_camera(t).translation().z();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n - std::pow(sum / n, 2)), 0.05, 0.005);  // the height wander's RMS
}

// ---- the flight through the module ----------------------------------------------------

/// Hovering 1.45 m over the lit floor of the field test's venue, the airframe rocking about
/// roll and pitch at `deg` and `hz`.
ScenarioConfig hoverRocking(double deg, double hz) {
  ScenarioConfig c = loadScenario(test::sourcePath("configs/passenger_tunnel.yaml"));
  TrajectoryOptions& t = c.trajectory;
  t.carrier = Carrier::Quadrotor;
  t.surge_fraction = t.heave_amplitude_m = t.nod_amplitude_deg = 0;
  t.start_x_m = 5;
  t.distance_m = 0;
  t.flight.hover_s = 5.0;
  t.flight.drift_m = t.flight.height_wander_m = t.flight.motor_vibration_deg = 0;
  t.flight.attitude_oscillation_deg = deg;
  t.flight.attitude_oscillation_hz = hz;
  c.module.lighting = LightingPreset::Leds;
  return c;
}

/// Σ|θ| over the log's readouts, with and without the gyro's integral taken out.
std::pair<double, double> summedAngles(const RunResult& r) {
  estimator::MeasurementOptions raw, derotated;
  derotated.gyro_compensation = true;
  double uncompensated = 0, compensated = 0;
  for (const estimator::Readout& row : r.log) {
    uncompensated += estimator::Measurement(raw).angleRad(row);
    compensated += estimator::Measurement(derotated).angleRad(row);
  }
  return {uncompensated, compensated};
}

TEST(QuadrotorFlight, APureRotationTimedWithItsImagesCompensatesToUnderTwoPercent) {
  // The gyro's true rate read at the image pair's centre (the L3GD20's filter off, read half
  // a frame before the frame): what remains of 6° at 4 Hz is the flow's own error.
  ScenarioConfig c = hoverRocking(6.0, 4.0);
  c.module.gyro.bandwidth_hz = 0;
  c.module.flow.px4flow.gyro_read_after_frame_us = 500;
  const RunResult r = Scenario(c).run();
  const auto [uncompensated, compensated] = summedAngles(r);
  EXPECT_GT(uncompensated * 1.45, 20.0);  // metres of apparent travel without compensation
  EXPECT_LT(compensated, 0.02 * uncompensated);
  EXPECT_NEAR(r.flow.rotation_share, 1.0, 0.03);
}

TEST(QuadrotorFlight, TheGyrosFilterLagLeavesAShareOfFastRotation) {
  // As the firmware has it: the L3GD20 at 760 Hz behind its 30 Hz low-pass (≈ 5 ms late),
  // read at the loop's top, 1.5 ms after the previous frame. The rate it subtracts is a few
  // milliseconds off the images', a residual of about 2·sin(π·f·τ) of the rotation.
  const RunResult r = Scenario(hoverRocking(6.0, 4.0)).run();
  const auto [uncompensated, compensated] = summedAngles(r);
  EXPECT_GT(compensated, 0.04 * uncompensated);
  EXPECT_LT(compensated, 0.12 * uncompensated);
}

TEST(QuadrotorFlight, SlowRotationHidesInTheHalfPixelSteps) {
  // 2° at 0.5 Hz moves the image 0.1 px a frame: the firmware's integer-and-half-pixel search
  // reads most such frames as no motion, so the flow sees well under half of the rotation
  // the gyro reports, and subtracting the gyro adds apparent travel instead of removing it.
  const RunResult r = Scenario(hoverRocking(2.0, 0.5)).run();
  EXPECT_GT(r.flow.rotation_share, 2.0);
  const auto [uncompensated, compensated] = summedAngles(r);
  EXPECT_GT(compensated, uncompensated);
}

/// Over the used water of the sewer (scenes/dtss_sewer.yaml), 1.5 m above it, LEDs on.
ScenarioConfig overTheWater(double water_mps, double flight_mps) {
  ScenarioConfig c = hoverRocking(0.0, 1.0);
  c.scene = loadSceneOptions(test::sourcePath("scenes/dtss_sewer.yaml"));
  c.scene.materials.at("used_water").flow_mps = water_mps;
  c.trajectory.standoff_by_facing_m = {};
  c.trajectory.standoff_m = 1.5;
  c.trajectory.start_x_m = 10;
  if (flight_mps > 0) {
    c.trajectory.profile = SpeedProfile::Constant;
    c.trajectory.speed_mps = flight_mps;
    c.trajectory.distance_m = 4.0 * flight_mps;
    c.trajectory.flight.hover_s = 0;
  } else {
    c.trajectory.flight.hover_s = 2.0;  // 4 s in all
  }
  return c;
}

TEST(QuadrotorFlight, HoveringOverFlowingWaterReadsTheWatersSpeed) {
  // The camera sees the water's surface, not the ground under it: hovering over water that
  // flows at u reads what flying at u over still water reads. Both sit 6 % under u at this
  // height and speed (1.2 px a frame), the firmware's half-pixel steps' own bias.
  const RunResult hover = Scenario(overTheWater(1.0, 0.0)).run();
  const RunResult fly = Scenario(overTheWater(0.0, 1.0)).run();
  const double hover_mps = hover.scores.at("standard").distance_m / 4.0;
  const double fly_mps = fly.scores.at("standard").distance_m / 4.0;
  EXPECT_NEAR(hover.truth_distance_m, 0.0, 1e-12);
  EXPECT_NEAR(hover_mps, fly_mps, 0.02 * fly_mps);
  EXPECT_NEAR(hover_mps, 1.0, 0.08);
}

/// The sensor's own rate over a run: the mean of θ·r over each readout's integration timespan.
double sensorRate(const RunResult& r) {
  estimator::Measurement measure;
  double speed_sum = 0;
  int n = 0;
  for (const estimator::Readout& row : r.log) {
    const double range = measure.updateRange(row);
    if (row.integration_timespan_us == 0) continue;
    speed_sum += measure.angleRad(row) * range / (row.integration_timespan_us * 1e-6);
    ++n;
  }
  EXPECT_GT(n, 30);
  return speed_sum / n;
}

TEST(QuadrotorFlight, HoveringOverWaterReadsItsSpeedAndTheLedsGlintsPullItDown) {
  // 0.9 m/s seen from 1.5 m is one binned pixel a frame (16 mm · 0.9 m/s · 2.5 ms over
  // 1.5 m · 24 µm), where the firmware's half-pixel steps are exact. Over matt water the
  // sensor's rate is the water's speed within 5 %; the sewer's rippled water glints under the
  // LEDs, and the glints stay with the module, pulling the rate towards zero.
  ScenarioConfig c = overTheWater(0.9, 0.0);
  const double glossy = sensorRate(Scenario(c).run());
  render::Material& w = c.scene.materials.at("used_water");
  w.specular = 0;
  w.relief_m = 0;
  const double matt = sensorRate(Scenario(c).run());
  EXPECT_NEAR(matt, 0.9, 0.05 * 0.9);
  EXPECT_LT(glossy, matt - 0.02 * 0.9);
  EXPECT_GT(glossy, 0.8 * 0.9);
}

TEST(QuadrotorFlight, WaterSlowerTowardsTheBanksIsReadAtTheSpeedUnderTheView) {
  // Centre-line 0.9 m/s, half of it at ±1.8 m: hovering 1.2 m off the centre line the sensor
  // reads 0.9·(1 − 0.5·(1.2/1.8)²) = 0.70 m/s. The texture there is renewed every 2 s (it
  // would otherwise shear without end), which the flow rides through.
  ScenarioConfig c = overTheWater(0.9, 0.0);
  render::Material& w = c.scene.materials.at("used_water");
  w.specular = 0;  // matt: the glints' pull is the test above's
  w.relief_m = 0;
  w.flow_bank_share = 0.5;
  w.flow_half_width_m = 1.8;
  const double centre = sensorRate(Scenario(c).run());
  EXPECT_NEAR(centre, 0.9, 0.05 * 0.9);
  c.trajectory.lateral_offset_m = 1.2;
  const RunResult off = Scenario(c).run();
  EXPECT_NEAR(off.surface_speed_mps, 0.9 * (1 - 0.5 * 4.0 / 9.0), 1e-9);
  EXPECT_NEAR(sensorRate(off) / centre, 1 - 0.5 * 4.0 / 9.0, 0.05);
  EXPECT_GT(off.flow.valid_frame_fraction, 0.9);
}

TEST(QuadrotorFlight, LidarDropoutsOverTiltedWaterLeaveTheEstimatorsFinite) {
  // Leaning 27° into a strong draught 2.3 m over the water, the lidar's pulses meet it
  // obliquely and a share of them, as its model states, return too weakly; every estimator
  // carries on with its last range.
  ScenarioConfig c = overTheWater(0.5, 0.0);
  c.trajectory.standoff_m = 2.3;
  c.trajectory.flight.draught_mps2 = 5.0;
  const double tilt = std::atan(5.0 / kGravity_mps2);
  const render::Material& w = c.scene.materials.at("used_water");
  const double predicted = LidarLite::noReturnProbability(
      {2.3 / std::cos(tilt), std::cos(tilt), w.lidar_reflectance, w.specular, w.roughness}, c.module.lidar.max_range_m);
  ASSERT_GT(predicted, 0.1);
  const RunResult r = Scenario(c).run();
  EXPECT_NEAR(r.lidar.no_return_fraction, predicted, 0.1);
  for (const auto& [name, score] : r.scores) {
    EXPECT_TRUE(std::isfinite(score.distance_m)) << name;
    EXPECT_GE(score.distance_m, 0.0) << name;
  }
}

TEST(QuadrotorFlight, ThroughShallowClearWaterTheLidarReadsTowardsTheInvert) {
  // 0.15 m of clear water (a = 0.5 /m) and a 20° lean into a draught: the surface's glints
  // fade, the invert's echo through the water is as strong, and the two merge deeper than the
  // surface but short of the invert's own time of flight, n·path ≈ 0.21 m further. In the
  // sewer's 0.6 m of turbid used water (a = 10 /m) the invert's echo is lost.
  ScenarioConfig c = overTheWater(0.5, 0.0);
  c.scene.tunnel.water_depth_m = 0.15;
  render::Material& w = c.scene.materials.at("used_water");
  w.attenuation_per_m = 0.5;
  w.foam_fraction = 0;
  c.trajectory.flight.draught_mps2 = kGravity_mps2 * std::tan(20 * M_PI / 180);
  const RunResult clear = Scenario(c).run();
  const double full = 1.33 * 0.15 / std::cos(std::asin(std::sin(20 * M_PI / 180) / 1.33));
  EXPECT_GT(clear.lidar.mean_excess_m, 0.3 * full);
  EXPECT_LT(clear.lidar.mean_excess_m, full);
  EXPECT_LT(clear.lidar.no_return_fraction, 0.02);
  for (const auto& [name, score] : clear.scores) EXPECT_TRUE(std::isfinite(score.distance_m)) << name;
  const RunResult sewer = Scenario(overTheWater(0.5, 0.0)).run();
  EXPECT_LT(std::abs(sewer.lidar.mean_excess_m), 0.005);
}

TEST(QuadrotorFlight, FoamCarriesTheLidarWhereBareWaterDropsItsPulses) {
  // Leaning 27° over the water most pulses find no return (the test above); where foam
  // floats, a matt and bright surface, every pulse returns from it.
  ScenarioConfig c = overTheWater(0.5, 0.0);
  c.trajectory.standoff_m = 2.3;
  c.trajectory.flight.draught_mps2 = 5.0;
  c.scene.materials.at("used_water").foam_fraction = 0;
  const double bare = Scenario(c).run().lidar.no_return_fraction;
  EXPECT_GT(bare, 0.1);
  c.scene.materials.at("used_water").foam_fraction = 1.0;
  EXPECT_EQ(Scenario(c).run().lidar.no_return_fraction, 0.0);
}

TEST(QuadrotorFlight, TheCameraSeesFoamOnTheShareOfTheWaterItCovers) {
  // A wide view (2 m of water) with foam on a fifth of it, against the same view without: the
  // pixels that brighten are the foam's, and they cover about that fifth.
  ScenarioConfig c = overTheWater(0.5, 0.0);
  render::Material& w = c.scene.materials.at("used_water");
  const render::Scene scene = render::buildScene(c.scene);
  w.foam_fraction = 0.2;
  const render::Scene foamy = render::buildScene(c.scene);
  const render::Intrinsics wide = render::Intrinsics::centred(256, 180.0);
  render::Renderer a(scene, wide), b(foamy, wide);
  double covered = 0;
  int views = 0;
  for (double x = 10; x < 50; x += 4, ++views) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Trajectory::restRotation(Facing::Floor);
    T.translation() = Eigen::Vector3d(x, 0, 2.1);
    const render::Lighting ambient{1.0, {}, std::nullopt};
    const cv::Mat bare = a.render(T, ambient).radiance, with = b.render(T, ambient).radiance;
    cv::Mat brighter = with > 2.0 * bare;
    covered += cv::countNonZero(brighter) / double(brighter.total());
  }
  EXPECT_NEAR(covered / views, 0.2, 0.05);
}

/// The radiance's mean and std over the view, at t = 1 s of the lit floor's hover.
std::pair<double, double> viewStatistics(const ScenarioConfig& c) {
  const cv::Mat radiance = Scenario(c).view(1.0, 0).native.radiance;
  cv::Scalar mean, std;
  cv::meanStdDev(radiance, mean, std);
  return {mean[0], std[0]};
}

TEST(QuadrotorFlight, FogDimsTheSurfaceByBeerLambertAndVeilsIt) {
  // LEDs beside the lens, the floor 1.45 m away: their light goes there and back, so the
  // surface's texture reaches the camera times e^(−2σd); the back-scatter adds a uniform veil.
  ScenarioConfig c = hoverRocking(0.0, 1.0);
  const auto [clear_mean, clear_std] = viewStatistics(c);
  const double sigma = 0.2;
  c.scene.fog.extinction_per_m = sigma;
  const auto [foggy_mean, foggy_std] = viewStatistics(c);
  const double beer_lambert = std::exp(-2 * sigma * 1.45);
  EXPECT_NEAR(foggy_std / clear_std, beer_lambert, 0.1 * beer_lambert);
  const double veil = foggy_mean - clear_mean * beer_lambert;
  EXPECT_GT(veil, 0.01 * clear_mean);
  c.scene.fog.extinction_per_m = 2 * sigma;  // thin fog: the veil grows about as σ
  const double thicker = viewStatistics(c).first - clear_mean * std::exp(-4 * sigma * 1.45);
  EXPECT_GT(thicker, 1.3 * veil);
}

TEST(QuadrotorFlight, AGaitKeyWithAQuadrotorIsAConfigError) {
  const std::string text =
      "scene: ../scenes/passenger_tunnel.yaml\n"
      "trajectory: {carrier: quadrotor, nod_amplitude_deg: 1.0}\n";
  try {
    loadScenarioText(text, "x.yaml", test::sourcePath("configs"));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.nod_amplitude_deg: expected 0 with carrier: quadrotor"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tunnelsim::sim
