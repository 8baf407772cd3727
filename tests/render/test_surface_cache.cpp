#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "render/renderer.hpp"
#include "render/surface_cache.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/world/trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::render {
namespace {

// A surface cache bakes a static surface's noise once, in its own coordinates, and each pixel
// fetches the means over its footprint. Its one promise: at one sample per binned pixel it
// draws what the sensor's binned pixel collects of the surface, as rendering every native
// pixel and binning them does; one plain sample per binned pixel does not.

constexpr double kFocalPx = 2666.67;  // 16 mm over 6 µm pixels
constexpr double kHeight = 1.45;      // camera over the floor, as the field's carrier held it

Eigen::Isometry3d overTheFloor(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sim::Trajectory::restRotation(sim::Facing::Floor);
  T.translation() = Eigen::Vector3d(x, 0.1, kHeight);
  return T;
}

/// A 64² image of the floor: drawn at `samples` per binned pixel (binned back to 64²).
cv::Mat binnedFloor(const Scene& scene, int samples, bool cache, const Eigen::Isometry3d& T, const Lighting& light) {
  const int side = 64 * samples;
  Renderer renderer(scene, Intrinsics::centred(side, kFocalPx * side / 256.0), 0.02, 500.0, GlBackend::Auto, cache);
  const cv::Mat radiance = renderer.render(T, light).radiance;
  cv::Mat binned;
  cv::resize(radiance, binned, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  return binned;
}

/// The LEDs beside the lens, and a tunnel lamp 3 m along the ceiling: grazing light on the
/// relief.
Lighting ledsAndALamp(const Eigen::Isometry3d& T) {
  Lighting l;
  for (double y : {-0.04, 0.04}) {
    SpotLight s;
    s.p_world = T * Eigen::Vector3d(0, y, 0);
    s.axis_world = T.linear().col(2);
    s.intensity_w_sr = 0.2;
    l.spots.push_back(s);
  }
  SpotLight lamp;
  lamp.p_world = T.translation() + Eigen::Vector3d(3.0, 0, 1.4);
  lamp.axis_world = -Eigen::Vector3d::UnitZ();
  lamp.intensity_w_sr = 5.0;
  lamp.cos_exponent = 0.0;
  l.spots.push_back(lamp);
  return l;
}

TEST(SurfaceCache, ABinnedPixelOfTheCacheIsWhatEveryNativePixelBinnedGives) {
  const Scene scene = test::passengerTunnelScene();
  const Eigen::Isometry3d T = overTheFloor(20.0);
  for (const Lighting& light : {Lighting{1.0, {}, std::nullopt}, ledsAndALamp(T)}) {
    const cv::Mat reference = binnedFloor(scene, 4, false, T, light);  // every native pixel
    const double cached = test::rmsInReferenceStds(binnedFloor(scene, 1, true, T, light), reference);
    const double plain = test::rmsInReferenceStds(binnedFloor(scene, 1, false, T, light), reference);
    const double batches_before = test::rmsInReferenceStds(binnedFloor(scene, 2, false, T, light), reference);
    // Measured: 0.203–0.205 cached (0.197–0.199 with the fine grid at a quarter pixel), 0.395–0.399
    // plain, 0.203–0.205 with 2×2 samples.
    EXPECT_LT(cached, 0.25) << "one cached sample per binned pixel against 16 native pixels binned";
    EXPECT_LT(cached, 0.6 * plain) << "one plain sample per binned pixel: " << plain;
    EXPECT_LT(cached, batches_before + 0.03) << "2×2 plain samples per binned pixel: " << batches_before;
    cv::Scalar m_cached = cv::mean(binnedFloor(scene, 1, true, T, light)), m_reference = cv::mean(reference);
    EXPECT_NEAR(m_cached[0] / m_reference[0], 1.0, 0.01);
  }
}

TEST(SurfaceCache, AnObliqueViewIsDrawnWithoutIt) {
  // Looking along the tunnel the footprint grows with range: no one box fits, so the view is
  // drawn from the noise itself, exactly as without a cache.
  const Scene scene = test::passengerTunnelScene();
  const double theta = 1.2;  // from straight down, towards +x: the floor 3.7 m ahead, at 69°
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x_c(0, 1, 0), z_c(std::sin(theta), 0, -std::cos(theta));
  T.linear().col(0) = x_c;
  T.linear().col(1) = z_c.cross(x_c);
  T.linear().col(2) = z_c;
  T.translation() = Eigen::Vector3d(20.0, 0.1, kHeight);
  const Lighting light{1.0, {}, std::nullopt};
  const Intrinsics k = Intrinsics::centred(64, kFocalPx / 4);
  Renderer cached(scene, k, 0.02, 500.0, GlBackend::Auto, true), plain(scene, k);
  const cv::Mat a = cached.render(T, light).radiance, b = plain.render(T, light).radiance;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(SurfaceCache, AViewReachedByWalkingIsTheViewBakedAfresh) {
  // Walking on, the cache bakes only the columns new to each region (its texture a ring along
  // u); a renderer made on the spot bakes the whole region at once, anchored elsewhere. The
  // two draw the same floor to float rounding, wherever the view is: over the seam between
  // columns baked at different times too (the box means there reach into both).
  const Scene scene = test::passengerTunnelScene();
  const Lighting light{1.0, {}, std::nullopt};
  const Intrinsics k = Intrinsics::centred(64, kFocalPx / 4);
  Renderer walked(scene, k, 0.02, 500.0, GlBackend::Auto, true);
  double worst = 0;
  int compared = 0;
  for (int step = 0; step <= 80; ++step) {  // 4 m in 5 cm steps: two regions on
    const Eigen::Isometry3d T = overTheFloor(20.0 + 0.05 * step);
    const cv::Mat a = walked.render(T, light).radiance;
    if (step < 40 || step % 2) continue;  // the second region's whole length, every 10 cm
    Renderer fresh(scene, k, 0.02, 500.0, GlBackend::Auto, true);
    worst = std::max(worst, test::rmsInReferenceStds(a, fresh.render(T, light).radiance));
    ++compared;
  }
  EXPECT_EQ(compared, 21);
  EXPECT_LT(worst, 1e-4);
}

TEST(Renderer, DrawsOnlyTheSurfacesInView) {
  // Square on to the floor the walls and the ceiling are metres outside the 5.5° view: their
  // draws are skipped (which changes no pixel); looking along the tunnel from beside a wall,
  // the wall (from 10 m on), the floor and the ceiling (from 31 m on) are all drawn.
  const Scene scene = test::passengerTunnelScene();
  const Lighting light{1.0, {}, std::nullopt};
  Renderer renderer(scene, Intrinsics::centred(64, kFocalPx / 4), 0.02, 500.0, GlBackend::Auto, true);
  renderer.render(overTheFloor(20.0), light);
  EXPECT_EQ(renderer.spansDrawn(), 1);
  Eigen::Isometry3d along = Eigen::Isometry3d::Identity();
  along.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z along +x, x to −y, y down
  along.translation() = Eigen::Vector3d(20.0, 1.5, 1.5);  // half a metre from a wall
  renderer.render(along, light);
  EXPECT_EQ(renderer.spansDrawn(), 3);
}

TEST(SurfaceCache, ABakeIsOnlyOfWhatTheViewNeedsAndWhatItNeedsNext) {
  const SurfaceCacheShape shape;
  const CacheRegion region{-140, 1000, -200, 320};
  const BakeReach reach{256, 8};
  const auto fine = [](const CacheArea& means) {  // a box mean reads the fine texels before its own
    return CacheArea{{means.columns.begin - 1, means.columns.end}, {means.rows.begin - 1, means.rows.end}};
  };
  // Nothing baked: the view's texels (which way it goes is not known yet), a few rows either
  // side, and the fine grid one column and one row more.
  const auto first = bakeStep(region, {}, {{2000, 2140}, {100, 240}}, reach, shape);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->means.columns.begin, 2000);
  EXPECT_EQ(first->means.columns.end, 2140);
  EXPECT_EQ(first->means.rows.begin, 92);
  EXPECT_EQ(first->means.rows.end, 248);
  EXPECT_EQ(first->fine.columns.begin, 1999);
  EXPECT_EQ(first->fine.rows.begin, 91);
  EXPECT_FALSE(bakeStep(region, first->baked, {{2010, 2130}, {95, 245}}, reach, shape)) << "held: nothing to bake";
  // On along +u: the columns past the baked ones, the reach further, over the baked rows.
  const auto on = bakeStep(region, first->baked, {{2100, 2240}, {100, 240}}, reach, shape);
  ASSERT_TRUE(on);
  EXPECT_EQ(on->fine.columns.begin, 2140);
  EXPECT_EQ(on->means.columns.begin, 2140);
  EXPECT_EQ(on->means.columns.end, 2240 + reach.columns);
  EXPECT_EQ(on->means.rows.begin, first->baked.rows.begin);
  EXPECT_EQ(on->fine.rows.begin, first->baked.rows.begin - 1);
  EXPECT_EQ(on->baked.columns.begin, 2000);
  // Back along −u: the first baked column's mean is made again over its new fine neighbour.
  const auto back = bakeStep(region, first->baked, {{1900, 2040}, {100, 240}}, reach, shape);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->means.columns.begin, 1900 - reach.columns);
  EXPECT_EQ(back->means.columns.end, 2001);
  EXPECT_EQ(back->fine.columns.begin, back->means.columns.begin - 1);
  EXPECT_EQ(back->fine.columns.end, 2000);
  // Across v: the rows the view now lacks, over the baked columns; below, the first baked
  // row's mean again over its new fine row.
  const auto up = bakeStep(region, first->baked, {{2000, 2140}, {150, 260}}, reach, shape);
  ASSERT_TRUE(up);
  EXPECT_EQ(up->means.rows.begin, 248);
  EXPECT_EQ(up->means.rows.end, 268);
  EXPECT_EQ(up->fine.rows.begin, 248);
  EXPECT_EQ(up->means.columns.begin, 2000);
  const auto down = bakeStep(region, first->baked, {{2000, 2140}, {60, 200}}, reach, shape);
  ASSERT_TRUE(down);
  EXPECT_EQ(down->means.rows.begin, 52);
  EXPECT_EQ(down->means.rows.end, 93);
  EXPECT_EQ(down->fine.rows.begin, 51);
  EXPECT_EQ(down->fine.rows.end, 92);
  // Never past the region's bakeable texels (the ring holds the fine column before the first,
  // the texture the fine row before the first).
  const auto edge = bakeStep(region, {}, {{region.i0 + 1, region.i0 + 60}, {1, 50}}, reach, shape);
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->fine.columns.begin, region.i0);
  EXPECT_EQ(edge->fine.rows.begin, 0);
  const CacheArea bakeable = bakeableArea(region, shape);
  EXPECT_EQ(bakeable.columns.end - bakeable.columns.begin, shape.width - 1);
  EXPECT_EQ(bakeable.rows.end - bakeable.rows.begin, region.rows - 1);
  EXPECT_FALSE(first->baked.holds(fine(first->means))) << "the fine grid reaches before the means";
  EXPECT_EQ(ringColumn(-1, shape.width), shape.width - 1);
  EXPECT_EQ(ringColumn(2 * shape.width + 5, shape.width), 5);
}

