#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>
#include <vector>

#include "sim/module/px4flow.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

constexpr int N = Px4FlowGeometry::kFrameSize;

/// Content of `image` moved by (dx, dy) whole pixels; uncovered pixels are filled from a
/// larger random canvas so every pixel stays textured.
std::pair<cv::Mat, cv::Mat> shiftedPair(int dx, int dy, uint64_t seed = 7) {
  const cv::Mat canvas = test::randomTexture(N + 40, N + 40, seed);
  const cv::Mat a = canvas(cv::Rect(20, 20, N, N)).clone();
  const cv::Mat b = canvas(cv::Rect(20 - dx, 20 - dy, N, N)).clone();
  return {a, b};
}

FlowOutput flow(const cv::Mat& a, const cv::Mat& b, Px4FlowOptions o = {}, Px4FlowDetail* d = nullptr,
                GyroRates g = {}) {
  return px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), g, 2500, o, d);
}

TEST(Px4Flow, TileGridIsTheFirmwares) {
  auto [a, b] = shiftedPair(1, 0);
  Px4FlowDetail d;
  flow(a, b, {}, &d);
  std::set<int> xs, ys;
  for (const Px4FlowTile& t : d.tiles) xs.insert(t.x), ys.insert(t.y);
  EXPECT_EQ(xs, (std::set<int>{9, 17, 25, 33, 41}));
  EXPECT_EQ(ys, (std::set<int>{9, 17, 25, 33, 41}));
}

TEST(Px4Flow, IntegerShiftsOfATextureAreExactWithQuality255) {
  for (int dx = -8; dx <= 8; dx += 4) {
    for (int dy : {-8, -3, 0, 2, 8}) {
      auto [a, b] = shiftedPair(dx, dy);
      const FlowOutput out = flow(a, b);
      EXPECT_EQ(out.flow_x_px, float(dx)) << dx << "," << dy;
      EXPECT_EQ(out.flow_y_px, float(dy)) << dx << "," << dy;
      EXPECT_EQ(out.quality, 255);
    }
  }
}

/// A smooth texture at `factor` times the frame resolution, binned factor × factor at x offsets
/// 0 and `offset`: frame b is the view moved right by offset / factor of a frame pixel, so its
/// content moves left by that much.
std::pair<cv::Mat, cv::Mat> subpixelPair(int factor, int offset, uint64_t seed, double blur_sigma) {
  cv::Mat fine = test::randomTexture(factor * N + 2 * factor, factor * N + 2 * factor, seed);
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), blur_sigma);
  cv::Mat a, b;
  cv::resize(fine(cv::Rect(0, 0, factor * N, factor * N)), a, cv::Size(N, N), 0, 0, cv::INTER_AREA);
  cv::resize(fine(cv::Rect(offset, 0, factor * N, factor * N)), b, cv::Size(N, N), 0, 0, cv::INTER_AREA);
  return {a, b};
}

TEST(Px4Flow, HalfPixelShiftIsFoundByTheRefinement) {
  auto [a, b] = subpixelPair(2, 1, 11, 0.8);
  const FlowOutput out = flow(a, b);
  EXPECT_EQ(out.quality, 255);
  EXPECT_NEAR(out.flow_x_px, -0.5f, 0.05f);
  EXPECT_NEAR(out.flow_y_px, 0.0f, 0.05f);
}

TEST(Px4Flow, ShiftBetweenHalfStepsSnapsToTheNearestHalfPixel) {
  // The firmware's resolution per tile is half a pixel; when all tiles see the same motion
  // the mean cannot do better. A true shift of 0.8 px reads as (nearly) 1.0 px.
  auto [a, b] = subpixelPair(5, 4, 5, 1.5);
  Px4FlowDetail d;
  const FlowOutput out = flow(a, b, {}, &d);
  EXPECT_EQ(out.quality, 255);
  int at_one = 0;
  for (const Px4FlowTile& t : d.tiles) {
    const float x = t.dx + (t.subpixel_dir == 0 || t.subpixel_dir == 1 || t.subpixel_dir == 7 ? 0.5f
                            : t.subpixel_dir >= 3 && t.subpixel_dir <= 5                     ? -0.5f
                                                                                             : 0.0f);
    EXPECT_TRUE(x == -1.0f || x == -0.5f) << x;
    at_one += x == -1.0f;
  }
  EXPECT_GE(at_one, 20);
  EXPECT_LT(out.flow_x_px, -0.95f);  // 0.8 px of true motion, read as 0.95 px or more
}

