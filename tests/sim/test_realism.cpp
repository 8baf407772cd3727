// Light, materials and camera that fail for the same reasons a real tunnel does.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/run/contact_sheet.hpp"
#include "sim/module/px4flow.hpp"
#include "sim/run/scenario.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

/// A scenario in a plain 4 × 3 m tunnel whose every surface is `m`, module 1 m from `facing`,
/// no module light unless the test turns it on.
ScenarioConfig plainTunnel(const render::Material& m, Facing facing = Facing::Floor) {
  ScenarioConfig c;
  c.scene.materials["m"] = m;
  c.scene.surfaces = {"m", "m", "m"};
  c.scene.tunnel.length_m = 20;
  c.trajectory.facing = facing;
  c.trajectory.distance_m = 5;
  c.module.lighting = LightingPreset::NoLeds;
  return c;
}

double meanFeatureDiff(const cv::Mat& frame) {
  double sum = 0;
  for (int y = 9; y <= 41; y += 8)
    for (int x = 9; x <= 41; x += 8) sum += px4flowComputeDiff(frame.ptr<uint8_t>(), x, y, 64);
  return sum / 25;
}

TEST(Realism, ReliefShowsUnderAGrazingLampAndVanishesUnderTheCoaxialLed) {
  render::Material relief;
  relief.contrast = 0.0;  // no albedo texture: only the relief can make features
  relief.relief_m = 0.0005;
  relief.relief_scale_m = 0.004;
  // Grazing: a lamp 0.3 m above the floor, 3 m along the tunnel from the point seen.
  ScenarioConfig grazing = plainTunnel(relief);
  grazing.scene.lamps = {20.0, 5.0, 0.0, 0.3, 40.0};
  // Co-axial: the module's LEDs, right beside the lens.
  ScenarioConfig coaxial = plainTunnel(relief);
  coaxial.module.lighting = LightingPreset::Leds;
  coaxial.module.leds.offsets_m = {{0.0, 0.005, 0.0}};
  Scenario a(grazing), b(coaxial);
  // Camera at x = 2 m at t = 0, both exposures settled on the same target brightness.
  const cv::Mat lit_grazing = a.view(0.0, 300).frame, lit_coaxial = b.view(0.0, 300).frame;
  EXPECT_NEAR(cv::mean(lit_grazing)[0], cv::mean(lit_coaxial)[0], 12.0);
  const double d_grazing = meanFeatureDiff(lit_grazing), d_coaxial = meanFeatureDiff(lit_coaxial);
  EXPECT_GT(d_grazing, 40.0);             // enough for the firmware's feature test
  EXPECT_GT(d_grazing, 4.0 * d_coaxial);  // and several times what co-axial light leaves
}

TEST(Realism, GlazeHighlightLandsAtTheMirrorPointAndSaturatesUpClose) {
  render::Material glaze;
  glaze.albedo = 0.1;
  glaze.contrast = 0.0;
  glaze.specular = 0.05;
  glaze.roughness = 0.02;
  ScenarioConfig c = plainTunnel(glaze, Facing::LeftWall);
  c.module.lighting = LightingPreset::Leds;
  c.module.leds.offsets_m = {{0.0, 0.04, 0.0}};  // 4 cm along camera y
  c.module.camera.auto_exposure.aec = false;
  Scenario far(c);
  // Mirror point of an LED 4 cm beside the lens on a wall 1 m away: half way, 2 cm along y,
  // which is f·0.02/1 = 53.3 native pixels below the centre.
  const cv::Mat radiance = far.view(0.0).native.radiance;
  cv::Point peak;
  cv::minMaxLoc(radiance, nullptr, nullptr, nullptr, &peak);
  EXPECT_NEAR(peak.x, 128.0, 2.0);
  EXPECT_NEAR(peak.y, 128.0 + 2666.67 * 0.02, 2.0);

  // At 0.3 m with the mirror point in view and the exposure settled on the whole frame, the
  // highlight clips while the mean sits near the target.
  c.module.camera.auto_exposure.aec = true;
  c.module.leds.offsets_m = {{0.0, 0.02, 0.0}};
  c.trajectory.standoff_m = 0.3;
  Scenario close(c);
  const cv::Mat frame = close.view(0.0, 300).frame;
  double hi;
  cv::minMaxLoc(frame, nullptr, &hi);
  EXPECT_EQ(hi, 255.0);
  EXPECT_GT(cv::countNonZero(frame == 255), 3);
  EXPECT_LT(cv::mean(frame)[0], 120.0);
}

