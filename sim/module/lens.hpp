#pragma once
// The camera's lens as a thin lens: the blur circle a point off the focus distance draws on the
// sensor (defocus), the field of view the read-out window takes of it, and the cos⁴ fall-off of
// its illumination towards the image corners (natural vignetting).

#include <opencv2/core.hpp>
#include <vector>

#include "render/intrinsics.hpp"
#include "sim/module/camera_sensor.hpp"

namespace tunnelsim::sim {

/// A thin lens of the camera's focal length and f-number, focused at `focus_m`.
struct ThinLens {
  double focal_length_m;
  double f_number;
  double focus_m;  ///< 0: every depth in focus (a pinhole)

  static ThinLens of(const CameraOptions& camera);
  double apertureDiameter_m() const { return focal_length_m / f_number; }
  /// The blur circle's diameter on the sensor for a point at `depth_m` along the axis:
  /// A·f·|d − s| / (d·(s − f)), A the aperture's diameter, s the focus distance.
  double blurDiameter_m(double depth_m) const;
  /// The nearest and farthest depths whose blur stays under `blur_m` (far: +∞ past the
  /// hyperfocal distance).
  double nearLimit_m(double blur_m) const;
  double farLimit_m(double blur_m) const;
};

/// The full angle across a window of `window_m` on the sensor behind a lens of focal length f.
double fieldOfView_deg(double window_m, double focal_length_m);

/// The lens's effect on one rendered view, in place: each sample becomes the mean of the disc
/// its own depth's blur circle covers (the view blurred by each disc of a ladder √2 apart that
/// its depths need, each sample blended from the two discs either side of its own, weighted to
/// keep its disc's second moment; in the binned image when every circle is a binned pixel or
/// wider), then the cos⁴ fall-off. Buffers are kept between frames.
class LensOptics {
 public:
  /// `render`: the intrinsics the view was drawn with, `samples_per_binned_px` to a binned pixel.
  LensOptics(const CameraOptions& camera, const render::Intrinsics& render, int samples_per_binned_px);
  /// Whether it changes anything: a focus distance, or vignetting, set.
  bool active() const { return lens_.focus_m > 0 || vignetting_; }
  void apply(cv::Mat& radiance, const cv::Mat& depth_m);

 private:
  void defocus(cv::Mat& radiance, const cv::Mat& depth_m);
  /// Each sample of `image` blurred by the disc of its own diameter (lo..hi over the image).
  void blurByLadder(cv::Mat& image, const cv::Mat& diameter_px, float lo, float hi);

  ThinLens lens_;
  int samples_per_binned_px_;
  double sample_pitch_m_;  ///< a sample's width on the sensor
  bool vignetting_;
  cv::Mat falloff_;  ///< cos⁴ of each sample's angle off the axis
  cv::Mat diameter_px_, binned_, binned_diameter_px_, sharp_, below_, above_;  ///< kept between frames
  std::vector<cv::Mat> kernels_;  ///< the ladder's discs, built as a frame first needs them
};

/// The ladder's k-th disc diameter in samples: 0 (none), then 1, √2, 2, 2√2, ...
double discDiameter_px(int k);
/// A disc's second moment along each axis, (d/4)², in samples².
double discSecondMoment_px2(double diameter_px);
/// A normalised disc of `diameter_px` samples: each tap the share of its square inside a disc
/// whose radius gives the kernel the disc's second moment.
cv::Mat discKernel(double diameter_px);

}  // namespace tunnelsim::sim
