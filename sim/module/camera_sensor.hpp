#pragma once
// MT9V034 as the PX4Flow runs it: a 256×256 window of 6 µm pixels behind a 16 mm lens, photon
// and read noise (EMVA 1288), full-well saturation, 4×4 binning, 10-bit ADC, 8-bit frame.

#include <opencv2/core.hpp>

#include "render/intrinsics.hpp"

namespace tunnelsim::sim {

/// The MT9V034's on-chip auto exposure (AEC) and gain (AGC), as the PX4Flow configures it.
struct AutoExposureOptions {
  bool aec = true;                   ///< AEC: adjust the exposure time (firmware default on)
  bool agc = true;                   ///< AGC: adjust the analog gain once exposure is at a limit
  int brightness = 20;               ///< BRIGHT: target mean, in 64ths of full scale (20 → 80/255)
  int exposure_max_rows = 500;       ///< EXPOSURE_MAX, in row times
  double row_time_us = 19.0;         ///< one row: 2.5 ms frame / ~130 binned rows with blanking
  double exposure_min_s = 20e-6;     ///< shortest exposure
  // Exposure may outlast the nominal frame: the chip then stretches the frame (the PX4Flow's
  // frame rate drops in the dark), see CameraSensor::framePeriod_us().
  int gain_max = 16;                 ///< GAIN_MAX, in 16ths (the chip's register unit): 16 = 1×
  double lag_frames = 4.0;           ///< the loop closes 1/lag of the (log) error per frame
};

enum class MotionBlurMethod { Image, Renders };

struct CameraOptions {
  double focal_length_mm = 16.0;       ///< M12 lens of the PX4Flow
  double pixel_pitch_um = 6.0;         ///< MT9V034 native pixel
  int window_px = 256;                 ///< centred read-out window, native pixels
  int binning = 4;                     ///< row and column binning
  /// Rendered samples per binned pixel along each axis: `binning` (default) draws every native
  /// pixel; 2 draws one sample per 2×2 native pixels (a quarter of the shading work, for
  /// batches: the texture is band-limited to the sample's footprint either way).
  int render_samples_per_binned_px = 4;
  /// Draw the surfaces from a surface cache (render/surface_cache.hpp): each material's noise
  /// baked in its own coordinates as the view passes (flat or curved, square on or oblique;
  /// moving water in its own frame), each sample the mean of its footprint. With one sample per
  /// binned pixel, what keeps the fine texture at a quarter of the shading.
  bool surface_cache = false;
  double frame_rate_hz = 400.0;        ///< camera frames per second
  double exposure_s = 0.001;           ///< integration time (fixed, or AEC's starting value)
  double analog_gain = 1.0;            ///< multiplies the conversion gain (fixed, or AGC's start)
  double f_number = 1.4;               ///< lens aperture
  double focus_m = 0.0;                ///< focus distance (sim/module/lens.hpp); 0: all in focus
  bool natural_vignetting = false;     ///< cos⁴ fall-off off the axis (sim/module/lens.hpp)
  double lens_transmission = 0.9;      ///< fraction of light through the lens and IR filter
  double quantum_efficiency = 0.4;     ///< electrons per photon at the wavelength below
  double wavelength_nm = 550.0;        ///< effective wavelength (the sensor is monochrome)
  double full_well_e = 20000.0;        ///< saturation capacity per native pixel
  double read_noise_e = 20.0;          ///< temporal dark noise σ per native pixel
  double dark_current_e_per_s = 50.0;  ///< per native pixel
  double conversion_gain_dn_per_e = 0.0512;  ///< 10-bit DN per e⁻ at gain 1: full well fills the ADC
  int adc_bits = 10;                   ///< ADC output resolution; the firmware keeps the top 8 bits
  /// The ADC digitises at 12 bits and compands the code into the 10-bit output (R0x1C = 3, which
  /// the PX4Flow firmware writes: "12 bit adc for low light"): dark signals at 4× the linear
  /// 10-bit resolution, bright ones compressed (adcCompand). Needs adc_bits 10.
  bool adc_companding = false;
  /// image: one render at mid-exposure blurred along the image motion (fast); renders: one
  /// render per sub-exposure (the reference: also right for what moves with the module, such
  /// as an LED's highlight).
  MotionBlurMethod motion_blur = MotionBlurMethod::Image;
  double motion_blur_px_per_sample = 2.0;  ///< renders: one per this much image motion (native px)
  int motion_blur_max_samples = 16;     ///< at most this many renders per frame (1: no motion blur, either method)
  AutoExposureOptions auto_exposure;   ///< on-chip exposure and gain control
};

/// The MT9V034's 12- to 10-bit companding: four segments of 256 output codes each, taking 12-bit
/// codes one, two, four and eight to a step (0–255, 256–767, 768–1791, 1792–3839; above, 1023).
/// The datasheet's own description ("12-bit resolution companded for 10 bits for small signals")
/// is what the sources at hand confirm; these break-points are the MT9V0xx family's A-law-like
/// curve as recalled, to be checked against the datasheet's companding chart.
int adcCompand(int code12);

class CameraSensor {
 public:
  explicit CameraSensor(CameraOptions options);

