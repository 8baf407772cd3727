#include "sim/camera_sensor.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tunnelsim::sim {
namespace {
constexpr double kPlanck = 6.62607015e-34;
constexpr double kLightSpeed = 299792458.0;
}  // namespace

CameraSensor::CameraSensor(CameraOptions options) : o_(options) {
  // Image-plane irradiance of a Lambertian scene: E = π·L·τ / (4·N²) (on axis; at the 5.5° field
  // of view the cos⁴ fall-off is under 1 % and left out).
  const double irradiance_per_radiance = M_PI * o_.lens_transmission / (4 * o_.f_number * o_.f_number);
  const double pixel_area = std::pow(o_.pixel_pitch_um * 1e-6, 2);
  const double photon_energy = kPlanck * kLightSpeed / (o_.wavelength_nm * 1e-9);
  electrons_per_radiance_ =
      irradiance_per_radiance * pixel_area * o_.exposure_s / photon_energy * o_.quantum_efficiency;
}

render::Intrinsics CameraSensor::nativeIntrinsics() const {
  return render::Intrinsics::centred(o_.window_px, o_.focal_length_mm * 1e3 / o_.pixel_pitch_um);
}

double CameraSensor::binnedFocalPx() const {
  return o_.focal_length_mm * 1e3 / (o_.binning * o_.pixel_pitch_um);
}

int64_t CameraSensor::framePeriod_us() const {
  return static_cast<int64_t>(std::llround(1e6 / o_.frame_rate_hz));
}

double CameraSensor::electronsPerRadiance() const { return electrons_per_radiance_; }

double CameraSensor::expectedDn8(double radiance) const {
  const double e = std::min(radiance * electrons_per_radiance_ + o_.dark_current_e_per_s * o_.exposure_s,
                            o_.full_well_e);
  const double full_scale = std::pow(2.0, o_.adc_bits) - 1;
  const double dn = std::min(std::round(e * o_.conversion_gain_dn_per_e * o_.analog_gain), full_scale);
  return std::floor(dn / std::pow(2.0, o_.adc_bits - 8));
}

cv::Mat CameraSensor::capture(const cv::Mat& radiance, cv::RNG& rng) const {
  CV_Assert(radiance.type() == CV_32F && radiance.rows == o_.window_px && radiance.cols == o_.window_px);
  // Mean electrons, then shot + dark + read noise as one Gaussian of the summed variance
  // (Poisson is Gaussian to within a few percent at the tens of electrons and above seen here).
  cv::Mat mean_e = radiance * electrons_per_radiance_ + o_.dark_current_e_per_s * o_.exposure_s;
  cv::Mat sigma;
  cv::sqrt(cv::max(mean_e, 0.0) + o_.read_noise_e * o_.read_noise_e, sigma);
  cv::Mat noise(mean_e.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat electrons = mean_e + noise.mul(sigma);
  electrons = cv::min(cv::max(electrons, 0.0), o_.full_well_e);

  cv::Mat binned;
  cv::resize(electrons, binned, cv::Size(binnedSide(), binnedSide()), 0, 0, cv::INTER_AREA);

  // 10-bit ADC, then the top 8 bits go to the firmware's frame buffer.
  const double full_scale = std::pow(2.0, o_.adc_bits) - 1;
  cv::Mat dn = cv::min(binned * (o_.conversion_gain_dn_per_e * o_.analog_gain), full_scale);
  cv::Mat dn_int;
  dn.convertTo(dn_int, CV_32S);  // rounds to nearest
  cv::Mat frame(dn_int.size(), CV_8U);
  const int drop_bits = o_.adc_bits - 8;
  for (int r = 0; r < frame.rows; ++r) {
    for (int c = 0; c < frame.cols; ++c) {
      frame.at<uint8_t>(r, c) = static_cast<uint8_t>(dn_int.at<int32_t>(r, c) >> drop_bits);
    }
  }
  return frame;
}

}  // namespace tunnelsim::sim
