#pragma once
// What a render returns: radiance and depth as float images, and the laser's share apart.

#include <opencv2/core.hpp>

namespace tunnelsim::render {

/// One rendered view; row 0 is the top of the image.
struct RenderedView {
  cv::Mat radiance;  ///< CV_32F, W·m⁻²·sr⁻¹ leaving the surface towards the camera
  cv::Mat depth_m;   ///< CV_32F, z in the camera frame; `far` where nothing was hit
  /// With the projector on (else empty): the laser's share of `radiance` as the product of
  /// what moves with the module (its irradiance, W/m² on the surface's normal) and what moves
  /// with the surface (the radiance per unit irradiance: BRDF × cos, speckle). Motion blur
  /// must blur only the second.
  cv::Mat laser_irradiance, laser_response;
};

}  // namespace tunnelsim::render