TEST(Px4Flow, FlatImageGivesQualityZeroAndNoFlow) {
  const cv::Mat flat(N, N, CV_8U, cv::Scalar(120));
  const FlowOutput out = flow(flat, flat);
  EXPECT_EQ(out.quality, 0);
  EXPECT_EQ(out.flow_x_px, 0.0f);
  EXPECT_EQ(out.flow_y_px, 0.0f);
}

TEST(Px4Flow, FeatureDiffIs24NeighbourDifferencesOfTheCentre4x4) {
  cv::Mat img(N, N, CV_8U, cv::Scalar(100));
  // A corner pixel of the centre 4×4 (tile origin + 2) enters one vertical and one horizontal
  // difference; an edge pixel enters one vertical and two horizontal differences.
  img.at<uint8_t>(9 + 2, 9 + 2) = 120;
  EXPECT_EQ(px4flowComputeDiff(img.ptr<uint8_t>(), 9, 9, N), 40u);
  img.at<uint8_t>(9 + 2, 9 + 2) = 100;
  img.at<uint8_t>(9 + 2, 9 + 3) = 113;
  EXPECT_EQ(px4flowComputeDiff(img.ptr<uint8_t>(), 9, 9, N), 39u);
  // Pixels outside the centre 4×4 do not count.
  img.at<uint8_t>(9, 9) = 0;
  img.at<uint8_t>(9 + 6, 9 + 6) = 255;
  EXPECT_EQ(px4flowComputeDiff(img.ptr<uint8_t>(), 9, 9, N), 39u);
}

/// A textured pair shifted by one pixel where only `textured` tiles have features: the other
/// tiles' centre 4×4 are flattened (in both frames, consistently with the shift).
std::pair<cv::Mat, cv::Mat> pairWithFeaturedTiles(int textured, int flat_value_delta = 0) {
  cv::Mat canvas = test::randomTexture(N + 2, N + 2, 3);
  int index = 0;
  for (int y = 9; y <= 41; y += 8) {
    for (int x = 9; x <= 41; x += 8, ++index) {
      if (index < textured) continue;
      // Tile (x, y) of frame a is canvas (x+1, y+1); flatten its centre 4×4.
      canvas(cv::Rect(x + 1 + 2, y + 1 + 2, 4, 4)).setTo(cv::Scalar(90 + flat_value_delta));
    }
  }
  return {canvas(cv::Rect(1, 1, N, N)).clone(), canvas(cv::Rect(0, 1, N, N)).clone()};
}

TEST(Px4Flow, QualityTakesOnlyTheFirmwaresSteps) {
  std::set<int> seen;
  for (int m = 0; m <= 25; ++m) {
    auto [a, b] = pairWithFeaturedTiles(m);
    Px4FlowDetail d;
    const FlowOutput out = flow(a, b, {}, &d);
    ASSERT_EQ(d.meancount, m);
    EXPECT_EQ(out.quality, m > 10 ? m * 255 / 25 : 0) << m;
    EXPECT_EQ(out.flow_x_px, m > 10 ? 1.0f : 0.0f) << m;
    seen.insert(out.quality);
  }
  EXPECT_EQ(seen, (std::set<int>{0, 112, 122, 132, 142, 153, 163, 173, 183, 193, 204, 214, 224, 234,
                                 244, 255}));
}