TEST(SurfaceCache, AMovingRegionKeepsTheTexelsItShares) {
  const SurfaceCacheShape shape;
  const CacheRegion held{-140, 1000, -200, 320};
  const CacheArea baked{{3000, 4000}, {20, 200}};
  CacheRegion next = held;
  next.i0 += 2500;  // on along +u: columns 3501 … held past the new region's start stay
  EXPECT_EQ(keptArea(held, baked, next, shape).columns.begin, next.i0 + 1);
  EXPECT_EQ(keptArea(held, baked, next, shape).columns.end, baked.columns.end);
  EXPECT_EQ(keptArea(held, baked, next, shape).rows.begin, baked.rows.begin);
  // Another bucket, other rows, or nothing in common: nothing kept.
  for (const CacheRegion& n : {CacheRegion{-139, held.i0, held.j0, held.rows},
                               CacheRegion{held.bucket, held.i0, held.j0 + 1, held.rows},
                               CacheRegion{held.bucket, baked.columns.end + 10, held.j0, held.rows}}) {
    EXPECT_TRUE(keptArea(held, baked, n, shape).empty());
  }
  EXPECT_TRUE(keptArea(std::nullopt, baked, held, shape).empty());
}

TEST(SurfaceCache, AWalkOnABucketsEdgeKeepsItsBucket) {
  // The floor's footprint from the field's 1.45 m sits on the edge between two buckets: the
  // walker's heave takes it to either side as the view leaves one region for the next.
  const SurfaceCacheShape shape;
  const double edge = bucketFootprint(-142) * std::exp2(0.5 / 16);
  const ViewOnSurface below{10.0, 10.15, 1.93, 2.07, edge * 0.999}, above{10.0, 10.15, 1.93, 2.07, edge * 1.001};
  ASSERT_NE(footprintBucket(below.footprint_m), footprintBucket(above.footprint_m));
  const auto first = regionFor(below, shape, std::nullopt);
  ASSERT_TRUE(first);
  ViewOnSurface ahead = above;
  const double length = shape.width * texelPitch(first->bucket);
  ahead.u_min += 0.7 * length;
  ahead.u_max += 0.7 * length;
  ASSERT_FALSE(covers(*first, ahead, shape));
  const auto next = regionFor(ahead, shape, first);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->bucket, first->bucket);
  EXPECT_FALSE(keptArea(first, bakeableArea(*first, shape), *next, shape).empty()) << "it keeps the texels both share";
  // Past a whole step from it, the view gets its own bucket.
  ahead.footprint_m = bucketFootprint(first->bucket) * std::exp2(1.1 / 16);
  EXPECT_EQ(regionFor(ahead, shape, first)->bucket, first->bucket + 1);
}