/// The module beside a wall of albedo contrast `contrast`, lit by its structured light only,
/// at a fixed exposure.
ScenarioConfig structuredLightOnWallConfig(double contrast, bool speckle) {
  render::Material wall;
  wall.contrast = contrast;
  ScenarioConfig c = plainTunnel(wall, Facing::LeftWall);
  c.module.lighting = LightingPreset::StructuredLight;
  c.module.camera.auto_exposure.aec = false;
  c.module.structured_light.laser_speckle = speckle;
  return c;
}
Scenario structuredLightOnWall(double contrast, bool speckle = false) {
  return Scenario(structuredLightOnWallConfig(contrast, speckle));
}

/// The laser's own light in a view: radiance with speckle over radiance without, per binned
/// pixel (dots of the pattern widened until they overlap, so every pixel is lit).
cv::Mat binnedSpeckle(double t_s, Scenario& with, Scenario& without) {
  const Eigen::Isometry3d T = with.trajectory().T_world_camera(t_s);
  const cv::Mat a = with.renderer().render(T, with.lights().at(T)).radiance;
  const cv::Mat b = without.renderer().render(T, without.lights().at(T)).radiance;
  cv::Mat binned_a, binned_b;
  cv::resize(a, binned_a, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  cv::resize(b, binned_b, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  return binned_a / binned_b;
}

ScenarioConfig evenlyLitWall(bool speckle) {
  ScenarioConfig c = structuredLightOnWallConfig(0.0, speckle);
  c.module.structured_light.spot_deg = c.module.structured_light.pitch_deg;
  return c;
}

TEST(Realism, LaserSpeckleContrastIsTheGrainsPerBinnedPixel) {
  Scenario with(evenlyLitWall(true)), without(evenlyLitWall(false));
  const cv::Mat ratio = binnedSpeckle(1.0, with, without);
  cv::Scalar mean, sd;
  cv::meanStdDev(ratio, mean, sd);
  // The speckle's correlation area through an F1.4 pupil at 650 nm: (4/π)(λ·F#)² = 1.054 µm²;
  // a 24 µm binned pixel sums 576 / 1.054 = 547 of them: contrast 1/√547 = 0.0428.
  const CameraOptions& cam = with.config().module.camera;
  const double lambda_f = with.config().module.structured_light.wavelength_nm * 1e-9 * cam.f_number;
  const double cells = std::pow(cam.pixel_pitch_um * 1e-6 * cam.binning, 2) / (4.0 / M_PI * lambda_f * lambda_f);
  const double predicted = 1.0 / std::sqrt(cells);
  EXPECT_NEAR(predicted, 0.0428, 0.0005);
  EXPECT_NEAR(mean[0], 1.0, 0.03);
  EXPECT_NEAR(sd[0] / mean[0], predicted, 0.2 * predicted);
}

TEST(Realism, LaserSpeckleMovesWithTheSurfaceAndItsEnvelopeStaysWithTheModule) {
  Scenario with(evenlyLitWall(true)), without(evenlyLitWall(false));
  const double dt = 0.01;  // 5 mm along the wall at 0.5 m/s: 3.3 binned pixels at 1 m
  const cv::Mat a = binnedSpeckle(1.0, with, without), b = binnedSpeckle(1.0 + dt, with, without);
  const cv::Point2d shift = cv::phaseCorrelate(a, b);
  const double moved_m = with.trajectory().alongTrack(1.0 + dt) - with.trajectory().alongTrack(1.0);
  const double expected_px = moved_m / 1.0 * 16e-3 / 24e-6;
  EXPECT_NEAR(std::hypot(shift.x, shift.y), expected_px, 0.25) << shift;
  // The envelope (the pattern without speckle) has not moved.
  const Eigen::Isometry3d Ta = without.trajectory().T_world_camera(1.0), Tb = without.trajectory().T_world_camera(1.0 + dt);
  const cv::Mat ea = without.renderer().render(Ta, without.lights().at(Ta)).radiance;
  const cv::Mat eb = without.renderer().render(Tb, without.lights().at(Tb)).radiance;
  EXPECT_LT(cv::norm(ea, eb, cv::NORM_L2) / cv::norm(ea, cv::NORM_L2), 0.01);
}

TEST(Realism, StructuredLightOnAFlatWallStandsStillInTheImage) {
  Scenario plain = structuredLightOnWall(0.0);
  const cv::Mat a = plain.view(0.5).native.radiance, b = plain.view(3.7).native.radiance;
  double lo, hi;
  cv::minMaxLoc(a, &lo, &hi);
  ASSERT_GT(hi, 5 * lo);  // the pattern is there
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-3 * hi) << "the module moved 1.6 m along the wall";
  // The same light on a textured wall: the texture moves, the pattern does not.
  Scenario textured = structuredLightOnWall(0.3);
  EXPECT_GT(cv::norm(textured.view(0.5).native.radiance, textured.view(3.7).native.radiance, cv::NORM_INF),
            0.1 * hi);
}

/// The laser's light on a plain wall with the pattern turned by `roll_deg` about its own axis,
/// the projector on the lens's axis (so that the turn is about the image's centre).
cv::Mat rolledPattern(double roll_deg) {
  ScenarioConfig c = structuredLightOnWallConfig(0.0, false);
  c.module.structured_light.offset_m = Eigen::Vector3d::Zero();
  c.module.structured_light.zero_order_fraction = 0;  // its one spot on the axis would outshine the dots
  c.module.structured_light.roll_deg = roll_deg;
  Scenario s(c);
  return s.view(1.0).native.radiance;
}

TEST(Realism, RollTurnsTheDotGridAboutItsOwnAxis) {
  const cv::Mat square = rolledPattern(0.0);
  double lo, hi;
  cv::minMaxLoc(square, &lo, &hi);
  ASSERT_GT(hi, 5 * lo);  // the dots are there
  // A square grid turned a quarter turn lands on itself; turned by 45° its dots fall elsewhere.
  EXPECT_LT(cv::norm(square, rolledPattern(90.0), cv::NORM_INF), 1e-3 * hi);
  EXPECT_GT(cv::norm(square, rolledPattern(45.0), cv::NORM_INF), 0.3 * hi);
  // Turning it leaves the light it casts: the same dots, only elsewhere.
  EXPECT_NEAR(cv::mean(rolledPattern(45.0))[0], cv::mean(square)[0], 0.1 * cv::mean(square)[0]);
}

TEST(Realism, AutoExposureConvergesToTheTargetAndHitsItsLimitsInTheDark) {
  CameraOptions o;
  o.auto_exposure.gain_max = 64;  // let AGC work (the firmware's default 16 pins the gain at 1×)
  CameraSensor lit(o);
  cv::RNG rng(1);
  const cv::Mat uniform(256, 256, CV_32F, cv::Scalar(0.3));
  cv::Mat frame;
  for (int i = 0; i < 200; ++i) frame = lit.capture(uniform, rng);
  EXPECT_NEAR(cv::mean(frame)[0], 20 * 4.0, 1.5);  // BRIGHT 20 of 64
  EXPECT_EQ(lit.gain(), 1.0);                     // exposure alone sufficed

  CameraSensor dark(o);
  const cv::Mat dim(256, 256, CV_32F, cv::Scalar(1e-4));
  for (int i = 0; i < 300; ++i) frame = dark.capture(dim, rng);
  EXPECT_DOUBLE_EQ(dark.exposure_s(), dark.maxExposure_s());
  EXPECT_DOUBLE_EQ(dark.gain(), 4.0);
  EXPECT_LT(cv::mean(frame)[0], 80.0);
  // The frame stretches to fit the exposure: 500 rows of 19 µs is 9.5 ms, not 2.5 ms.
  EXPECT_EQ(dark.framePeriod_us(), 9500);
}

TEST(Realism, NoiseOfAFlatPatchMatchesTheModel) {
  CameraOptions o;
  o.auto_exposure.aec = o.auto_exposure.agc = false;
  o.analog_gain = 4.0;
  CameraSensor camera(o);
  const double mean_e = 4000.0;
  const cv::Mat radiance(256, 256, CV_32F, cv::Scalar(mean_e / camera.electronsPerRadiance()));
  cv::RNG rng(5);
  cv::Mat dn;
  camera.digitise(radiance, rng).convertTo(dn, CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(dn, mean, sd);
  const double k = o.conversion_gain_dn_per_e * o.analog_gain;
  const double signal_e = mean_e - o.dark_current_e_per_s * o.exposure_s;  // radiance covers it all
  const double e_variance_binned = (mean_e + o.read_noise_e * o.read_noise_e) / 16.0;
  const double predicted = e_variance_binned * k * k + 1.0 / 12.0;  // + rounding in the ADC
  EXPECT_NEAR(mean[0], (signal_e + o.dark_current_e_per_s * o.exposure_s) * k, 1.0);
  EXPECT_NEAR(sd[0] * sd[0], predicted, 0.1 * predicted);
}

/// Share of a run's readouts the paper's prediction would bridge (quality ≤ 100).
double lowQualityShare(const RunResult& r) {
  size_t low = 0;
  for (const estimator::Readout& x : r.log) low += x.quality <= 100;
  return double(low) / r.log.size();
}

TEST(Realism, WornPatchesDropALitFloorsReadoutsInProportionToTheirShare) {
  // The field's lit floor: quality 255 everywhere on a uniform texture. Worn smooth patches
  // (no texture left) of 0.25 m: the readouts inside them fail, about as often as their share.
  ScenarioConfig c = loadScenario(test::sourcePath("configs/passenger_tunnel.yaml"));
  c.trajectory.distance_m = 8.0;
  render::Material& floor = c.scene.materials.at("textured_concrete");
  floor.worn_texture = 0.0;
  floor.worn_scale_m = 0.25;
  std::vector<double> shares;
  for (double fraction : {0.0, 0.15, 0.4}) {
    floor.worn_fraction = fraction;
    shares.push_back(lowQualityShare(Scenario(c).run()));
    EXPECT_NEAR(shares.back(), fraction, 0.1) << "worn fraction " << fraction;
  }
  EXPECT_EQ(shares[0], 0.0);
  EXPECT_LT(shares[1], shares[2]);
}

TEST(Realism, EveryFieldTestConditionRunsEndToEnd) {
  const ScenarioConfig base = loadScenario(test::sourcePath("configs/passenger_tunnel.yaml"));
  for (Facing f : {Facing::Floor, Facing::LeftWall, Facing::Ceiling}) {
    for (LightingPreset l : {LightingPreset::NoLeds, LightingPreset::Leds, LightingPreset::StructuredLight,
                             LightingPreset::LedsAndStructuredLight}) {
      ScenarioConfig c = base;
      c.trajectory.facing = f;
      c.module.lighting = l;
      c.trajectory.distance_m = 0.3;
      const RunResult r = Scenario(c).run();
      EXPECT_GE(r.log.size(), 6u) << int(f) << "/" << int(l);
      EXPECT_GE(r.flow.mean_quality, 0.0);
      EXPECT_TRUE(std::isfinite(r.scores.at("standard").distance_m));
    }
  }
}

}  // namespace
}  // namespace tunnelsim::sim

