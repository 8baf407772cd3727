#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "sim/module/lens.hpp"
#include "sim/run/run_output.hpp"
#include "sim/run/scenario.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

/// The blur circle from the two image distances, as a ray diagram draws it: the lens images
/// depth d at v(d) = f·d / (d − f); the sensor sits at v(s); a cone through the aperture A
/// converging at v(d) is A·|v(d) − v(s)| / v(d) wide there.
double blurByRayDiagram(double f, double n, double s, double d) {
  const double v_d = f * d / (d - f), v_s = f * s / (s - f);
  return (f / n) * std::fabs(v_d - v_s) / v_d;
}

TEST(Lens, BlurCircleIsTheThinLenssAtEveryDepth) {
  for (const ThinLens lens : {ThinLens{16e-3, 1.4, 1.4}, ThinLens{6e-3, 2.0, 0.8}, ThinLens{3.6e-3, 2.8, 3.0}}) {
    EXPECT_EQ(lens.blurDiameter_m(lens.focus_m), 0.0);
    for (double d : {0.3, 0.9, 1.4, 2.5, 10.0, 400.0}) {
      EXPECT_NEAR(lens.blurDiameter_m(d), blurByRayDiagram(lens.focal_length_m, lens.f_number, lens.focus_m, d), 1e-12)
          << lens.focal_length_m << " at " << d;
    }
  }
  // The PX4Flow's 16 mm f/1.4 focused at 1.4 m, a floor at 1.0 m: 52.9 µm, 8.8 native pixels.
  EXPECT_NEAR(ThinLens({16e-3, 1.4, 1.4}).blurDiameter_m(1.0), 52.85e-6, 0.01e-6);
  EXPECT_EQ(ThinLens({16e-3, 1.4, 0.0}).blurDiameter_m(1.0), 0.0);  // no focus set: a pinhole
}

TEST(Lens, DepthOfFieldEndsWhereTheBlurReachesItsLimit) {
  const ThinLens lens{6e-3, 2.0, 0.5};
  const double c = 24e-6;  // one binned pixel (4 × 6 µm)
  EXPECT_NEAR(lens.blurDiameter_m(lens.nearLimit_m(c)), c, 1e-12);
  EXPECT_NEAR(lens.blurDiameter_m(lens.farLimit_m(c)), c, 1e-12);
  EXPECT_LT(lens.nearLimit_m(c), 0.5);
  EXPECT_GT(lens.farLimit_m(c), 0.5);
  // Focused beyond the hyperfocal distance f²/(N·c) + f (0.756 m), the far limit is infinity.
  const ThinLens far{6e-3, 2.0, 0.8};
  EXPECT_TRUE(std::isinf(far.farLimit_m(c)));
  EXPECT_LT(far.blurDiameter_m(1e9), c);  // A·f / (s − f) = 22.7 µm
}

TEST(Lens, FieldOfViewFollowsFromTheWindowAndTheFocalLength) {
  const double window = 256 * 6e-6;
  EXPECT_NEAR(fieldOfView_deg(window, 16e-3), 5.50, 0.01);
  EXPECT_NEAR(fieldOfView_deg(window, 6e-3), 14.59, 0.01);
  EXPECT_NEAR(fieldOfView_deg(window, 3.6e-3), 24.1, 0.1);
}