TEST(SurfaceCache, FootprintsAreQuantisedToSixteenthsOfAnOctave) {
  for (double f : {0.9e-3, 1.8e-3, 2.2e-3, 0.05}) {
    const int b = footprintBucket(f);
    EXPECT_NEAR(std::log2(bucketFootprint(b) / f), 0.0, 0.5 / 16 + 1e-12);
    EXPECT_DOUBLE_EQ(texelPitch(b), bucketFootprint(b) / 2);
  }
}

TEST(SurfaceCache, ARegionLeavesTheRoomAheadOfAMovingView) {
  const SurfaceCacheShape shape;
  ViewOnSurface view{10.0, 10.15, -0.05, 0.1, 2.2e-3};
  const auto first = regionFor(view, shape, std::nullopt);
  ASSERT_TRUE(first);
  EXPECT_TRUE(covers(*first, view, shape));
  const double tau = texelPitch(first->bucket), length = shape.width * tau;
  // Walking on towards +u the region lasts until the view reaches its far end ...
  ViewOnSurface ahead = view;
  ahead.u_min += 0.2 * length;
  ahead.u_max += 0.2 * length;
  EXPECT_TRUE(covers(*first, ahead, shape));
  ahead.u_min += 0.45 * length;
  ahead.u_max += 0.45 * length;
  ASSERT_FALSE(covers(*first, ahead, shape));
  // ... and the next puts three quarters of its room ahead of the view, a quarter behind.
  const auto next = regionFor(ahead, shape, first);
  ASSERT_TRUE(next);
  EXPECT_TRUE(covers(*next, ahead, shape));
  const double room = (shape.width - 1 - 2 * shape.margin) * tau - (ahead.u_max - ahead.u_min);
  EXPECT_NEAR(ahead.u_min - (next->i0 + shape.margin) * tau, room / 4, 3 * tau);
  ViewOnSurface back = ahead;  // a step back (a hover's rocking) stays inside
  back.u_min -= 0.2;
  back.u_max -= 0.2;
  EXPECT_TRUE(covers(*next, back, shape));
  // A footprint a step off still uses the bucket (no baking afresh at a bucket's edge); two
  // steps off does not.
  ViewOnSurface nearer = ahead;
  nearer.footprint_m *= std::exp2(0.9 / 16);
  EXPECT_TRUE(covers(*next, nearer, shape));
  nearer.footprint_m *= std::exp2(1.0 / 16);
  EXPECT_FALSE(covers(*next, nearer, shape));
  // A view that strayed 10 cm along v while the last region held it (a hover's rocking) gets
  // rows for twice that on either side; a walk's view, the least.
  const auto rocking = regionFor(ahead, shape, next, 0.1);
  ASSERT_TRUE(rocking);
  const double view_rows = (ahead.v_max - ahead.v_min) / tau;
  EXPECT_NEAR(rocking->rows, view_rows + 2 * shape.margin + 2 * (2 * 0.1 / tau), 3.0);
  EXPECT_NEAR(next->rows, view_rows + 2 * shape.margin + 2 * shape.slack, 3.0);
  // Walking on with the view a little to one side, the next region keeps the rows (so only
  // its new columns are baked); strayed past half the slack, it centres them afresh.
  ViewOnSurface beside = ahead;
  beside.u_min += 0.65 * length;
  beside.u_max += 0.65 * length;
  beside.v_min += 0.3 * shape.slack * tau;
  beside.v_max += 0.3 * shape.slack * tau;
  EXPECT_EQ(regionFor(beside, shape, next)->j0, next->j0);
  beside.v_min += 0.3 * shape.slack * tau;
  beside.v_max += 0.3 * shape.slack * tau;
  EXPECT_NE(regionFor(beside, shape, next)->j0, next->j0);
  EXPECT_EQ(regionFor(ahead, shape, next, 10.0)->rows, shape.height);
  // A view wider than the cache has no region.
  EXPECT_FALSE(regionFor({0.0, 5.0, 0.0, 0.1, 2.2e-3}, shape, std::nullopt));
}

