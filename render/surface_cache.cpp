#include "render/surface_cache.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::render {
namespace {

constexpr double kStepsPerOctave = 16.0;

/// A footprint in bucket steps (buckets are its whole numbers).
double steps(double footprint_m) { return kStepsPerOctave * std::log2(footprint_m); }

/// Whether a bucket serves a footprint: within a whole step of it, not half, so that a
/// footprint on the edge between two buckets (a walker's heave) does not bake afresh at every
/// crossing.
bool serves(int bucket, double footprint_m) { return std::abs(steps(footprint_m) - bucket) <= 1.0; }

struct TexelSpan {
  int64_t i_min, i_max, j_min, j_max;
};

/// The texels the view needs, on the bucket's grid.
TexelSpan needed(const ViewOnSurface& view, int bucket) {
  const double tau = texelPitch(bucket);
  return {int64_t(std::floor(view.u_min / tau)), int64_t(std::ceil(view.u_max / tau)),
          int64_t(std::floor(view.v_min / tau)), int64_t(std::ceil(view.v_max / tau))};
}

/// Whether the region's rows hold the view's with `room` rows to spare on either side.
bool rowsHold(const CacheRegion& region, const TexelSpan& n, int64_t room) {
  return n.j_min >= region.j0 + room && n.j_max <= region.j0 + region.rows - 1 - room;
}

}  // namespace

int footprintBucket(double footprint_m) { return int(std::lround(steps(footprint_m))); }
double bucketFootprint(int bucket) { return std::exp2(bucket / kStepsPerOctave); }
double texelPitch(int bucket) { return 0.5 * bucketFootprint(bucket); }

bool covers(const CacheRegion& region, const ViewOnSurface& view, const SurfaceCacheShape& shape) {
  if (!serves(region.bucket, view.footprint_m)) return false;
  const TexelSpan n = needed(view, region.bucket);
  return n.i_min >= region.i0 + shape.margin && n.i_max <= region.i0 + shape.width - 1 - shape.margin &&
         rowsHold(region, n, shape.margin);
}

std::optional<CacheRegion> regionFor(const ViewOnSurface& view, const SurfaceCacheShape& shape,
                                     const std::optional<CacheRegion>& previous, double swing_m) {
  // A walker's heave on the edge between two buckets would otherwise flip the next region's
  // bucket, and bake it whole, at every other step along u.
  const int bucket = previous && serves(previous->bucket, view.footprint_m) ? previous->bucket
                                                                           : footprintBucket(view.footprint_m);
  const TexelSpan n = needed(view, bucket);
  const int64_t room_u = shape.width - 1 - 2 * shape.margin - (n.i_max - n.i_min);
  const int64_t view_rows = n.j_max - n.j_min + 1 + 2 * shape.margin;
  if (room_u < 0 || view_rows > shape.height) return std::nullopt;
  const int64_t slack = std::max<int64_t>(shape.slack, int64_t(std::ceil(2 * swing_m / texelPitch(bucket))));
  CacheRegion r;
  r.bucket = bucket;
  if (previous && previous->bucket == bucket && rowsHold(*previous, n, shape.margin + slack / 2)) {
    // The rows still hold the view with half its slack beside it: keep them, so that only the
    // columns new to the region need baking (bakeSpan).
    r.rows = previous->rows;
    r.j0 = previous->j0;
  } else {
    r.rows = int(std::min<int64_t>(shape.height, view_rows + 2 * slack));
    r.j0 = n.j_min - shape.margin - (r.rows - view_rows) / 2;
  }
  if (!previous) {
    r.i0 = n.i_min - shape.margin - room_u / 2;
  } else if (0.5 * (view.u_min + view.u_max) >= (previous->i0 + 0.5 * shape.width) * texelPitch(previous->bucket)) {
    r.i0 = n.i_min - shape.margin - room_u / 4;  // the view left towards +u: most of the room ahead
  } else {
    r.i0 = n.i_min - shape.margin - room_u + room_u / 4;  // towards −u
  }
  return r;
}

ColumnSpan bakeableColumns(const CacheRegion& region, const SurfaceCacheShape& shape) {
  return {region.i0 + 1, region.i0 + shape.width};
}