namespace tunnelsim::sim {
namespace {

/// The dark floor of the field test (lamps only, exposure at its 9.5 ms cap): the radiance over
/// one exposure by the given motion-blur method, and with no blur at all. Drawn at 2×2 samples
/// per binned pixel without a surface cache, or (`cached`) as the batches draw it, one sample
/// per binned pixel from the cache.
cv::Mat darkFloorExposure(MotionBlurMethod method, int max_samples = 16,
                          LightingPreset lighting = LightingPreset::NoLeds, bool cached = false) {
  ScenarioConfig c = loadScenario(test::sourcePath("configs/passenger_tunnel.yaml"));
  c.module.camera.render_samples_per_binned_px = cached ? 1 : 2;
  c.module.camera.surface_cache = cached;
  c.module.lighting = lighting;
  c.module.structured_light.power_mw = 5.0;
  c.trajectory.distance_m = 3.0;
  c.module.camera.motion_blur = method;
  c.module.camera.motion_blur_px_per_sample = 1.0;  // the reference: a render per native pixel of motion
  c.module.camera.motion_blur_max_samples = max_samples;
  c.module.camera.exposure_s = 0.0095;
  c.module.camera.auto_exposure.aec = false;
  Scenario s(c);
  return s.exposure().at(1.3).radiance.clone();
}

double relativeRms(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_L2) / cv::norm(b, cv::NORM_L2);
}

TEST(Realism, ImageSpaceMotionBlurStaysCloseToTheSubExposureRenders) {
  const cv::Mat reference = darkFloorExposure(MotionBlurMethod::Renders);
  const cv::Mat image = darkFloorExposure(MotionBlurMethod::Image);
  const cv::Mat sharp = darkFloorExposure(MotionBlurMethod::Image, 1);
  const double blur_error = relativeRms(image, reference), no_blur_error = relativeRms(sharp, reference);
  // Measured: 0.62 % against 6.5 % without blur (4.6 mm of travel in the 9.5 ms exposure).
  RecordProperty("blur_error", std::to_string(blur_error));
  RecordProperty("no_blur_error", std::to_string(no_blur_error));
  EXPECT_LT(blur_error, 0.01);
  EXPECT_GT(no_blur_error, 5 * blur_error);  // the blur is there, and it is the right one
}

TEST(Realism, ImageSpaceMotionBlurLeavesTheLaserPatternSharpAndBlursItsSpeckle) {
  // The dots stay with the module (sharp in every sub-exposure), their speckle and the floor
  // under them move. Blurring the whole image would smear the dots.
  constexpr LightingPreset kLaser = LightingPreset::StructuredLight;
  const cv::Mat reference = darkFloorExposure(MotionBlurMethod::Renders, 16, kLaser);
  const cv::Mat image = darkFloorExposure(MotionBlurMethod::Image, 16, kLaser);
  const cv::Mat sharp = darkFloorExposure(MotionBlurMethod::Image, 1, kLaser);
  const double blur_error = relativeRms(image, reference), no_blur_error = relativeRms(sharp, reference);
  RecordProperty("blur_error", std::to_string(blur_error));
  RecordProperty("no_blur_error", std::to_string(no_blur_error));
  EXPECT_LT(blur_error, 0.02);
  EXPECT_GT(no_blur_error, 3 * blur_error);
}

TEST(Realism, ImageSpaceMotionBlurHoldsAtOneCachedSamplePerBinnedPixel) {
  // The batches' drawing: the blur spans about two pixels there. Measured: 1.54 % against 4.04 %
  // without blur (the cache's pixels are box means, smoother than 2×2 point samples: less for
  // the blur to do, and a two-pixel box is a coarser kernel).
  const cv::Mat reference = darkFloorExposure(MotionBlurMethod::Renders, 16, LightingPreset::NoLeds, true);
  const double blur_error = relativeRms(darkFloorExposure(MotionBlurMethod::Image, 16, LightingPreset::NoLeds, true), reference);
  const double no_blur_error = relativeRms(darkFloorExposure(MotionBlurMethod::Image, 1, LightingPreset::NoLeds, true), reference);
  EXPECT_LT(blur_error, 0.02);
  EXPECT_GT(no_blur_error, 2 * blur_error);
}

}  // namespace
}  // namespace tunnelsim::sim

