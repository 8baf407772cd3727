#pragma once
// What the sensor integrates over one exposure: the view the module's lights draw, smeared by
// the module's motion while the shutter is open, veiled by the light the fog scatters back, and
// as the lens passes it on (defocus, vignetting).

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "render/renderer.hpp"
#include "sim/module/camera_sensor.hpp"
#include "sim/module/lens.hpp"
#include "sim/module/lights.hpp"
#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

class Exposure {
 public:
  /// `faced_flow_mps`: the faced surface's own motion along the tunnel (water), which carries
  /// its texture through the view. Every argument must outlive the exposure.
  Exposure(render::Renderer& renderer, const render::Scene& scene, const Trajectory& trajectory,
           const ModuleLighting& lights, const CameraSensor& camera, const CameraOptions& options,
           double faced_flow_mps);

  /// Radiance over the exposure that ends at t (the camera's current exposure time), with
  /// motion blur, the fog's veil and the lens's defocus and fall-off; kept here and valid until
  /// the next call.
  const render::RenderedView& at(double t_s);

 private:
  /// One render per slice of the image motion (the reference).
  void byRenders(double t_s);
  /// One render at mid-exposure, blurred along the image motion.
  void byImageBlur(double t_s);
  /// Adds the back-scatter of the module's lights in fog to the exposed view.
  void addFogVeil(double t_s);
  /// Sub-frame renders needed for the image motion during the exposure ending at t.
  int blurSamples(double t_s) const;

  render::Renderer& renderer_;
  const render::Scene& scene_;
  const Trajectory& trajectory_;
  const ModuleLighting& lights_;
  const CameraSensor& camera_;
  CameraOptions options_;
  double faced_flow_mps_;
  LensOptics lens_;
  render::RenderedView exposed_, sub_exposure_;  ///< kept between frames: no per-frame allocation
  render::Lighting lighting_;
  cv::Mat blurred_laser_, laser_share_;          ///< image blur's laser buffers, kept between frames
};

}  // namespace tunnelsim::sim
