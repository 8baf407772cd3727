#pragma once
// PixArt's PMW3901 optical-flow chip, as a behaviour model: its 35×35 array behind its own
// 42° lens, its motion counts, surface quality (SQUAL), raw pixel statistics and shutter, read
// as a motion burst. Its algorithm is not public. What is documented (datasheet, PX4's and the
// Crazyflie's drivers) is kept; the rest is an assumption, named in each option's doc and in
// docs/module_design.md.

#include <cstdint>
#include <opencv2/core.hpp>

#include "estimator/readout.hpp"
#include "sim/module/camera_sensor.hpp"

namespace tunnelsim::sim {

struct Pmw3901Options {
  // Its camera: 35×35 pixels across 42° (datasheet); the rest of it is assumed.
  double pixel_pitch_um = 30.0;      ///< the array's size is not public (assumed)
  double f_number = 2.0;             ///< assumed
  double frame_rate_hz = 126.0;      ///< assumed: its successor PAA3905's rate in bright and low light
  double max_shutter_s = 0.02;       ///< assumed: the PAA3905 stretches to 50 frames per second in the dark
  double quantum_efficiency = 0.5;   ///< assumed
  double full_well_e = 100000.0;     ///< assumed, for a 30 µm pixel
  double read_noise_e = 40.0;        ///< assumed
  /// Motion counts per radian of image motion: PX4's driver divides by 500 to get radians.
  double counts_per_rad = 500.0;
  /// Largest image motion it tracks, rad/s (datasheet: 7.4): a frame that moved farther is lost.
  double max_rate_rad_s = 7.4;
  /// Nearest surface it measures (datasheet's working range: 80 mm to infinity): nearer, no motion.
  double min_range_m = 0.08;
  /// Image shifts it searches, ± pixels per frame (an assumption; 7.4 rad/s at 126 frames per
  /// second is 2.7 pixels).
  int search_px = 3;
  /// A pixel is a feature when the sum of its steps to the right and down neighbours is at
  /// least this many 8-bit DN (an assumption).
  int feature_threshold_dn = 16;
  /// Below this SQUAL the chip reports no motion for the frame (an assumption, after the rule
  /// its successors' datasheets give).
  int squal_min = 25;
  /// The shutter register counts this clock (an assumption: its unit is not public).
  double shutter_clock_hz = 1e6;
};

/// The chip's camera: its 35-pixel window of `pixel_pitch_um` behind a lens of 42° across
/// (focal length 17.5 px / tan 21°), exposure control without gain, the frame stretched up to
/// `max_shutter_s`; how it is drawn (`render`'s surface cache and motion blur) carries over.
CameraOptions pmw3901Camera(const Pmw3901Options& chip, const CameraOptions& render = {});
/// Its focal length in pixels.
double pmw3901FocalPx(const Pmw3901Options& chip);

/// One frame's measurement, before it is summed into the motion registers.
struct Pmw3901Frame {
  double dx_px = 0, dy_px = 0;  ///< image motion since the previous frame
  int features = 0;
  bool tracked = false;         ///< motion counted: a previous frame, within range, SQUAL and rate
};

class Pmw3901 {
 public:
  explicit Pmw3901(Pmw3901Options options);

  /// One frame: `exposure_s` the shutter it was taken with, `dt_s` since the previous frame,
  /// `range_m` the surface's distance along the axis.
  Pmw3901Frame onFrame(const cv::Mat& frame, double exposure_s, double dt_s, double range_m);
  /// Register 0x16: the counts summed since the previous burst (cleared by this read), the last
  /// frame's SQUAL, pixel statistics and shutter.
  estimator::MotionBurst readBurst();
  const Pmw3901Options& options() const { return o_; }

 private:
  /// The image shift that best maps the reference frame onto `frame`: the best whole shift of
  /// the search, refined to a sub-pixel; false at the search's edge or without texture.
  bool match(const cv::Mat& frame, double& dx_px, double& dy_px) const;
  Pmw3901Options o_;
  double focal_px_, counts_per_px_;
  cv::Mat reference_;             ///< the frame shifts are measured from
  double counted_x_px_ = 0, counted_y_px_ = 0;  ///< of the reference's shift, what is counted
  double sum_x_ = 0, sum_y_ = 0;  ///< counts since the last burst, with their fractions
  bool moved_ = false;
  estimator::MotionBurst last_;   ///< the last frame's statistics
};

/// Features of an 8-bit frame: pixels whose steps right and down sum to `threshold_dn` or more.
int countFeatures(const cv::Mat& frame, int threshold_dn);

}  // namespace tunnelsim::sim