TEST(Px4Flow, TileJustBelowTheFeatureThresholdIsSkipped) {
  auto [a, b] = pairWithFeaturedTiles(24);  // tile 24 (x=41, y=41) has a flat centre
  // Give that tile's centre a diff of exactly 40 (then 39): one corner pixel +20 / one edge +13.
  auto withDiff = [&](int row, int col, int delta) {
    cv::Mat a2 = a.clone(), b2 = b.clone();
    a2.at<uint8_t>(41 + row, 41 + col) += delta;
    b2.at<uint8_t>(41 + row, 41 + col + 1) += delta;  // frame b is a moved right by one
    return std::make_pair(a2, b2);
  };
  {
    auto [a2, b2] = withDiff(2, 2, 20);
    Px4FlowDetail d;
    flow(a2, b2, {}, &d);
    EXPECT_EQ(d.tiles[24].diff, 40u);
    EXPECT_TRUE(d.tiles[24].featured);
    EXPECT_EQ(d.meancount, 25);
  }
  {
    auto [a2, b2] = withDiff(2, 3, 13);
    Px4FlowDetail d;
    flow(a2, b2, {}, &d);
    EXPECT_EQ(d.tiles[24].diff, 39u);
    EXPECT_FALSE(d.tiles[24].featured);
    EXPECT_EQ(d.meancount, 24);
  }
}

TEST(Px4Flow, ValueThresholdIsStrict) {
  // Frame b is a moved by one pixel and 10 DN brighter: the true shift's SAD is 64 × 10.
  auto [a, b] = shiftedPair(1, 0);
  cv::Mat dim = a / 2 + 60, bright = b / 2 + 70;
  Px4FlowOptions o;
  o.value_threshold = 640;
  Px4FlowDetail d;
  EXPECT_EQ(flow(dim, bright, o, &d).quality, 0);
  EXPECT_EQ(d.tiles[12].sad, 640u);
  EXPECT_FALSE(d.tiles[12].accepted);
  o.value_threshold = 641;
  const FlowOutput out = flow(dim, bright, o, &d);
  EXPECT_EQ(out.quality, 255);
  EXPECT_EQ(out.flow_x_px, 1.0f);
}

TEST(Px4Flow, UnrelatedFullContrastFramesStillPassTheDefaultThreshold) {
  // The best of 289 SADs between unrelated full-range textures is ~4000, under the default
  // 5000: the firmware reports confident nonsense. Quality counts matched tiles; it is not a
  // measure of whether the match is true.
  const cv::Mat a = test::randomTexture(N, N, 1), b = test::randomTexture(N, N, 2);
  Px4FlowDetail d;
  EXPECT_GT(flow(a, b, {}, &d).quality, 0);
  for (const Px4FlowTile& t : d.tiles) EXPECT_LT(t.sad, 5000u);
  Px4FlowOptions strict;
  strict.value_threshold = 3000;
  EXPECT_EQ(flow(a, b, strict).quality, 0);
}

TEST(Px4Flow, TiesGoToTheFirstShiftInScanOrder) {
  // Vertical stripes of period 4: every shift (dx ∈ 4ℤ, any dy) matches perfectly. The
  // firmware keeps the first strict minimum, scanning dy then dx from −8: (−8, −8).
  cv::Mat stripes(N, N, CV_8U);
  for (int x = 0; x < N; ++x) stripes.col(x).setTo(cv::Scalar((x % 4) * 60));
  const FlowOutput out = flow(stripes, stripes);
  EXPECT_EQ(out.quality, 255);
  EXPECT_EQ(out.flow_x_px, -8.0f);
  EXPECT_EQ(out.flow_y_px, -8.0f);
}

