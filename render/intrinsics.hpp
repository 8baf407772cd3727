#pragma once
// The pinhole camera every render is drawn through.

namespace tunnelsim::render {

/// Pinhole intrinsics in pixels; image x right, y down, optical axis +z, pixel centres at i+0.5.
struct Intrinsics {
  int width = 256;
  int height = 256;
  double fx = 2666.67;
  double fy = 2666.67;
  double cx = 128.0;
  double cy = 128.0;
  /// A square image of `side` pixels with the principal point at its centre.
  static Intrinsics centred(int side, double f_px) { return {side, side, f_px, f_px, 0.5 * side, 0.5 * side}; }
};

}  // namespace tunnelsim::render
