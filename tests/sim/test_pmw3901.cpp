// The PMW3901 behaviour model: each documented behaviour (counts per radian, the rate and
// range limits, SQUAL, the motion burst's clearing and its int16 registers) and each assumed
// one (the reference frame kept for slow motion, no motion below the SQUAL floor, the frames
// stretched in the dark), and its log read back as it was written.

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "estimator/sensor_log.hpp"
#include "sim/module/camera_sensor.hpp"
#include "sim/module/module_options.hpp"
#include "sim/module/pmw3901.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

constexpr double kFrameS = 1.0 / 126;

/// A smooth random surface, larger than the chip's view (blurred noise: features a few pixels wide).
cv::Mat surface(uint64_t seed, double contrast = 1.0) {
  cv::Mat noise = test::randomTexture(160, 160, seed), smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 1.2);
  cv::Mat out;
  smooth.convertTo(out, CV_8U, 4.0 * contrast, 128 - 4.0 * contrast * 128);
  return out;
}

/// The 35×35 view of `world` with its image moved by (x, y) pixels from the centre.
cv::Mat view(const cv::Mat& world, double x, double y) {
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, x - (world.cols - 35) / 2.0, 0, 1, y - (world.rows - 35) / 2.0);
  cv::Mat out;
  cv::warpAffine(world, out, shift, cv::Size(35, 35), cv::INTER_CUBIC);
  return out;
}

/// Counts the chip gives for an image moving (vx, vy) pixels a frame over `frames` frames, read once.
estimator::MotionBurst moveAndRead(Pmw3901& chip, const cv::Mat& world, double vx, double vy, int frames,
                                   double range_m = 1.0) {
  for (int i = 0; i <= frames; ++i) chip.onFrame(view(world, vx * i, vy * i), 1e-3, kFrameS, range_m);
  return chip.readBurst();
}

double countsPerPx(const Pmw3901Options& o) { return o.counts_per_rad / pmw3901FocalPx(o); }

TEST(Pmw3901, ItsLensTakes42DegreesAcross35Pixels) {
  const Pmw3901Options o;
  EXPECT_NEAR(2 * std::atan(17.5 / pmw3901FocalPx(o)) * 180 / M_PI, 42.0, 1e-9);
  const CameraOptions c = pmw3901Camera(o);
  EXPECT_EQ(c.window_px, 35);
  EXPECT_NEAR(2 * std::atan(17.5 * c.pixel_pitch_um * 1e-3 / c.focal_length_mm) * 180 / M_PI, 42.0, 1e-9);
}

TEST(Pmw3901, CountsAreTheImagesMotionAt500PerRadian) {
  const Pmw3901Options o;
  for (const auto& [vx, vy] : {std::pair{0.7, 0.0}, {0.0, -1.3}, {1.1, 0.6}}) {
    Pmw3901 chip(o);
    const estimator::MotionBurst b = moveAndRead(chip, surface(3), vx, vy, 40);
    EXPECT_EQ(b.motion, 0xB0);
    EXPECT_NEAR(b.delta_x, 40 * vx * countsPerPx(o), 0.02 * 40 * std::hypot(vx, vy) * countsPerPx(o) + 1);
    EXPECT_NEAR(b.delta_y, 40 * vy * countsPerPx(o), 0.02 * 40 * std::hypot(vx, vy) * countsPerPx(o) + 1);
  }
}

TEST(Pmw3901, ASlowDriftIsMeasuredAgainstAKeptReferenceFrame) {
  // 0.05 px a frame: each frame's own sub-pixel error would swamp it; the reference kept until
  // the view has moved a pixel does not.
  const Pmw3901Options o;
  Pmw3901 chip(o);
  const estimator::MotionBurst b = moveAndRead(chip, surface(5), 0.05, 0.0, 200);
  EXPECT_NEAR(b.delta_x, 10.0 * countsPerPx(o), 0.03 * 10.0 * countsPerPx(o));
}

TEST(Pmw3901, MotionFasterThanItsRateLimitIsLost) {
  Pmw3901Options o;
  o.search_px = 5;  // the search reaches past the limit: the limit, not the search, loses it
  const double limit_px = o.max_rate_rad_s * pmw3901FocalPx(o) * kFrameS;  // 2.68 px a frame
  Pmw3901 slow(o), fast(o);
  const estimator::MotionBurst within = moveAndRead(slow, surface(7), 0.9 * limit_px, 0, 10);
  EXPECT_EQ(within.motion, 0xB0);
  EXPECT_GT(within.delta_x, 0.9 * 10 * 0.9 * limit_px * countsPerPx(o));
  const estimator::MotionBurst beyond = moveAndRead(fast, surface(7), 1.1 * limit_px, 0, 10);
  EXPECT_EQ(beyond.motion, 0x30);
  EXPECT_EQ(beyond.delta_x, 0);
}