TEST(Px4Flow, GyroCompensationAddsRotationAboveThresholdAndClamps) {
  auto [a, b] = shiftedPair(2, 1);
  Px4FlowOptions o;
  o.gyro_compensation = true;
  const float f = px4flowFocalLengthPx(16.0f);
  // 1 rad/s about y over 2.5 ms is 1.667 px of x flow; x rate 0.005 is below the 0.01 threshold.
  FlowOutput out = flow(a, b, o, nullptr, {0.005f, 1.0f, 0.0f});
  EXPECT_FLOAT_EQ(out.flow_x_px, 2.0f + 1.0f * 0.0025f * f);
  EXPECT_EQ(out.flow_y_px, 1.0f);
  out = flow(a, b, o, nullptr, {-20.0f, 20.0f, 0.0f});
  EXPECT_EQ(out.flow_x_px, 8.5f);
  EXPECT_EQ(out.flow_y_px, 8.5f);
  out = flow(a, b, {}, nullptr, {-20.0f, 20.0f, 0.0f});  // off by default
  EXPECT_EQ(out.flow_x_px, 2.0f);
}

// The pinned values below are the Cortex-M4F build of the firmware's flow.c (its own flags),
// run under QEMU: see docs/px4flow_emulation.md.

TEST(Px4Flow, FocalLengthInPixelsIsTheBuildsFloat) {
  // `focal_length_mm / (4 · 6 µm) · 1000` folded to mm · (1000/24): 1 ulp off the value rounded
  // once at 2.8, 3.6 and 25 mm (116.666664, 149.999985, 1041.66663 the other way).
  EXPECT_EQ(px4flowFocalLengthPx(2.8f), test::floatFromBits(0x42e95556));  // 116.666672
  EXPECT_EQ(px4flowFocalLengthPx(3.6f), 150.0f);
  EXPECT_EQ(px4flowFocalLengthPx(16.0f), test::floatFromBits(0x4426aaab));  // 666.666687
  EXPECT_EQ(px4flowFocalLengthPx(25.0f), test::floatFromBits(0x44823556));  // 1041.66675
}

TEST(Px4Flow, GyroCompensationIsTheBoardsArithmeticAtSeveralLenses) {
  // A smooth pattern moved by (−1, −2) px, so every tile matches, with rates over both
  // thresholds. The source's order (rate · dt/1e6 · f_px, then the add) is 1 ulp off in these.
  std::vector<uint8_t> a(N * N), b(N * N);
  auto pattern = [](int x, int y) { return uint8_t((x * x * 7 + y * 13 + x * y * 3) % 251); };
  for (int y = 0; y < N; ++y) {
    for (int x = 0; x < N; ++x) a[y * N + x] = pattern(x, y), b[y * N + x] = pattern(x + 1, y + 2);
  }
  struct Case {
    uint32_t rate_x, rate_y, dt_us;
    float lens_mm;
    uint32_t flow_x, flow_y;
  };
  for (const Case& c : {Case{0xbfd425cb, 0xbf86c0c6, 7410, 3.6f, 0xc00ae395, 0xbe21955e},
                        Case{0xbe8e12e5, 0x3eb1c373, 6902, 6.0f, 0xbecd44e5, 0xbfc2b681},
                        Case{0xbf5cfa5f, 0x3f181cc2, 6569, 8.0f, 0x3e9a268e, 0xbde10df2},
                        Case{0xbfff3cb1, 0x3ff26963, 2500, 8.0f, 0x3f1404f9, 0xbead35b4}}) {
    Px4FlowOptions o;
    o.gyro_compensation = true;
    o.focal_length_mm = c.lens_mm;
    const FlowOutput out = px4flowComputeFlow(a.data(), b.data(), {test::floatFromBits(c.rate_x), test::floatFromBits(c.rate_y), 0.0f},
                                              c.dt_us, o);
    EXPECT_EQ(out.quality, 255);
    EXPECT_EQ(out.flow_x_px, test::floatFromBits(c.flow_x)) << c.lens_mm << " mm, " << c.dt_us << " us";
    EXPECT_EQ(out.flow_y_px, test::floatFromBits(c.flow_y)) << c.lens_mm << " mm, " << c.dt_us << " us";
  }
}

TEST(Px4Flow, FirstFrameOnlyPrimes) {
  Px4Flow method({});
  auto [a, b] = shiftedPair(3, 0);
  EXPECT_EQ(method.process(a, {}, 2500).quality, 0);
  const FlowOutput out = method.process(b, {}, 2500);
  EXPECT_EQ(out.quality, 255);
  EXPECT_EQ(out.flow_x_px, 3.0f);
}