ColumnSpan neededColumns(const CacheRegion& region, const ViewOnSurface& view, const SurfaceCacheShape& shape) {
  const TexelSpan n = needed(view, region.bucket);
  const ColumnSpan bakeable = bakeableColumns(region, shape);
  return {std::max(bakeable.begin, n.i_min - shape.margin), std::min(bakeable.end, n.i_max + shape.margin + 1)};
}

ColumnSpan keptColumns(const std::optional<CacheRegion>& held, const ColumnSpan& baked, const CacheRegion& next,
                       const SurfaceCacheShape& shape) {
  if (!held || held->bucket != next.bucket || held->j0 != next.j0 || held->rows != next.rows) return {};
  const ColumnSpan bakeable = bakeableColumns(next, shape);
  const ColumnSpan kept{std::max(baked.begin, bakeable.begin), std::min(baked.end, bakeable.end)};
  return kept.empty() ? ColumnSpan{} : kept;
}

std::optional<BakeStep> bakeStep(const CacheRegion& region, const ColumnSpan& baked, const ColumnSpan& needed,
                                 int64_t lookahead, const SurfaceCacheShape& shape) {
  if (needed.empty() || (!baked.empty() && baked.begin <= needed.begin && needed.end <= baked.end)) return std::nullopt;
  const ColumnSpan bakeable = bakeableColumns(region, shape);
  auto clamp = [&](int64_t i) { return std::clamp(i, bakeable.begin, bakeable.end); };
  BakeStep step;
  if (baked.empty() || needed.end < baked.begin || needed.begin > baked.end) {
    step.means = {clamp(needed.begin - lookahead), clamp(needed.end + lookahead)};
    step.fine = {step.means.begin - 1, step.means.end};
    step.baked = step.means;
  } else if (needed.end > baked.end) {  // growing along +u: the fine column before is baked
    step.means = {baked.end, clamp(needed.end + lookahead)};
    step.fine = step.means;
    step.baked = {baked.begin, step.means.end};
  } else {  // along −u: the first baked column's mean reads the new fine column before it
    const int64_t begin = clamp(needed.begin - lookahead);
    step.fine = {begin - 1, baked.begin};
    step.means = {begin, baked.begin + 1};
    step.baked = {begin, baked.end};
  }
  return step;
}

int64_t ringColumn(int64_t i, int width) { return ((i % width) + width) % width; }

std::optional<ViewOnSurface> viewFromProbe(const float* probe, int side, int material, double camera_u,
                                           double render_px) {
  const float id = float(material + 1);
  auto at = [&](int x, int y) { return probe + 4 * (y * side + x); };
  ViewOnSurface view{INFINITY, -INFINITY, INFINITY, -INFINITY, 0.0};
  double least = INFINITY, most = 0.0;
  int measured = 0;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const float* p = at(x, y);
      if (p[3] != id) continue;
      view.u_min = std::min(view.u_min, camera_u + p[0]);
      view.u_max = std::max(view.u_max, camera_u + p[0]);
      view.v_min = std::min(view.v_min, double(p[1]));
      view.v_max = std::max(view.v_max, double(p[1]));
      if (x + 1 == side || y + 1 == side || at(x + 1, y)[3] != id || at(x, y + 1)[3] != id) continue;
      const double du_dx = (at(x + 1, y)[0] - p[0]) / render_px, du_dy = (at(x, y + 1)[0] - p[0]) / render_px;
      const double dv_dx = (at(x + 1, y)[1] - p[1]) / render_px, dv_dy = (at(x, y + 1)[1] - p[1]) / render_px;
      for (const double f : {std::hypot(du_dx, du_dy), std::hypot(dv_dx, dv_dy)}) {
        least = std::min(least, f);
        most = std::max(most, f);
      }
      ++measured;
    }
  }
  if (measured < 4 || !(least > 0) || most > 1.25 * least) return std::nullopt;
  view.footprint_m = std::sqrt(least * most);
  // The view reaches half a probe pixel past the outermost probe samples; a whole one is kept.
  const double reach = most * render_px;
  view.u_min -= reach;
  view.u_max += reach;
  view.v_min -= reach;
  view.v_max += reach;
  return view;
}

}  // namespace tunnelsim::render
