#include "sim/camera_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tunnelsim::sim {
namespace {
constexpr double kPlanck = 6.62607015e-34;
constexpr double kLightSpeed = 299792458.0;
}  // namespace

CameraSensor::CameraSensor(CameraOptions options)
    : o_(options), exposure_s_(options.exposure_s), gain_(options.analog_gain) {
  // Image-plane irradiance of a Lambertian scene: E = π·L·τ / (4·N²) (on axis; at the 5.5° field
  // of view the cos⁴ fall-off is under 1 % and left out).
  const double irradiance_per_radiance = M_PI * o_.lens_transmission / (4 * o_.f_number * o_.f_number);
  const double pixel_area = std::pow(o_.pixel_pitch_um * 1e-6, 2);
  const double photon_energy = kPlanck * kLightSpeed / (o_.wavelength_nm * 1e-9);
  electrons_per_radiance_at_1s_ =
      irradiance_per_radiance * pixel_area / photon_energy * o_.quantum_efficiency;
  if (o_.auto_exposure.aec) exposure_s_ = std::min(exposure_s_, maxExposure_s());
}

double CameraSensor::maxExposure_s() const {
  return o_.auto_exposure.exposure_max_rows * o_.auto_exposure.row_time_us * 1e-6;
}

void CameraSensor::autoExpose(const cv::Mat& frame) {
  const AutoExposureOptions& a = o_.auto_exposure;
  if (!a.aec && !a.agc) return;
  const double target = a.brightness * 256.0 / 64.0;
  const double mean = std::max(cv::mean(frame)[0], 0.5);
  // A first-order loop in log brightness: each frame closes 1/lag of the error.
  const double step = std::pow(target / mean, 1.0 / std::max(a.lag_frames, 1.0));
  const double total = exposure_s_ * gain_ * step;
  // Exposure first (with AGC on it is chosen as if the gain were 1: the chip prefers low
  // gain), then the gain makes up what the exposure limit leaves.
  if (a.aec) exposure_s_ = std::clamp(total / (a.agc ? 1.0 : gain_), a.exposure_min_s, maxExposure_s());
  if (a.agc) gain_ = std::clamp(total / exposure_s_, 1.0, std::max(maxGain(), 1.0));
}

render::Intrinsics CameraSensor::nativeIntrinsics() const {
  return render::Intrinsics::centred(o_.window_px, o_.focal_length_mm * 1e3 / o_.pixel_pitch_um);
}

render::Intrinsics CameraSensor::renderIntrinsics() const {
  const int s = o_.render_samples_per_binned_px;
  return render::Intrinsics::centred(binnedSide() * s, binnedFocalPx() * s);
}

double CameraSensor::binnedFocalPx() const {
  return o_.focal_length_mm * 1e3 / (o_.binning * o_.pixel_pitch_um);
}

int64_t CameraSensor::framePeriod_us() const {
  return static_cast<int64_t>(std::llround(std::max(1e6 / o_.frame_rate_hz, exposure_s_ * 1e6)));
}

double CameraSensor::electronsPerRadiance() const { return electrons_per_radiance_at_1s_ * exposure_s_; }

double CameraSensor::expectedDn8(double radiance) const {
  const double e = std::min(radiance * electronsPerRadiance() + o_.dark_current_e_per_s * exposure_s_,
                            o_.full_well_e);
  const double full_scale = std::pow(2.0, o_.adc_bits) - 1;
  const double dn = std::min(std::round(e * o_.conversion_gain_dn_per_e * gain_), full_scale);
  return std::floor(dn / std::pow(2.0, o_.adc_bits - 8));
}

cv::Mat CameraSensor::capture(const cv::Mat& radiance, cv::RNG& rng) {
  const cv::Mat dn = digitise(radiance, rng);
  cv::Mat frame(dn.size(), CV_8U);
  const int drop_bits = o_.adc_bits - 8;
  for (int r = 0; r < frame.rows; ++r) {
    for (int c = 0; c < frame.cols; ++c) {
      frame.at<uint8_t>(r, c) = static_cast<uint8_t>(dn.at<int32_t>(r, c) >> drop_bits);
    }
  }
  autoExpose(frame);
  return frame;
}

cv::Mat CameraSensor::digitise(const cv::Mat& radiance, cv::RNG& rng) {
  const int side = binnedSide() * o_.render_samples_per_binned_px;
  CV_Assert(radiance.type() == CV_32F && radiance.rows == side && radiance.cols == side);
  // Mean electrons per native pixel (each rendered sample stands for the native pixels it
  // covers), clipped at the full well, then averaged 4×4 as the chip bins. Shot, dark and read noise are drawn after binning: the mean of 16 independent
  // Gaussians is one Gaussian of 1/16 their summed variance, so this is the per-pixel
  // distribution at a sixteenth of the random draws. A full well has no noise left, so saturated
  // pixels add none. (Poisson is Gaussian to within a few percent at the tens of electrons and
  // above seen here.) Native-size work goes into kept buffers: fresh 256 KiB temporaries would
  // cost more in page faults than the arithmetic.
  Scratch& k = scratch_;
  radiance.convertTo(k.unclipped, CV_32F, electronsPerRadiance(), o_.dark_current_e_per_s * exposure_s_);
  cv::min(k.unclipped, o_.full_well_e, k.mean);
  cv::add(k.mean, o_.read_noise_e * o_.read_noise_e, k.variance);
  cv::compare(k.unclipped, o_.full_well_e, k.saturated, cv::CMP_GE);
  k.variance.setTo(0.0, k.saturated);
  const cv::Size binned_size(binnedSide(), binnedSide());
  cv::Mat binned_mean, binned_variance, sigma;
  cv::resize(k.mean, binned_mean, binned_size, 0, 0, cv::INTER_AREA);
  cv::resize(k.variance, binned_variance, binned_size, 0, 0, cv::INTER_AREA);
  cv::sqrt(binned_variance / (double(o_.binning) * o_.binning), sigma);
  cv::Mat noise(binned_size, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  const cv::Mat binned = cv::min(cv::max(binned_mean + noise.mul(sigma), 0.0), o_.full_well_e);

  // The ADC (10 bits); capture() keeps the top 8 for the firmware's frame buffer.
  const double full_scale = std::pow(2.0, o_.adc_bits) - 1;
  cv::Mat dn = cv::min(binned * (o_.conversion_gain_dn_per_e * gain_), full_scale);
  cv::Mat dn_int;
  dn.convertTo(dn_int, CV_32S);  // rounds to nearest
  return dn_int;
}

}  // namespace tunnelsim::sim