TEST(Pmw3901, MotionBeyondItsSearchIsNotTakenForTheSearchsEdge) {
  Pmw3901Options o;
  o.max_rate_rad_s = 1e9;  // only the search limits it
  Pmw3901 chip(o);
  const estimator::MotionBurst b = moveAndRead(chip, surface(8), o.search_px + 1.0, 0, 10);
  EXPECT_EQ(b.motion, 0x30);
  EXPECT_EQ(b.delta_x, 0);
}

TEST(Pmw3901, ASurfaceNearerThanItsWorkingRangeGivesNoMotion) {
  const Pmw3901Options o;
  Pmw3901 near(o), far(o);
  EXPECT_EQ(moveAndRead(near, surface(9), 1.0, 0, 10, 0.9 * o.min_range_m).delta_x, 0);
  EXPECT_GT(moveAndRead(far, surface(9), 1.0, 0, 10, 1.1 * o.min_range_m).delta_x, 0);
}

TEST(Pmw3901, SqualIsAQuarterOfTheFeaturesAndBelowItsFloorNothingMoves) {
  // A checkerboard: every pixel steps 2 × 40 DN to its neighbours, so all 34 × 34 are features.
  cv::Mat board(35, 35, CV_8U);
  for (int y = 0; y < 35; ++y)
    for (int x = 0; x < 35; ++x) board.at<uint8_t>(y, x) = (x + y) % 2 ? 148 : 108;
  EXPECT_EQ(countFeatures(board, 80), 34 * 34);
  EXPECT_EQ(countFeatures(board, 81), 0);
  Pmw3901Options o;
  o.feature_threshold_dn = 80;
  Pmw3901 chip(o);
  chip.onFrame(board, 1e-3, kFrameS, 1.0);
  EXPECT_EQ(chip.readBurst().squal, 255);  // 1156 / 4, saturated
  board.rowRange(17, 35).setTo(128);  // rows 0–15 keep their 34 features each; row 16 steps down by 20
  EXPECT_EQ(countFeatures(board, 80), 16 * 34);
  chip.onFrame(board, 1e-3, kFrameS, 1.0);
  EXPECT_EQ(chip.readBurst().squal, 16 * 34 / 4);
  // A faint surface: too few features, so the chip counts nothing though the view moves.
  Pmw3901 faint(Pmw3901Options{});
  const estimator::MotionBurst b = moveAndRead(faint, surface(11, 0.08), 1.0, 0, 10);
  EXPECT_LT(b.squal, Pmw3901Options{}.squal_min);
  EXPECT_EQ(b.motion, 0x30);
  EXPECT_EQ(b.delta_x, 0);
}

TEST(Pmw3901, ABurstClearsTheCountsButKeepsTheirFractions) {
  const Pmw3901Options o;
  Pmw3901 chip(o), once(o);
  const cv::Mat world = surface(13);
  int summed = 0;
  for (int read = 0; read < 8; ++read) {
    for (int i = 0; i < 5; ++i) {
      const int frame = read * 5 + i;
      chip.onFrame(view(world, 0.13 * frame, 0), 1e-3, kFrameS, 1.0);
      once.onFrame(view(world, 0.13 * frame, 0), 1e-3, kFrameS, 1.0);
    }
    summed += chip.readBurst().delta_x;
  }
  const estimator::MotionBurst all = once.readBurst();
  EXPECT_NEAR(summed, all.delta_x, 1);
  const estimator::MotionBurst again = once.readBurst();
  EXPECT_EQ(again.delta_x, 0);
  EXPECT_EQ(again.motion, 0x30);
}

TEST(Pmw3901, ItsCountRegistersSaturateAtInt16) {
  Pmw3901Options o;
  o.counts_per_rad = 5e5;  // a thousand times the chip's: 10 px is 1.1e5 counts
  Pmw3901 chip(o);
  EXPECT_EQ(moveAndRead(chip, surface(15), 1.0, -1.0, 10).delta_x, 32767);
}

TEST(Pmw3901, InTheDarkItsShutterClimbsToItsLimitAndTheFramesStretch) {
  const Pmw3901Options o;
  CameraSensor camera(pmw3901Camera(o));
  cv::RNG rng(1);
  const cv::Mat dim(35, 35, CV_32F, cv::Scalar(1e-4));  // W/m²/sr: far below what fills a pixel
  for (int i = 0; i < 200; ++i) camera.capture(dim, rng);
  EXPECT_NEAR(camera.exposure_s(), o.max_shutter_s, 1e-12);
  EXPECT_EQ(camera.framePeriod_us(), std::llround(o.max_shutter_s * 1e6));
  Pmw3901 chip(o);
  chip.onFrame(camera.capture(dim, rng), camera.exposure_s(), o.max_shutter_s, 1.0);
  EXPECT_EQ(chip.readBurst().shutter, std::lround(o.max_shutter_s * o.shutter_clock_hz));
}