  const CameraOptions& options() const { return o_; }
  /// Intrinsics of the native window.
  render::Intrinsics nativeIntrinsics() const;
  /// Intrinsics of the image the renderer draws: the native window at
  /// render_samples_per_binned_px / binning of its resolution.
  render::Intrinsics renderIntrinsics() const;
  /// Focal length in binned pixels (16 mm / 24 µm = 666.67 px), as the firmware computes it.
  double binnedFocalPx() const;
  int binnedSide() const { return o_.window_px / o_.binning; }
  /// Time from this frame to the next: the nominal period, stretched when the exposure in
  /// force is longer.
  int64_t framePeriod_us() const;

  /// Mean signal electrons per native pixel per unit of scene radiance (W·m⁻²·sr⁻¹), at the
  /// current exposure.
  double electronsPerRadiance() const;
  /// Exposure and gain now in force (they change under AEC/AGC after each frame).
  double exposure_s() const { return exposure_s_; }
  double gain() const { return gain_; }
  /// Longest exposure: EXPOSURE_MAX rows.
  double maxExposure_s() const;
  double maxGain() const { return o_.auto_exposure.gain_max / 16.0; }
  /// Mean 8-bit value for a uniform radiance, without noise (for tests and exposure tools).
  double expectedDn8(double radiance) const;
  /// The ADC's output code for a pixel's mean electrons (no noise): linear at adc_bits, or
  /// 12-bit companded into 10 (adc_companding). The firmware's 8 bits are its top bits.
  int adcCode(double electrons) const;
  /// Exposes, bins and digitises a radiance image drawn with renderIntrinsics() into the 8-bit frame, then
  /// lets AEC/AGC react to it for the next frame.
  cv::Mat capture(const cv::Mat& radiance, cv::RNG& rng);
  /// The same into `frame`, reusing it when it is already 64×64 8-bit (no allocation).
  void capture(const cv::Mat& radiance, cv::RNG& rng, cv::Mat& frame);
  /// The binned image at the ADC's resolution (CV_32S), before the firmware drops low bits;
  /// exposure control does not react to it.
  cv::Mat digitise(const cv::Mat& radiance, cv::RNG& rng);

 private:
  /// Binned-resolution working images, kept between frames.
  struct Scratch {
    cv::Mat noise, dn;
  };
  /// One pass over the samples: expose, clip, bin, add noise, digitise into scratch_.dn.
  void digitiseInto(const cv::Mat& radiance, cv::RNG& rng);
  void autoExpose(const cv::Mat& frame);
  /// ADC codes per electron at the current gain, and the top code, at the ADC's own resolution.
  struct AdcScale {
    double dn_per_e, full_scale;
  };
  AdcScale adcScale() const;
  CameraOptions o_;
  double electrons_per_radiance_at_1s_;  // per second of exposure
  double exposure_s_, gain_;
  Scratch scratch_;
};

}  // namespace tunnelsim::sim
