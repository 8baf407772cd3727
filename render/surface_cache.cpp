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

CacheArea bakeableArea(const CacheRegion& region, const SurfaceCacheShape& shape) {
  return {{region.i0 + 1, region.i0 + shape.width}, {1, region.rows}};
}

namespace {
ColumnSpan intersect(const ColumnSpan& a, const ColumnSpan& b) {
  const ColumnSpan s{std::max(a.begin, b.begin), std::min(a.end, b.end)};
  return s.empty() ? ColumnSpan{} : s;
}
CacheArea intersect(const CacheArea& a, const CacheArea& b) {
  const CacheArea s{intersect(a.columns, b.columns), intersect(a.rows, b.rows)};
  return s.empty() ? CacheArea{} : s;
}
/// The fine grid a bake of box means reads: one column and one row more before.
CacheArea fineUnder(const CacheArea& means) {
  return {{means.columns.begin - 1, means.columns.end}, {means.rows.begin - 1, means.rows.end}};
}
}  // namespace

CacheArea neededArea(const CacheRegion& region, const ViewOnSurface& view, const SurfaceCacheShape& shape) {
  const TexelSpan n = needed(view, region.bucket);
  return intersect(bakeableArea(region, shape),
                   {{n.i_min - shape.margin, n.i_max + shape.margin + 1},
                    {n.j_min - shape.margin - region.j0, n.j_max + shape.margin + 1 - region.j0}});
}

CacheArea keptArea(const std::optional<CacheRegion>& held, const CacheArea& baked, const CacheRegion& next,
                   const SurfaceCacheShape& shape) {
  if (!held || held->bucket != next.bucket || held->j0 != next.j0 || held->rows != next.rows) return {};
  return intersect(baked, bakeableArea(next, shape));
}

std::optional<BakeStep> bakeStep(const CacheRegion& region, const CacheArea& baked, const CacheArea& needed,
                                 const BakeReach& reach, const SurfaceCacheShape& shape) {
  if (needed.empty() || baked.holds(needed)) return std::nullopt;
  const CacheArea bakeable = bakeableArea(region, shape);
  auto column = [&](int64_t i) { return std::clamp(i, bakeable.columns.begin, bakeable.columns.end); };
  auto row = [&](int64_t j) { return std::clamp(j, bakeable.rows.begin, bakeable.rows.end); };
  const RowSpan rows{row(needed.rows.begin - reach.rows), row(needed.rows.end + reach.rows)};
  const ColumnSpan& have = baked.columns;
  BakeStep step;
  if (baked.empty() || needed.columns.end < have.begin || needed.columns.begin > have.end) {
    step.means = {needed.columns, rows};  // which way the view goes is not known yet
    step.fine = fineUnder(step.means);
    step.baked = step.means;
  } else if (!baked.rows.holds(needed.rows)) {
    // The rows the view now needs, over the baked columns near it (those far behind it are
    // dropped rather than baked again): below the baked rows the first baked row's mean reads
    // the new fine row before it; above, the fine row before is baked. One side at a time.
    const ColumnSpan near{std::max(have.begin, needed.columns.begin - reach.columns),
                          std::min(have.end, needed.columns.end + reach.columns)};
    const ColumnSpan fine_columns{near.begin - 1, near.end};
    if (needed.rows.begin < baked.rows.begin) {
      step.fine = {fine_columns, {rows.begin - 1, baked.rows.begin}};
      step.means = {near, {rows.begin, baked.rows.begin + 1}};
      step.baked = {near, {rows.begin, baked.rows.end}};
    } else {
      step.fine = {fine_columns, {baked.rows.end, rows.end}};
      step.means = {near, {baked.rows.end, rows.end}};
      step.baked = {near, {baked.rows.begin, rows.end}};
    }
  } else if (needed.columns.end > have.end) {  // along +u: the fine column before is baked
    step.means = {{have.end, column(needed.columns.end + reach.columns)}, baked.rows};
    step.fine = {step.means.columns, fineUnder(step.means).rows};
    step.baked = {{have.begin, step.means.columns.end}, baked.rows};
  } else {  // along −u: the first baked column's mean reads the new fine column before it
    const int64_t begin = column(needed.columns.begin - reach.columns);
    step.fine = {{begin - 1, have.begin}, fineUnder(baked).rows};
    step.means = {{begin, have.begin + 1}, baked.rows};
    step.baked = {{begin, have.end}, baked.rows};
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
