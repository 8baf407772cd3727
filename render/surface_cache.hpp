#pragma once
// Where a surface cache goes: a static material's texture and relief baked once, in the
// surface's own coordinates, as the module passes over it, instead of evaluating the noise
// afresh in every frame (each point of a floor stays in view for ~130 frames of a walk).
// This part decides what to bake; the renderer bakes it (render/renderer.cpp).

#include <cstdint>
#include <optional>

namespace tunnelsim::render {

/// What a view sees of one material, from a coarse probe (render/view_probe.hpp): its extent
/// in surface coordinates (m) and the footprint of one rendered pixel on it.
struct ViewOnSurface {
  double u_min, u_max, v_min, v_max;
  double footprint_m;  ///< one pixel's side on the surface (the view square on to it)
};

/// A baked region: columns i0 ≤ i < i0 + width and rows j0 ≤ j < j0 + rows of the bucket's
/// grid, the surface's fields averaged over a pixel-sized box centred at u = i·τ, v = j·τ,
/// τ = half the bucket's footprint. The texture is a ring along u (column i at
/// ringColumn(i)), so a region that moves on along u bakes only the columns new to it.
/// Footprints are quantised to 2^(1/16) steps, so the fields at a texel are a function of the
/// texel alone (to float rounding), whenever and from wherever it was baked.
struct CacheRegion {
  int bucket = 0;
  int64_t i0 = 0, j0 = 0;
  int rows = 0;  ///< baked along v (at most the shape's height)
};

struct SurfaceCacheShape {
  int width = 4096, height = 1024;  ///< texels
  int margin = 4;                   ///< texels kept clear of the view at each edge (the box filter's reach and more)
  int slack = 16;                   ///< texels at least of room beside the view along v
};

/// The bucket of a footprint, and the footprint of a bucket.
int footprintBucket(double footprint_m);
double bucketFootprint(int bucket);
/// The texel pitch of a bucket: half its footprint (the fine grid samples the noise
/// band-limited at that pitch, and a pixel's box is 2 × 2 of its texels).
double texelPitch(int bucket);

/// Whether `region` holds all of `view` (with the shape's margins) at a footprint its bucket
/// serves: within a whole step of it, not half, so that a footprint on the edge between two
/// buckets (a walker's heave) does not bake afresh at every crossing.
bool covers(const CacheRegion& region, const ViewOnSurface& view, const SurfaceCacheShape& shape);

/// A region for `view`, in `previous`'s bucket while that serves the view's footprint, with
/// most of the room ahead along u: three quarters of it ahead of the view when it left
/// `previous` towards +u, a quarter behind (mirrored towards −u, centred without a previous).
/// Along v `previous`'s rows while they hold the view with half its slack beside it; else
/// only the rows the view needs, with room beside it for twice `swing_m`, how far it strayed
/// along v while `previous` held it (a hover's rocking: the region grows until the swing stays
/// inside). Nothing when the view does not fit.
std::optional<CacheRegion> regionFor(const ViewOnSurface& view, const SurfaceCacheShape& shape,
                                     const std::optional<CacheRegion>& previous, double swing_m = 0.0);

/// Columns [begin, end) of the bucket's grid, or rows [begin, end) of a region.
struct ColumnSpan {
  int64_t begin = 0, end = 0;
  bool empty() const { return begin >= end; }
  bool holds(const ColumnSpan& s) const { return begin <= s.begin && s.end <= end; }
};
using RowSpan = ColumnSpan;

/// Texels of a region: columns of the bucket's grid by rows of the region (0 at its j0).
struct CacheArea {
  ColumnSpan columns;
  RowSpan rows;
  bool empty() const { return columns.empty() || rows.empty(); }
  bool holds(const CacheArea& a) const { return !empty() && columns.holds(a.columns) && rows.holds(a.rows); }
};

/// The texels a region's bake reaches: box means at columns [i0 + 1, i0 + width) and rows
/// [1, rows), each over the fine grid's column and row before it too, all of which the ring
/// holds at once.
CacheArea bakeableArea(const CacheRegion& region, const SurfaceCacheShape& shape);
/// The texels whose box means `view` samples in `region`: its own with the shape's margin.
CacheArea neededArea(const CacheRegion& region, const ViewOnSurface& view, const SurfaceCacheShape& shape);
/// What stays baked of `baked` (box means of `held`) when the texture moves on to `next`: the
/// texels both share when they share bucket and rows (a column sits at the same ring column in
/// both), else nothing.
CacheArea keptArea(const std::optional<CacheRegion>& held, const CacheArea& baked, const CacheRegion& next,
                   const SurfaceCacheShape& shape);

/// How far a bake reaches beyond what the view needs: along u the way the view grows, along v
/// either side (a view's swing across the surface).
struct BakeReach {
  int64_t columns = 256, rows = 8;
};

/// One bake: the fine grid's texels to evaluate, then the box means to compute from it (a box
/// mean reads the fine texels before its own along u and v), and what is baked after it.
struct BakeStep {
  CacheArea fine, means, baked;
};
/// What to bake so that the box means of `needed` are there, `baked` being there already:
/// nothing when it is. Rows first: the rows they lack, `reach.rows` more, over the baked columns
/// within `reach.columns` of the view's (one side of the rows at a time); then columns: those before or after the baked ones, `reach.columns` more
/// than needed the way it grows. `needed` alone (rows with their reach) when it does not touch
/// `baked` (which way the view goes is not known yet). Within the region's bakeable area. Bakes
/// are only ever of what a view needs, so a short run does not pay for a whole region, and
/// every texel's box mean is what a bake of the whole region gives (the noise is anchored to
/// the ring, not to where a bake starts).
std::optional<BakeStep> bakeStep(const CacheRegion& region, const CacheArea& baked, const CacheArea& needed,
                                 const BakeReach& reach, const SurfaceCacheShape& shape);
/// Where column i lives in a ring of `width` columns.
int64_t ringColumn(int64_t i, int width);

/// What a probe saw of `material`: `probe` holds side × side cells of (u from the
/// camera's u, v, depth, material + 1), each probe cell `render_px` rendered pixels wide.
/// Nothing unless the material fills enough of the probe to measure its footprint, and is seen
/// square on: the footprint the same (within 25 %) along u and v and across the view.
std::optional<ViewOnSurface> viewFromProbe(const float* probe, int side, int material, double camera_u,
                                           double render_px);

}  // namespace tunnelsim::render
