#include "sim/module/exposure.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>

#include "render/fog.hpp"
#include "render/motion_blur.hpp"
#include "sim/module/lidar_target.hpp"

namespace tunnelsim::sim {

Exposure::Exposure(render::Renderer& renderer, const render::Scene& scene, const Trajectory& trajectory,
                   const ModuleLighting& lights, const CameraSensor& camera, const CameraOptions& options,
                   double faced_flow_mps)
    : renderer_(renderer), scene_(scene), trajectory_(trajectory), lights_(lights), camera_(camera),
      options_(options), faced_flow_mps_(faced_flow_mps),
      lens_(options, camera.renderIntrinsics(), options.render_samples_per_binned_px) {}

const render::RenderedView& Exposure::at(double t_s) {
  if (options_.motion_blur == MotionBlurMethod::Renders) {
    byRenders(t_s);
  } else {
    byImageBlur(t_s);
  }
  addFogVeil(t_s);
  if (lens_.active()) lens_.apply(exposed_.radiance, exposed_.depth_m);
  return exposed_;
}

int Exposure::blurSamples(double t_s) const {
  if (options_.motion_blur_max_samples <= 1) return 1;
  // Image motion over the exposure, in native pixels: translation across the line of sight
  // over the range, plus rotation.
  const Eigen::Isometry3d T0 = trajectory_.T_world_camera(t_s - camera_.exposure_s());
  const Eigen::Isometry3d T1 = trajectory_.T_world_camera(t_s);
  const Eigen::Vector3d move_camera = T1.linear().transpose() * (T1.translation() - T0.translation());
  const double range = std::max(rangeAlong(scene_, T1, Eigen::Vector3d::Zero()), 0.05);
  const double turn = Eigen::AngleAxisd(T0.linear().transpose() * T1.linear()).angle();
  const double blur_px = camera_.nativeIntrinsics().fx * (move_camera.head<2>().norm() / range + turn);
  return std::clamp(static_cast<int>(std::ceil(blur_px / options_.motion_blur_px_per_sample)), 1,
                    options_.motion_blur_max_samples);
}

void Exposure::addFogVeil(double t_s) {
  const render::FogOptions& fog = scene_.fog();
  if (fog.extinction_per_m <= 0) return;
  // The LEDs' light the air scatters back over the view: the same over every pixel of a view
  // a few degrees wide, so one path along the optical axis, to the surface at its centre.
  const double t_mid = t_s - 0.5 * camera_.exposure_s();
  const Eigen::Isometry3d T_mid = trajectory_.T_world_camera(t_mid);
  lights_.at(T_mid, lighting_);
  const cv::Mat& depth = exposed_.depth_m;
  const double range = depth.at<float>(depth.rows / 2, depth.cols / 2);
  exposed_.radiance += cv::Scalar(render::backscatterVeil(fog, lighting_, T_mid, range));
}

void Exposure::byRenders(double t_s) {
  const int samples = blurSamples(t_s);
  const double exposure = camera_.exposure_s();
  for (int i = 0; i < samples; ++i) {
    const double t = samples == 1 ? t_s : t_s - exposure + (i + 0.5) * exposure / samples;
    const Eigen::Isometry3d T = trajectory_.T_world_camera(t);
    lights_.at(T, lighting_);
    renderer_.render(T, lighting_, i == 0 ? exposed_ : sub_exposure_, t);
    if (i > 0) exposed_.radiance += sub_exposure_.radiance;
  }
  if (samples > 1) exposed_.radiance /= samples;
}

namespace {

/// The straight image motion that blurs as the exposure's path does: the box with the path's
/// second moment along its main axis, from samples at the midpoints of 8 sub-exposures. For a
/// straight path at constant speed that is the path itself; a vibration faster than the
/// exposure, which the path's ends miss, blurs over √6 times its amplitude.
template <class Pixel>
Eigen::Vector2d exposureMotion(const Pixel& pixel, double t0, double t1) {
  constexpr int n = 8;
  std::array<Eigen::Vector2d, n> p;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    p[i] = pixel(t0 + (i + 0.5) * (t1 - t0) / n);
    mean += p[i] / n;
  }
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : p) moment += (q - mean) * (q - mean).transpose() / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(moment);
  // n midpoints of a box of length L have a variance of L²·(n² − 1) / (12·n²).
  const double length = std::sqrt(12.0 * std::max(axes.eigenvalues()(1), 0.0) * n * n / (n * n - 1));
  return length * axes.eigenvectors().col(1);
}

}  // namespace

void Exposure::byImageBlur(double t_s) {
  const double exposure = camera_.exposure_s();
  const double t_mid = t_s - 0.5 * exposure;
  const Eigen::Isometry3d T_mid = trajectory_.T_world_camera(t_mid);
  lights_.at(T_mid, lighting_);
  renderer_.render(T_mid, lighting_, sub_exposure_, t_mid);
  if (options_.motion_blur_max_samples <= 1) {
    std::swap(exposed_, sub_exposure_);
    return;
  }
  // The surface point at the image centre mid-exposure (its depth from the render), carried
  // by its surface if that moves, seen from the poses that open and close the exposure: its
  // image motion is the view's.
  const render::Intrinsics& k = renderer_.intrinsics();
  const cv::Mat& depth = sub_exposure_.depth_m;
  const double z = depth.at<float>(depth.rows / 2, depth.cols / 2);
  const Eigen::Vector3d p_world = T_mid * Eigen::Vector3d(0, 0, z);
  auto pixel = [&](double t) {
    const Eigen::Vector3d carried = p_world + Eigen::Vector3d::UnitX() * (faced_flow_mps_ * (t - t_mid));
    const Eigen::Vector3d p = trajectory_.T_world_camera(t).inverse() * carried;
    return Eigen::Vector2d(k.fx * p.x() / p.z(), k.fy * p.y() / p.z());
  };
  const Eigen::Vector2d motion = exposureMotion(pixel, t_s - exposure, t_s);
  if (sub_exposure_.laser_irradiance.empty()) {
    render::blurAlongMotion(sub_exposure_.radiance, motion, exposed_.radiance);
  } else {
    // The laser pattern moves with the module, its speckle and the surface under it do not:
    // blur the rest of the light and the laser's surface response, not its irradiance.
    const cv::Mat& irradiance = sub_exposure_.laser_irradiance;
    cv::multiply(irradiance, sub_exposure_.laser_response, laser_share_);
    cv::subtract(sub_exposure_.radiance, laser_share_, sub_exposure_.radiance);
    render::blurAlongMotion(sub_exposure_.radiance, motion, exposed_.radiance);
    render::blurAlongMotion(sub_exposure_.laser_response, motion, blurred_laser_);
    cv::multiply(irradiance, blurred_laser_, laser_share_);
    cv::add(exposed_.radiance, laser_share_, exposed_.radiance);
  }
  sub_exposure_.depth_m.copyTo(exposed_.depth_m);
}

}  // namespace tunnelsim::sim