TEST(Pmw3901, ItsLogReadsBackAsItWasWritten) {
  estimator::SensorLog log;
  int64_t previous = -1;
  for (int i = 1; i <= 5; ++i) {
    estimator::MotionBurst b;
    b.motion = i % 2 ? 0xB0 : 0x30;
    b.delta_x = static_cast<int16_t>(-37 * i);
    b.delta_y = static_cast<int16_t>(11 * i);
    b.squal = static_cast<uint8_t>(40 + i);
    b.raw_data_sum = 90, b.max_raw_data = 200, b.min_raw_data = 3;
    b.shutter = static_cast<uint16_t>(800 + i);
    log.push_back(estimator::fromMotionBurst(b, 100000 * i, previous, 180 + i));
    log.back().imu_samples = 50;
    log.back().imu_dv_z_mps = estimator::loggedImuDv(-0.981);
    previous = 100000 * i;
  }
  std::stringstream csv;
  estimator::writeLog(csv, log);
  EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')), "t_us,pmw_motion,pmw_delta_x,pmw_delta_y,pmw_squal,"
            "pmw_raw_data_sum,pmw_max_raw_data,pmw_min_raw_data,pmw_shutter,range_raw_cm,imu_samples,"
            "imu_dv_x_mps,imu_dv_y_mps,imu_dv_z_mps");
  const estimator::SensorLog back = estimator::readLog(csv, "pmw.csv");
  ASSERT_EQ(back.size(), log.size());
  for (size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(back[i].pixel_flow_x_integral_rad, log[i].pixel_flow_x_integral_rad);
    EXPECT_EQ(back[i].pixel_flow_y_integral_rad, log[i].pixel_flow_y_integral_rad);
    EXPECT_EQ(back[i].integration_timespan_us, log[i].integration_timespan_us);
    EXPECT_EQ(back[i].quality, log[i].quality);
    EXPECT_EQ(back[i].burst.shutter, log[i].burst.shutter);
    EXPECT_EQ(back[i].range_raw_cm, log[i].range_raw_cm);
    EXPECT_EQ(back[i].imu_dv_z_mps, log[i].imu_dv_z_mps);
  }
  // The counts as the PX4Flow's integral means them: x = Δy / 500, y = −Δx / 500.
  EXPECT_DOUBLE_EQ(back[0].pixel_flow_x_integral_rad, 11 / 500.0);
  EXPECT_DOUBLE_EQ(back[0].pixel_flow_y_integral_rad, 37 / 500.0);
  EXPECT_EQ(back[0].integration_timespan_us, 0u);  // no read before the first
  EXPECT_EQ(back[1].integration_timespan_us, 100000u);
  EXPECT_EQ(back[0].quality, 41);  // SQUAL, with the motion bit
  EXPECT_EQ(back[1].quality, 0);   // no motion bit: no flow
}

TEST(Pmw3901, ABadRegisterInItsLogIsAnErrorNamingTheLineAndColumn) {
  std::stringstream csv;
  csv << fmt::format("{}\n", fmt::join(estimator::pmw3901LogColumns(), ","))
      << "100000,176,40000,0,50,90,200,3,800,180,0,0,0,0\n";
  try {
    estimator::readLog(csv, "pmw.csv");
    FAIL() << "read a delta beyond int16";
  } catch (const estimator::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("pmw.csv:2: column 'pmw_delta_x'"), std::string::npos) << e.what();
  }
}

TEST(Pmw3901, InTheModuleItsBoardReplacesThePx4FlowAndItsLens) {
  ModuleOptions m;
  m.flow.method = FlowMethodKind::Pmw3901;
  const ModuleCost cost = moduleCost(m);
  std::vector<std::string> parts;
  for (const PartLine& l : cost.parts) parts.push_back(l.part);
  EXPECT_NE(std::find(parts.begin(), parts.end(), "pmw3901"), parts.end());
  EXPECT_EQ(std::find(parts.begin(), parts.end(), "px4flow"), parts.end());
  EXPECT_EQ(std::find(parts.begin(), parts.end(), "lens"), parts.end());
  EXPECT_EQ(flowCamera(m).window_px, 35);
}

}  // namespace
}  // namespace tunnelsim::sim