TEST(SurfaceCache, TheProbeGivesTheViewsExtentAndFootprint) {
  constexpr int side = 16;
  const double render_px = 4.0, footprint = 2e-3;
  std::array<float, 4 * side * side> probe{};
  auto fill = [&](double slant) {  // a plane seen square on (slant 0) or with a footprint growing across it
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        float* p = &probe[4 * (y * side + x)];
        const double stretch = 1.0 + slant * x;
        p[0] = float((x - 7.5) * render_px * footprint * stretch);
        p[1] = float(0.3 + (y - 7.5) * render_px * footprint);
        p[2] = 1.45f;
        p[3] = 1.0f;  // material 0
      }
    }
  };
  fill(0.0);
  const auto view = viewFromProbe(probe.data(), side, 0, 100.0, render_px);
  ASSERT_TRUE(view);
  EXPECT_NEAR(view->footprint_m, footprint, 1e-9);
  EXPECT_NEAR(view->u_min, 100.0 - 8.5 * render_px * footprint, 1e-6);
  EXPECT_NEAR(view->v_max, 0.3 + 8.5 * render_px * footprint, 1e-6);
  EXPECT_FALSE(viewFromProbe(probe.data(), side, 1, 100.0, render_px)) << "a material it did not see";
  fill(0.05);  // the footprint 1.75× wider at one edge than at the other
  EXPECT_FALSE(viewFromProbe(probe.data(), side, 0, 100.0, render_px));
}

}  // namespace
}  // namespace tunnelsim::render