/// A faint, smooth texture moved right by 3 px (std ≈ 3 DN, smooth enough that no tile's centre
/// passes the feature check), with a static dot of `dot_dn` on both frames in every tile, at
/// `col` from the tile's corner and a row that varies from tile to tile: a laser's dots stay with
/// the module while the surface moves.
std::pair<cv::Mat, cv::Mat> faintTextureUnderStaticDots(int dot_dn, int col) {
  cv::Mat fine = test::randomTexture(N + 40, N + 40, 5), smooth;
  cv::GaussianBlur(fine, smooth, cv::Size(0, 0), 2.0);
  cv::Mat canvas;
  smooth.convertTo(canvas, CV_8U, 0.28, 64);  // ~100 ± 3 DN
  cv::Mat a = canvas(cv::Rect(20, 20, N, N)).clone(), b = canvas(cv::Rect(17, 20, N, N)).clone();
  for (int i = 0; i < 25; ++i) {
    const int x = 9 + 8 * (i % 5) + col, y = 9 + 8 * (i / 5) + 2 + (i * 3) % 4;
    for (cv::Mat* m : {&a, &b}) m->at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(m->at<uint8_t>(y, x) + dot_dn);
  }
  return {a, b};
}

// What a laser's dots do to the firmware (docs/calibration.md, "The dot grid against the feature
// windows"): the feature check reads only each tile's centre 4×4, the match all of its 8×8.
TEST(Px4Flow, AFaintDotInTheCentreWindowLetsTheSurfacesTextureBeTracked) {
  {
    auto [a, b] = faintTextureUnderStaticDots(0, 3);
    Px4FlowDetail d;
    EXPECT_EQ(flow(a, b, {}, &d).quality, 0);
    for (const Px4FlowTile& t : d.tiles) EXPECT_LT(t.diff, 40u);
  }
  // +30 DN passes the check (4 neighbour differences of 30), and its mismatch at the true
  // shift (2 × 30) costs less than the texture's at zero: every tile follows the surface.
  auto [a, b] = faintTextureUnderStaticDots(30, 3);
  const FlowOutput out = flow(a, b);
  EXPECT_EQ(out.quality, 255);
  EXPECT_EQ(out.flow_x_px, 3.0f);
  EXPECT_EQ(out.flow_y_px, 0.0f);
}

TEST(Px4Flow, ADotThatOutshinesTheTextureHoldsTheTileToTheDots) {
  // At +120 DN a dot's mismatch at the true shift (2 × 120) outweighs the texture's anywhere
  // else: each tile matches a dot onto itself (no motion: the module's) or onto a neighbour's
  // (an alias, dots being closer than the ±8 px search), and none follows the surface.
  auto [a, b] = faintTextureUnderStaticDots(120, 3);
  Px4FlowDetail d;
  EXPECT_EQ(flow(a, b, {}, &d).quality, 255);
  EXPECT_EQ(d.featuredCount(), 25);
  EXPECT_EQ(d.meancount, 25);
  int still = 0;
  for (const Px4FlowTile& t : d.tiles) {
    EXPECT_TRUE(t.accepted);
    EXPECT_FALSE(t.dx == 3 && t.dy == 0);
    still += t.dx == 0 && t.dy == 0;
  }
  EXPECT_GE(still, 5);
}

TEST(Px4Flow, ADotBesideTheCentreWindowAddsNoFeature) {
  // Column +1 is inside the tile but outside its centre window (+2 … +5): the check never sees it.
  auto [a, b] = faintTextureUnderStaticDots(120, 1);
  Px4FlowDetail d;
  EXPECT_EQ(flow(a, b, {}, &d).quality, 0);
  for (const Px4FlowTile& t : d.tiles) EXPECT_FALSE(t.featured);
  EXPECT_EQ(d.featuredCount(), 0);
}

}  // namespace
}  // namespace tunnelsim::sim
