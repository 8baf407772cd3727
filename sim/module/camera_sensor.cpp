#include "sim/module/camera_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/random.hpp"

namespace tunnelsim::sim {
namespace {
constexpr double kPlanck = 6.62607015e-34;
constexpr double kLightSpeed = 299792458.0;
}  // namespace

CameraSensor::CameraSensor(CameraOptions options)
    : o_(options), exposure_s_(options.exposure_s), gain_(options.analog_gain) {
  // Image-plane irradiance of a Lambertian scene: E = π·L·τ / (4·N²) on the axis; its cos⁴
  // fall-off off the axis is the lens's (sim/module/lens.hpp, natural_vignetting).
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

int adcCompand(int code12) {
  if (code12 < 256) return code12;
  if (code12 < 768) return 256 + (code12 - 256) / 2;
  if (code12 < 1792) return 512 + (code12 - 768) / 4;
  return std::min(768 + (code12 - 1792) / 8, 1023);
}

CameraSensor::AdcScale CameraSensor::adcScale() const {
  // Companding digitises the same full scale at 12 bits: four codes for each 10-bit one.
  if (o_.adc_companding) return {4.0 * o_.conversion_gain_dn_per_e * gain_, 4095.0};
  return {o_.conversion_gain_dn_per_e * gain_, std::pow(2.0, o_.adc_bits) - 1};
}

int CameraSensor::adcCode(double electrons) const {
  const AdcScale adc = adcScale();
  const double e = std::clamp(electrons, 0.0, o_.full_well_e);
  const int code = int(std::min(std::round(e * adc.dn_per_e), adc.full_scale));
  return o_.adc_companding ? adcCompand(code) : code;
}

double CameraSensor::expectedDn8(double radiance) const {
  const double e = radiance * electronsPerRadiance() + o_.dark_current_e_per_s * exposure_s_;
  return std::floor(adcCode(e) / std::pow(2.0, o_.adc_bits - 8));
}

cv::Mat CameraSensor::capture(const cv::Mat& radiance, cv::RNG& rng) {
  cv::Mat frame;
  capture(radiance, rng, frame);
  return frame;
}

void CameraSensor::capture(const cv::Mat& radiance, cv::RNG& rng, cv::Mat& frame) {
  digitiseInto(radiance, rng);
  frame.create(binnedSide(), binnedSide(), CV_8U);
  const int drop_bits = o_.adc_bits - 8;
  const int32_t* dn = scratch_.dn.ptr<int32_t>();
  uint8_t* out = frame.ptr<uint8_t>();
  for (int i = 0; i < frame.rows * frame.cols; ++i) out[i] = static_cast<uint8_t>(dn[i] >> drop_bits);
  autoExpose(frame);
}

cv::Mat CameraSensor::digitise(const cv::Mat& radiance, cv::RNG& rng) {
  digitiseInto(radiance, rng);
  return scratch_.dn.clone();
}

void CameraSensor::digitiseInto(const cv::Mat& radiance, cv::RNG& rng) {
  const int samples = o_.render_samples_per_binned_px;
  const int side = binnedSide() * samples;
  CV_Assert(radiance.type() == CV_32F && radiance.rows == side && radiance.cols == side && radiance.isContinuous());
  // Mean electrons per native pixel (each rendered sample stands for the native pixels it
  // covers), clipped at the full well, then averaged over the binned pixel as the chip bins.
  // Shot, dark and read noise are drawn after binning: the mean of 16 independent Gaussians is
  // one Gaussian of 1/16 their summed variance, so this is the per-pixel distribution at a
  // sixteenth of the random draws. A full well has no noise left, so saturated pixels add
  // none. (Poisson is Gaussian to within a few percent at the tens of electrons and above seen
  // here.) One pass, kept buffers: no image is allocated from frame to frame.
  const int binned = binnedSide();
  Scratch& k = scratch_;
  k.noise.create(binned, binned, CV_32F);
  k.dn.create(binned, binned, CV_32S);
  NormalTable::instance().fill(k.noise.ptr<float>(), binned * binned, [&] { return unsigned(rng); });
  const float gain_e = float(electronsPerRadiance());
  const float dark_e = float(o_.dark_current_e_per_s * exposure_s_);
  const float full_well = float(o_.full_well_e);
  const float read_var = float(o_.read_noise_e * o_.read_noise_e);
  const float per_sample = 1.0f / float(samples * samples);
  const float per_native = 1.0f / float(o_.binning * o_.binning);
  const AdcScale adc = adcScale();
  const float dn_per_e = float(adc.dn_per_e), full_scale = float(adc.full_scale);
  const bool companding = o_.adc_companding;  // a local: the loop's stores cannot alias it
  const float* noise = k.noise.ptr<float>();
  int32_t* dn = k.dn.ptr<int32_t>();
  // A rendered sample's electrons, clipped at the full well, and the shot + read variance they
  // add (none once the well is full).
  const auto collect = [&](float radiance_sample, float& mean, float& variance) {
    const float e = radiance_sample * gain_e + dark_e;
    const float clipped = std::min(e, full_well);
    mean += clipped;
    variance += e >= full_well ? 0.0f : clipped + read_var;
  };
  // What a binned pixel of mean `mean` electrons (and that variance) reads.
  const auto digitise = [&](int i, float mean, float variance) {
    const float sigma = std::sqrt(variance * per_sample * per_native);
    const float electrons = std::clamp(mean + noise[i] * sigma, 0.0f, full_well);
    const int code = int(std::lrint(std::min(electrons * dn_per_e, full_scale)));  // the ADC rounds to nearest
    dn[i] = companding ? adcCompand(code) : code;
  };
  if (samples == 1) {  // the batch's case: one straight pass, without the loops over samples
    const float* r = radiance.ptr<float>();
    for (int i = 0; i < binned * binned; ++i) {
      float mean = 0, variance = 0;
      collect(r[i], mean, variance);
      digitise(i, mean * per_sample, variance);
    }
    return;
  }
  for (int by = 0; by < binned; ++by) {
    for (int bx = 0; bx < binned; ++bx) {
      float mean = 0, variance = 0;
      for (int sy = 0; sy < samples; ++sy) {
        const float* row = radiance.ptr<float>(by * samples + sy) + bx * samples;
        for (int sx = 0; sx < samples; ++sx) collect(row[sx], mean, variance);
      }
      digitise(by * binned + bx, mean * per_sample, variance);
    }
  }
}

}  // namespace tunnelsim::sim
