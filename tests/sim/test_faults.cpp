// Sensor and bus faults: each one, part by part, then what each does to a run's log and to
// every estimator (finite, never decreasing, in time order).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/run/scenario.hpp"
#include "sim/module/faults.hpp"
#include "sim/module/gyro.hpp"
#include "sim/module/lidar.hpp"
#include "sim/module/px4flow_board.hpp"
#include "sim/module/px4flow_i2c.hpp"
#include "sim/module/read_schedule.hpp"
#include "tests/support.hpp"

namespace tunnelsim::sim {
namespace {

// ---- the parts ---------------------------------------------------------------------------

TEST(Faults, BurstsStartAtTheirRateAndLastTheirMeanLength) {
  BurstProcess bursts(2.0, 0.1, 7);
  int active = 0, starts = 0;
  bool was = false;
  const int steps = 1'000'000;  // 1000 s in 1 ms steps
  for (int i = 0; i < steps; ++i) {
    const bool now = bursts.active(i * 1e-3);
    active += now;
    starts += now && !was;
    was = now;
  }
  // A renewal process: bursts of 0.1 s begun 0.5 s (mean gap) after the last one ended.
  EXPECT_NEAR(starts / 1000.0, 1 / (0.5 + 0.1), 0.15);
  EXPECT_NEAR(double(active) / steps, 0.1 / 0.6, 0.03);
  BurstProcess again(2.0, 0.1, 7), off(0.0, 0.1, 7);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(off.active(i * 0.01));
  BurstProcess first(2.0, 0.1, 7);
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(first.active(i * 1e-3), again.active(i * 1e-3));
}

TEST(Faults, LidarDropoutsReturnZeroAndLeaveTheOtherReadingsAsTheyWere) {
  LidarFaults f;
  f.dropout_rate_hz = 1.0;
  f.dropout_s = 0.2;
  LidarLite healthy({}, 3), faulty({}, 3, f, 11);
  int zeros = 0;
  for (int i = 0; i < 5000; ++i) {  // 100 s at 50 Hz
    const double t = i * 0.02;
    const int good = healthy.measure(t, 2.0), seen = faulty.measure(t, 2.0);
    if (seen == 0) ++zeros;
    else ASSERT_EQ(seen, good) << "t " << t;
  }
  EXPECT_NEAR(zeros / 5000.0, 0.2 / 1.2, 0.06);
}

TEST(Faults, LidarSpikesOnlyLengthenTheRangeAndDriftAddsItsBias) {
  LidarFaults spikes;
  spikes.spike_probability = 0.1;
  spikes.spike_extra_m = 3.0;
  LidarLite healthy({}, 3), faulty({}, 3, spikes, 11);
  int longer = 0;
  for (int i = 0; i < 2000; ++i) {
    const int good = healthy.measure(i * 0.02, 2.0), seen = faulty.measure(i * 0.02, 2.0);
    ASSERT_GE(seen, good);
    ASSERT_LE(seen, good + 300 / 1.07 + 1);
    longer += seen > good;
  }
  EXPECT_NEAR(longer / 2000.0, 0.1, 0.03);

  LidarFaults drift;
  drift.bias_drift_m_per_s = 0.01;
  LidarLite base({}, 3), drifting({}, 3, drift, 11);
  EXPECT_EQ(base.measure(0.0, 2.0), drifting.measure(0.0, 2.0));
  const int later = drifting.measure(100.0, 2.0) - base.measure(100.0, 2.0);  // +1 m
  EXPECT_NEAR(later, 100 / 1.07, 2);
}

TEST(Faults, StuckLidarRepeatsItsLastReading) {
  LidarFaults f;
  f.stuck_at_s = 1.0;
  f.stuck_for_s = 1.0;
  LidarLite lidar({}, 3, f, 11);
  int before = 0;
  for (int i = 0; i < 50; ++i) before = lidar.measure(i * 0.02, 2.0);
  for (int i = 50; i < 100; ++i) ASSERT_EQ(lidar.measure(i * 0.02, 2.0 + i), before);
  EXPECT_NE(lidar.measure(2.0, 5.0), before);
}

TEST(Faults, ReadsWithoutFaultsComeEveryPeriodOfTheLoggersClock) {
  ReadSchedule exact(10.0, 0.0, {}, 1);
  for (int k = 1; k <= 1000; ++k, exact.advance()) {
    ASSERT_EQ(exact.next().t_us, 100000 * k);
    ASSERT_FALSE(exact.next().missed);
  }
  ReadSchedule fast(10.0, 30.0, {}, 1);  // a crystal 30 ppm fast: 3 µs early each read
  for (int k = 1; k < 1000; ++k) fast.advance();
  EXPECT_EQ(fast.next().t_us, std::llround(1000 * 1e5 / (1 + 30e-6)));
}

TEST(Faults, JitteredLateAndMissedReads) {
  I2cFaults f;
  f.read_jitter_s = 0.004;
  f.late_read_probability = 0.1;
  f.late_read_s = 0.5;
  f.missed_read_probability = 0.2;
  ReadSchedule reads(10.0, 0.0, f, 5);
  int late = 0, missed = 0;
  int64_t last = 0;
  for (int k = 0; k < 5000; ++k, reads.advance()) {
    const int64_t gap = reads.next().t_us - last;
    last = reads.next().t_us;
    ASSERT_GE(gap, 100000);
    ASSERT_LE(gap, 100000 + 4000 + 500000);
    late += gap > 100000 + 4000;
    missed += reads.next().missed;
  }
  EXPECT_NEAR(late / 5000.0, 0.1, 0.02);
  EXPECT_NEAR(missed / 5000.0, 0.2, 0.02);
}

TEST(Faults, AReadTakesItsBitsOnTheBus) {
  EXPECT_EQ(transferDuration_us(28, 400000), 698);  // 31 bytes × 9 clocks at 400 kHz
  EXPECT_EQ(transferDuration_us(28, 100000), 2790);  // longer than a 2.5 ms frame
}

TEST(Faults, GyroSaturatesItsRegistersSticksAndStepsItsBias) {
  GyroOptions o;
  o.noise_rad_s = 0;
  GyroFaults f;
  f.stuck_at_s = 1.0;
  f.stuck_for_s = 0.5;
  f.bias_step_at_s = 2.0;
  f.bias_step_rad_s = {0.0, 0.1, 0.0};
  Gyro gyro(o, f, 1);
  const double full_scale = 286.7 * M_PI / 180;  // 32767 × 8.75 mdps at the firmware's 250 dps
  EXPECT_NEAR(o.fullScale_rad_s(), full_scale, 1e-3);
  // Camera (10, 10, 1) rad/s is chip (−10, 10, 1): both ends of int16, and 1 rad/s in digits.
  const GyroRegisters spun = gyro.read(0.0, {10.0, 10.0, 1.0});
  EXPECT_EQ(spun.x, -32768);
  EXPECT_EQ(spun.y, 32767);
  EXPECT_EQ(spun.z, 6548);  // 1 / (8.75 mdps in rad/s) = 6548.05
  EXPECT_EQ(gyro.read(1.2, {0.0, 0.0, 0.0}).z, 32767);  // stuck: the register's top
  EXPECT_EQ(gyro.read(1.6, {0.0, 0.0, 0.0}).z, 0);
  EXPECT_EQ(gyro.read(1.9, {0.0, 0.0, 0.0}).x, 0);
  EXPECT_EQ(gyro.read(2.1, {0.0, 0.0, 0.0}).x, -655);  // camera y 0.1 rad/s = chip x −654.8 digits
}

TEST(Faults, BoardClockWrapsAsTheFirmwaresUint32) {
  Px4FlowFaults f;
  f.boot_time_s = 4294.0;  // 0.967 s before the wrap
  Px4FlowBoard board({}, GyroOptions{}, f);
  EXPECT_EQ(board.clock_us(0), 4294000000u);
  EXPECT_EQ(board.clock_us(1'000'000), uint32_t(4295000000ull - (1ull << 32)));
}

TEST(Faults, RebootRestartsTheBoardsCountersAndClock) {
  Px4FlowFaults f;
  f.reboot_at_s = 1.0;
  f.reboot_s = 0.5;
  Px4FlowBoard board({}, GyroOptions{}, f);
  EXPECT_TRUE(board.up(999'999));
  EXPECT_FALSE(board.up(1'000'000));
  EXPECT_FALSE(board.up(1'499'999));
  EXPECT_TRUE(board.up(1'500'000));
  EXPECT_FALSE(board.rebootedBy(1'400'000));
  EXPECT_TRUE(board.rebootedBy(1'500'000));
  EXPECT_FALSE(board.rebootedBy(1'600'000));  // once
  EXPECT_EQ(board.clock_us(1'500'000), 500'000u);
  EXPECT_EQ(board.beginRead().frame_count_since_last_readout, 0);
}

// ---- the I2C double buffer ---------------------------------------------------------------

TEST(IntegralFrame, AFrameDuringAReadIsNeverPublishedAndItsFlowIsLost) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {0.0f, 1.0f, 255}, {});
  const I2cIntegralFrame during = acc.beginRead();
  acc.onFrame(5000, {0.0f, 2.0f, 255}, {});  // arrives while the bytes go out
  acc.endRead(kIntegralFrameBytes);
  EXPECT_EQ(during.frame_count_since_last_readout, 1);  // the transfer is never torn
  acc.onFrame(7500, {0.0f, 4.0f, 255}, {});
  const I2cIntegralFrame next = acc.read();
  EXPECT_EQ(next.frame_count_since_last_readout, 1);  // the 5000 frame: gone
  EXPECT_EQ(next.pixel_flow_x_integral, 60);          // 4 px only
  EXPECT_EQ(next.integration_timespan, 2500u);
}

TEST(IntegralFrame, AReadTooShortToEndTheFrameFreezesWhatEveryLaterReadReturns) {
  for (int bytes : {25, 26, 28}) {
    IntegralAccumulator acc;
    acc.onFrame(2500, {0.0f, 1.0f, 255}, {});
    acc.read(bytes);
    acc.onFrame(5000, {0.0f, 2.0f, 255}, {});
    acc.onFrame(7500, {0.0f, 2.0f, 255}, {});
    const I2cIntegralFrame f = acc.read(bytes);
    const bool ends = bytes >= kFrameEndingReadBytes;
    EXPECT_EQ(f.frame_count_since_last_readout, ends ? 2 : 1) << bytes << " bytes";
    EXPECT_EQ(f.pixel_flow_x_integral, ends ? 60 : 15) << bytes << " bytes";
  }
}

// ---- whole runs ----------------------------------------------------------------------------

struct FaultCase {
  const char* name;
  void (*apply)(ScenarioConfig&);
};

ScenarioConfig faultRun() {
  ScenarioConfig c = test::floorLeds(1.0);  // 2 s at 0.5 m/s
  c.module.camera.render_samples_per_binned_px = 1;
  return c;
}

void expectSaneTracks(const RunResult& r, const std::string& fault) {
  ASSERT_FALSE(r.log.empty()) << fault;
  for (size_t i = 1; i < r.log.size(); ++i) ASSERT_GT(r.log[i].t_us, r.log[i - 1].t_us) << fault;
  for (const auto& [name, track] : r.tracks) {
    ASSERT_EQ(track.t_us.size(), r.log.size());
    for (size_t i = 0; i < track.distance_m.size(); ++i) {
      ASSERT_TRUE(std::isfinite(track.distance_m[i])) << fault << " " << name << " row " << i;
      if (i > 0) {
        ASSERT_GE(track.distance_m[i], track.distance_m[i - 1]) << fault << " " << name << " row " << i;
      }
    }
  }
}

RunResult runWith(const std::function<void(ScenarioConfig&)>& apply) {
  ScenarioConfig c = faultRun();
  apply(c);
  Scenario s(c);
  return s.run();
}

TEST(FaultRuns, EveryFaultKeepsEveryEstimatorFiniteAndNeverDecreasing) {
  const FaultCase cases[] = {
      {"lidar dropouts", [](ScenarioConfig& c) { c.faults.lidar.dropout_rate_hz = 2; }},
      {"lidar spikes", [](ScenarioConfig& c) { c.faults.lidar.spike_probability = 0.3; }},
      {"lidar stuck", [](ScenarioConfig& c) { c.faults.lidar.stuck_at_s = 0.5; }},
      {"lidar drift", [](ScenarioConfig& c) { c.faults.lidar.bias_drift_m_per_s = -0.5; }},
      {"missed reads", [](ScenarioConfig& c) { c.faults.i2c.missed_read_probability = 0.3; }},
      {"late reads", [](ScenarioConfig& c) { c.faults.i2c.late_read_probability = 0.3; }},
      {"jitter", [](ScenarioConfig& c) { c.faults.i2c.read_jitter_s = 0.01; }},
      {"slow bus", [](ScenarioConfig& c) { c.module.i2c_clock_hz = 100000; }},
      {"clock wrap", [](ScenarioConfig& c) { c.faults.px4flow.boot_time_s = 4294.0; }},
      {"reboot", [](ScenarioConfig& c) { c.faults.px4flow.reboot_at_s = 0.7; c.faults.px4flow.reboot_s = 0.4; }},
      {"flash", [](ScenarioConfig& c) { c.faults.camera.flash_rate_hz = 3; }},
      {"fog", [](ScenarioConfig& c) { c.faults.camera.fog_start_s = 0.2; c.faults.camera.fog_per_s = 1; }},
      {"dropped frames", [](ScenarioConfig& c) { c.faults.camera.drop_probability = 0.3; }},
      {"gyro stuck", [](ScenarioConfig& c) { c.faults.gyro.stuck_at_s = 0.5; }},
      {"gyro bias step", [](ScenarioConfig& c) { c.faults.gyro.bias_step_at_s = 0.5; }},
  };
  for (const FaultCase& fc : cases) {
    expectSaneTracks(runWith([&](ScenarioConfig& c) {
                       fc.apply(c);
                       c.estimators.standard.gyro_compensation = true;  // so the gyro's faults reach an estimator
                     }),
                     fc.name);
  }
}

TEST(FaultRuns, TheLogShowsEachFaultAsTheModulesLogWould) {
  const RunResult healthy = runWith([](ScenarioConfig&) {});
  ASSERT_GE(healthy.log.size(), 20u);

  const RunResult missed = runWith([](ScenarioConfig& c) { c.faults.i2c.missed_read_probability = 0.3; });
  EXPECT_LT(missed.log.size(), healthy.log.size());  // rows missing, and the next carries the gap
  int max_frames = 0;
  for (const auto& r : missed.log) max_frames = std::max<int>(max_frames, r.frame_count_since_last_readout);
  EXPECT_GE(max_frames, 70);

  const RunResult dropouts = runWith([](ScenarioConfig& c) { c.faults.lidar.dropout_rate_hz = 2; });
  EXPECT_TRUE(std::any_of(dropouts.log.begin(), dropouts.log.end(), [](const auto& r) { return r.range_raw_cm == 0; }));

  const RunResult wrapped = runWith([](ScenarioConfig& c) { c.faults.px4flow.boot_time_s = 4294.5; });
  bool wrapped_once = false;
  for (size_t i = 1; i < wrapped.log.size(); ++i) wrapped_once |= wrapped.log[i].sonar_timestamp_us < wrapped.log[i - 1].sonar_timestamp_us;
  EXPECT_TRUE(wrapped_once);
  // The firmware's unsigned differences carry the spans across the wrap.
  for (const auto& r : wrapped.log) EXPECT_LE(r.integration_timespan_us, 110000u);

  const RunResult rebooted = runWith([](ScenarioConfig& c) { c.faults.px4flow.reboot_at_s = 0.7; c.faults.px4flow.reboot_s = 0.4; });
  EXPECT_EQ(rebooted.log.size(), healthy.log.size() - 4);  // reads at 0.7–1.0 s NACKed
  auto after = std::find_if(rebooted.log.begin(), rebooted.log.end(), [](const auto& r) { return r.t_us > 1'100'000; });
  ASSERT_NE(after, rebooted.log.end());
  EXPECT_LT(after->sonar_timestamp_us, 1'000'000u);  // time since the new power-up

  const RunResult dropped = runWith([](ScenarioConfig& c) { c.faults.camera.drop_probability = 0.3; });
  EXPECT_LT(dropped.log[10].frame_count_since_last_readout, healthy.log[10].frame_count_since_last_readout);

  const RunResult flashed = runWith([](ScenarioConfig& c) { c.faults.camera.flash_rate_hz = 3; c.faults.camera.flash_s = 0.1; });
  const RunResult fogged = runWith([](ScenarioConfig& c) { c.faults.camera.fog_start_s = 0.2; c.faults.camera.fog_per_s = 1; });
  EXPECT_LT(flashed.flow.valid_frame_fraction, healthy.flow.valid_frame_fraction);
  EXPECT_LT(fogged.flow.mean_quality, 0.5 * healthy.flow.mean_quality);
}

TEST(FaultRuns, LateReadsWrapTheFlowIntegralPastInt16) {
  // A logger stalled for 8 s: at 0.5 m/s over 1 m the flow integral grows 0.5 rad/s and the
  // int16 field (rad × 10⁴) ends at 3.2767 rad, so the late read's value has wrapped.
  const RunResult r = runWith([](ScenarioConfig& c) {
    c.trajectory.distance_m = 5.0;
    c.faults.i2c.late_read_probability = 1.0;
    c.faults.i2c.late_read_s = 7.9;
  });
  ASSERT_GE(r.log.size(), 1u);
  const estimator::Readout& first = r.log.front();
  EXPECT_GE(first.integration_timespan_us, 7'900'000u);
  const double true_rad = 0.5 * first.integration_timespan_us * 1e-6;  // ~4 rad: past 3.2767
  EXPECT_GT(true_rad, 3.2767);
  EXPECT_LT(first.pixel_flow_y_integral_rad, 0.0);  // 4 rad read as 4 − 6.5536
  EXPECT_NEAR(first.pixel_flow_y_integral_rad + 6.5536, true_rad, 0.5);
}

TEST(FaultRuns, SameFaultsAndSeedGiveTheSameLog) {
  auto apply = [](ScenarioConfig& c) {
    c.faults.lidar.dropout_rate_hz = 2;
    c.faults.i2c.read_jitter_s = 0.01;
    c.faults.camera.flash_rate_hz = 3;
  };
  const RunResult a = runWith(apply), b = runWith(apply);
  std::ostringstream la, lb;
  estimator::writeLog(la, a.log);
  estimator::writeLog(lb, b.log);
  EXPECT_EQ(la.str(), lb.str());
}

}  // namespace
}  // namespace tunnelsim::sim