namespace tunnelsim::sim {
namespace {

TEST(ContactSheet, TakesRenderedViewsOfAnyResolution) {
  // The rendered view beside the 64² frame may be drawn at any resolution.
  SheetCell cell;
  cell.surface = "floor";
  cell.lighting = "leds";
  cell.frame = cv::Mat(64, 64, CV_8U, cv::Scalar(80));
  for (int side : {64, 128, 256}) {
    cell.native_8bit = cv::Mat(side, side, CV_8U, cv::Scalar(200));
    const cv::Mat sheet = composeSheet({cell});
    // The right-hand panel is the rendered view, filled whatever its resolution.
    EXPECT_EQ(sheet.at<uint8_t>(sheet.rows - 10, 256 + 4 + 128), 200) << side;
  }
}

TEST(ContactSheet, APmw3901ModuleShowsItsOwnFramesAndSqual) {
  // compute_flow reads 64×64 frames only: a PMW3901's 35×35 is labelled with the chip's SQUAL.
  ScenarioConfig c = loadScenario(test::sourcePath("configs/floor_leds.yaml"));
  c.module.flow.method = FlowMethodKind::Pmw3901;
  c.module.camera.render_samples_per_binned_px = 1;
  const std::vector<SheetCell> cells = sheetCells(c, 0.5, 20);
  ASSERT_EQ(cells.size(), 12u);
  for (const SheetCell& cell : cells) {
    EXPECT_EQ(cell.frame.cols, 35);
    EXPECT_EQ(cell.quality_name, "SQUAL");
  }
  EXPECT_GT(cells[1].quality, 25);  // the textured floor under its LEDs: above the chip's squal_min
  EXPECT_EQ(cells[0].quality, 0);   // and in the dark
  Scenario scenario(c);
  const Scenario::SensorView view = scenario.view(0.5, 20);
  EXPECT_THROW(flowToNextFrame(scenario, view, 0.5, nullptr), std::invalid_argument);
}

TEST(ContactSheet, TilesShowWhatTheFeatureCheckReadAndWhatMatched) {
  // A texture moved by 2 px: every tile matched. The same frame with the left half flat: those
  // tiles never pass the check, and only their centre windows are drawn.
  const cv::Mat canvas = test::randomTexture(100, 100, 3);
  cv::Mat a = canvas(cv::Rect(18, 18, 64, 64)).clone(), b = canvas(cv::Rect(16, 18, 64, 64)).clone();
  a(cv::Rect(0, 0, 32, 64)).setTo(90);
  b(cv::Rect(0, 0, 32, 64)).setTo(90);
  Px4FlowDetail detail;
  px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), {}, 2500, {}, &detail);
  const int scale = 8;
  const cv::Mat drawn = drawTiles(a, detail, scale);
  ASSERT_EQ(drawn.type(), CV_8UC3);
  ASSERT_EQ(drawn.size(), cv::Size(64 * scale, 64 * scale));
  const cv::Vec3b green(0, 200, 0), grey(160, 160, 160);
  for (const Px4FlowTile& t : detail.tiles) {
    // The tile's top edge, a third of the way along (clear of its vote's arrow and its window).
    const cv::Vec3b edge = drawn.at<cv::Vec3b>(t.y * scale, t.x * scale + 8 * scale / 3);
    const cv::Vec3b window = drawn.at<cv::Vec3b>((t.y + 2) * scale, (t.x + 3) * scale);
    EXPECT_EQ(window, grey) << t.x << "," << t.y;
    if (t.x + 8 <= 32) {
      EXPECT_FALSE(t.featured);
      EXPECT_NE(edge, green) << t.x << "," << t.y;
    } else if (t.x >= 32) {
      EXPECT_TRUE(t.accepted);
      EXPECT_EQ(t.dx, 2);
      EXPECT_EQ(edge, green) << t.x << "," << t.y;
    }
  }
}

}  // namespace
}  // namespace tunnelsim::sim