TEST(Lens, DiscKernelsAreNormalisedDiscsWithTheDiscsSpread) {
  EXPECT_EQ(discKernel(0).total(), 1u);
  for (int k = 1; k < 14; ++k) {  // up to 45 samples: the wide discs too
    const double d = discDiameter_px(k);
    const cv::Mat disc = discKernel(d);
    EXPECT_NEAR(cv::sum(disc)[0], 1.0, 1e-6);
    cv::Mat flipped, turned;
    cv::flip(disc, flipped, -1);
    cv::transpose(disc, turned);
    EXPECT_EQ(cv::norm(disc, flipped, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(disc, turned, cv::NORM_INF), 0.0);
    double m2 = 0;
    const int half = disc.rows / 2;
    for (int y = 0; y < disc.rows; ++y)
      for (int x = 0; x < disc.cols; ++x) m2 += disc.at<float>(y, x) * double((x - half) * (x - half));
    EXPECT_NEAR(m2, d * d / 16, 0.01 * d * d / 16) << d;  // a disc's r²/4 along each axis
  }
}

render::Intrinsics window64() { return render::Intrinsics::centred(64, 666.67); }

CameraOptions focusedAt(double focus_m) {
  CameraOptions c;
  c.focus_m = focus_m;
  return c;
}

TEST(Lens, InFocusTheViewIsUntouchedAndOutOfFocusItIsTheDisc) {
  const cv::Mat texture = test::randomTexture(64, 64, 4);
  cv::Mat radiance;
  texture.convertTo(radiance, CV_32F);
  const double pitch = 24e-6;
  LensOptics lens(focusedAt(1.0), window64(), 1);
  cv::Mat same = radiance.clone();
  lens.apply(same, cv::Mat(64, 64, CV_32F, cv::Scalar(1.0)));
  EXPECT_EQ(cv::norm(same, radiance, cv::NORM_INF), 0.0);
  // A depth whose blur is exactly 4 samples across is the 4-sample disc, nothing else.
  const ThinLens thin = ThinLens::of(focusedAt(1.0));
  double lo = 1.0, hi = 50.0;  // bisect for the depth beyond focus with a 4-sample blur
  for (int i = 0; i < 200; ++i) (thin.blurDiameter_m(0.5 * (lo + hi)) / pitch < 4 ? lo : hi) = 0.5 * (lo + hi);
  cv::Mat blurred = radiance.clone(), expected;
  lens.apply(blurred, cv::Mat(64, 64, CV_32F, cv::Scalar(hi)));
  cv::filter2D(radiance, expected, CV_32F, discKernel(4.0), cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  EXPECT_LT(cv::norm(blurred, expected, cv::NORM_INF), 1e-3);
}

TEST(Lens, APointsBlurHasItsDiscsSpreadAtEveryDiameter) {
  // Diameters between the ladder's rungs too: a point's image spreads as its disc, (d/4)².
  const double pitch = 24e-6;
  LensOptics lens(focusedAt(1.0), window64(), 1);
  const ThinLens thin = ThinLens::of(focusedAt(1.0));
  for (double d : {0.5, 1.7, 3.1, 5.9, 9.0}) {
    cv::Mat point(64, 64, CV_32F, cv::Scalar(0.0));
    point.at<float>(32, 32) = 1;
    lens.apply(point, cv::Mat(64, 64, CV_32F, cv::Scalar(thin.nearLimit_m(d * pitch))));
    double m2 = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) m2 += point.at<float>(y, x) * double((x - 32) * (x - 32));
    EXPECT_NEAR(cv::sum(point)[0], 1.0, 1e-5) << d;
    EXPECT_NEAR(m2, d * d / 16, 0.01 * d * d / 16) << d;
  }
}

TEST(Lens, ACircleWiderThanTheViewSpreadsItToNearlyItsMean) {
  // Focused just beyond the focal length, a floor 1 m away draws a circle thousands of samples
  // across; it is drawn as one twice the view's width.
  CameraOptions c;
  c.focus_m = 0.0161;
  LensOptics lens(c, window64(), 1);
  const cv::Mat texture = test::randomTexture(64, 64, 8);
  cv::Mat radiance;
  texture.convertTo(radiance, CV_32F);
  cv::Scalar mean, sharp_sd, blur_sd;
  cv::meanStdDev(radiance, mean, sharp_sd);
  lens.apply(radiance, cv::Mat(64, 64, CV_32F, cv::Scalar(1.0)));
  cv::meanStdDev(radiance, mean, blur_sd);
  EXPECT_GT(ThinLens::of(c).blurDiameter_m(1.0) / 24e-6, 1000);
  EXPECT_LT(blur_sd[0], 0.05 * sharp_sd[0]);
}

TEST(Lens, TheTexturesContrastFallsSteadilyAsTheDepthLeavesFocus) {
  const cv::Mat texture = test::randomTexture(64, 64, 4);
  cv::Mat radiance;
  texture.convertTo(radiance, CV_32F);
  LensOptics lens(focusedAt(1.0), window64(), 1);
  double last = 1e9;
  for (double depth : {1.0, 1.05, 1.1, 1.2, 1.4, 1.8, 2.5}) {
    cv::Mat seen = radiance.clone();
    lens.apply(seen, cv::Mat(64, 64, CV_32F, cv::Scalar(depth)));
    cv::Scalar mean, sd;
    cv::meanStdDev(seen, mean, sd);
    EXPECT_LT(sd[0], last) << depth;
    EXPECT_NEAR(mean[0], cv::mean(radiance)[0], 1.0);  // blur moves light, it makes none
    last = sd[0];
  }
}

TEST(Lens, EachSampleTakesItsOwnDepthsBlur) {
  // The top half at focus, the bottom half 2 m off: rows far from the seam keep or lose their
  // texture.
  const cv::Mat texture = test::randomTexture(64, 64, 5);
  cv::Mat radiance, depth(64, 64, CV_32F, cv::Scalar(1.0));
  texture.convertTo(radiance, CV_32F);
  depth.rowRange(32, 64).setTo(3.0);
  LensOptics lens(focusedAt(1.0), window64(), 1);
  cv::Mat seen = radiance.clone();
  lens.apply(seen, depth);
  EXPECT_EQ(cv::norm(seen.rowRange(0, 20), radiance.rowRange(0, 20), cv::NORM_INF), 0.0);
  cv::Scalar m, sharp_sd, blur_sd;
  cv::meanStdDev(radiance.rowRange(44, 64), m, sharp_sd);
  cv::meanStdDev(seen.rowRange(44, 64), m, blur_sd);
  EXPECT_LT(blur_sd[0], 0.5 * sharp_sd[0]);
}

TEST(Lens, FourSamplesABinnedPixelBinToWhatOneSampleDrawsOnceTheCircleIsAPixelWide) {
  // The same texture drawn at 4 samples a binned pixel and at 1, blurred by circles 2.5 binned
  // pixels across, then binned: the same image (at 4 samples it is drawn in the binned image).
  const cv::Mat texture = test::randomTexture(256, 256, 6);
  cv::Mat fine, coarse;
  texture.convertTo(fine, CV_32F);
  cv::resize(fine, coarse, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  const double depth = ThinLens::of(focusedAt(1.0)).nearLimit_m(2.5 * 24e-6);
  LensOptics at4(focusedAt(1.0), render::Intrinsics::centred(256, 4 * 666.67), 4);
  LensOptics at1(focusedAt(1.0), window64(), 1);
  cv::Mat binned;
  at4.apply(fine, cv::Mat(256, 256, CV_32F, cv::Scalar(depth)));
  at1.apply(coarse, cv::Mat(64, 64, CV_32F, cv::Scalar(depth)));
  cv::resize(fine, binned, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  EXPECT_LT(cv::norm(binned, coarse, cv::NORM_INF), 1e-3);
}

TEST(Lens, NaturalVignettingIsCosToTheFourth) {
  CameraOptions c;
  c.focal_length_mm = 3.6;
  c.natural_vignetting = true;
  const render::Intrinsics in = render::Intrinsics::centred(64, 3.6e-3 / 24e-6);
  LensOptics lens(c, in, 1);
  cv::Mat flat(64, 64, CV_32F, cv::Scalar(1.0));
  lens.apply(flat, cv::Mat(64, 64, CV_32F, cv::Scalar(1.0)));
  const double corner = std::hypot(31.5, 31.5) / in.fx;
  EXPECT_NEAR(flat.at<float>(0, 0), std::pow(1 / (1 + corner * corner), 2), 1e-6);  // 16 % down
  EXPECT_NEAR(flat.at<float>(32, 32), 1.0, 1e-4);
}

TEST(Lens, ATexturedFloorLosesQualityAsItLeavesTheDepthOfField) {
  // configs/floor_leds.yaml (16 mm f/1.4, the floor 1 m below) over 0.5 m, focused on the floor
  // and then ever nearer: blur circles of 0, 5.2, 11.9 and 24.4 binned pixels across. The firmware's
  // feature test asks little of a tile (24 differences summing to 40), so quality holds through
  // a few pixels of blur and then goes.
  ScenarioConfig c = test::floorLeds(0.5);
  ASSERT_EQ(c.trajectory.standoff_m, 1.0);
  std::vector<double> quality;
  for (double focus : {1.0, 0.6, 0.4, 0.25}) {
    c.module.camera.focus_m = focus;
    quality.push_back(Scenario(c).run().flow.mean_quality);
  }
  EXPECT_GT(quality[0], 250);
  for (size_t i = 1; i < quality.size(); ++i) EXPECT_LT(quality[i], quality[i - 1]) << "step " << i;
  EXPECT_LT(quality.back(), 50);
}

TEST(Lens, ARunsResultSaysWhatItSees) {
  ScenarioConfig c;  // 16 mm behind the 256-pixel window of 6 µm pixels
  nlohmann::json j = resultJson(c, RunResult{});
  EXPECT_NEAR(j["camera"]["field_of_view_deg"].get<double>(), 5.50, 0.01);
  EXPECT_FALSE(j["camera"].contains("depth_of_field_m"));  // a pinhole: every depth in focus
  c.module.camera.focus_m = 1.35;
  j = resultJson(c, RunResult{});
  EXPECT_NEAR(j["camera"]["depth_of_field_m"][0].get<double>(), 1.15, 0.005);  // one binned pixel of blur
  EXPECT_NEAR(j["camera"]["depth_of_field_m"][1].get<double>(), 1.64, 0.005);
  c.module.camera.focal_length_mm = 6;
  j = resultJson(c, RunResult{});
  EXPECT_TRUE(j["camera"]["depth_of_field_m"][1].is_null());  // beyond the hyperfocal distance: to infinity
}

}  // namespace
}  // namespace tunnelsim::sim
