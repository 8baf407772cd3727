// The SIMD kernel against the scalar one (the oracle): identical flow, quality and per-tile
// detail on every kind of frame pair the emulator meets.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sim/config/scenario_yaml.hpp"
#include "sim/module/px4flow.hpp"
#include "sim/run/scenario.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

constexpr int N = Px4FlowGeometry::kFrameSize;

/// Counts pairs and compares the two kernels on each.
class KernelComparison : public ::testing::Test {
 protected:
  void SetUp() override {
    if (px4flowResolveKernel(Px4FlowKernel::Avx2, {}) != Px4FlowKernel::Avx2) {
      GTEST_SKIP() << "this CPU has no AVX2: only the scalar kernel runs here";
    }
  }
  void compare(const cv::Mat& a, const cv::Mat& b, const Px4FlowOptions& o = {}) {
    ASSERT_TRUE(a.isContinuous() && b.isContinuous());
    Px4FlowDetail ds, dv;
    const GyroRates gyro{0.3f, -0.2f, 0.1f};
    const FlowOutput s = px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), gyro, 2500, o, &ds, Px4FlowKernel::Scalar);
    const FlowOutput v = px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), gyro, 2500, o, &dv, Px4FlowKernel::Avx2);
    ++pairs_;
    valid_ += s.quality > 0;
    EXPECT_EQ(s.quality, v.quality) << "pair " << pairs_;
    EXPECT_EQ(s.flow_x_px, v.flow_x_px) << "pair " << pairs_;
    EXPECT_EQ(s.flow_y_px, v.flow_y_px) << "pair " << pairs_;
    for (int t = 0; t < 25; ++t) {
      EXPECT_EQ(ds.tiles[t].sad, dv.tiles[t].sad) << "pair " << pairs_ << " tile " << t;
      EXPECT_EQ(ds.tiles[t].dx, dv.tiles[t].dx) << "pair " << pairs_ << " tile " << t;
      EXPECT_EQ(ds.tiles[t].dy, dv.tiles[t].dy) << "pair " << pairs_ << " tile " << t;
      EXPECT_EQ(ds.tiles[t].subpixel_dir, dv.tiles[t].subpixel_dir) << "pair " << pairs_ << " tile " << t;
    }
  }
  int pairs_ = 0, valid_ = 0;
};

/// A texture at twice the frame resolution, binned 2×2, and the same moved by (hx, hy) half
/// pixels; `contrast` scales it about mid-grey.
std::pair<cv::Mat, cv::Mat> halfPixelPair(int hx, int hy, uint64_t seed, double contrast) {
  cv::Mat fine = test::randomTexture(2 * N + 40, 2 * N + 40, seed);
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), 1.0);
  fine.convertTo(fine, CV_8U, contrast, 128 * (1 - contrast));
  cv::Mat a, b;
  cv::resize(fine(cv::Rect(20, 20, 2 * N, 2 * N)), a, cv::Size(N, N), 0, 0, cv::INTER_AREA);
  cv::resize(fine(cv::Rect(20 - hx, 20 - hy, 2 * N, 2 * N)), b, cv::Size(N, N), 0, 0, cv::INTER_AREA);
  return {a, b};
}

TEST_F(KernelComparison, EveryHalfPixelShiftFromMinusNineToNine) {
  for (int hx = -18; hx <= 18; ++hx) {
    for (int hy = -18; hy <= 18; ++hy) {
      for (double contrast : {1.0, 0.3, 0.08}) {
        auto [a, b] = halfPixelPair(hx, hy, 1000 + 37 * hx + hy, contrast);
        compare(a, b);
      }
    }
  }
  EXPECT_GT(valid_, pairs_ / 2);  // most pairs give flow: the comparison covers the accepting paths
}

TEST_F(KernelComparison, UnrelatedAndLowContrastPairsAndOtherSearchSizes) {
  cv::RNG rng(5);
  for (int k = 0; k < 5000; ++k) {
    cv::Mat a = test::randomTexture(N, N, 2 * k + 1), b = test::randomTexture(N, N, 2 * k + 2);
    const int levels = 1 + k % 9;  // a few grey levels: ties between SADs everywhere
    a = a / (256 / levels) * 3;
    b = b / (256 / levels) * 3;
    if (k % 2) b = a.clone();  // identical frames: zero SADs, every tile tied at dx = dy = 0
    if (k % 4 == 3) cv::flip(a, b, 1);
    Px4FlowOptions o;
    o.search_size = 1 + k % 8;
    o.feature_threshold = k % 3 == 0 ? 0 : 40;
    o.value_threshold = k % 5 == 0 ? 100000 : 5000;
    o.gyro_compensation = k % 7 == 0;
    compare(a, b, o);
  }
  EXPECT_EQ(pairs_, 5000);
}

TEST_F(KernelComparison, RenderedFramesOfEveryLightingPresetAndSurface) {
  for (Facing facing : {Facing::Floor, Facing::LeftWall, Facing::Ceiling}) {
    for (LightingPreset lighting : {LightingPreset::NoLeds, LightingPreset::Leds, LightingPreset::StructuredLight,
                                    LightingPreset::LedsAndStructuredLight}) {
      ScenarioConfig c = loadScenario(test::sourcePath("configs/passenger_tunnel.yaml"));
      c.trajectory.facing = facing;
      c.trajectory.distance_m = 2.0;
      c.module.lighting = lighting;
      Scenario scenario(c);
      const double dt = 1.0 / c.module.camera.frame_rate_hz;
      cv::Mat previous = scenario.view(0.5, 40).frame;  // exposure settled
      for (int f = 1; f <= 60; ++f) {
        const cv::Mat frame = scenario.view(0.5 + f * dt).frame;
        compare(previous, frame);
        previous = frame;
      }
    }
  }
  EXPECT_EQ(pairs_, 12 * 60);
}

}  // namespace
}  // namespace tunnelsim::sim
