#pragma once
// The shader's 2-D value noise (render/shaders.hpp) on the CPU, for the statistics the
// renderer sets its uniforms from: patch thresholds and the speckle amplitude.

#include <cstdint>

namespace tunnelsim::render {

// Lattice layers of the patch and speckle fields (each octave k of a field uses layer + k):
// apart from the texture's (0..15) and the relief's (20..22), so the fields are independent.
inline constexpr uint32_t kWetLayer = 40, kWornLayer = 60, kSpeckleLayer = 80, kFoamLayer = 100;

/// One octave of the shader's value noise at p (lattice units), without its gradient.
double valueNoise(double px, double py, uint32_t layer);

/// The shader's two-octave patch field (unit σ) at surface point (u, v) for patches of `scale_m`,
/// as a point sees it (no footprint filtering): inside the patches where it exceeds their
/// threshold (patchThreshold).
double patchField(double u_m, double v_m, double scale_m, uint32_t layer);

/// The level of the shader's two-octave patch field (unit σ) that `share` of a surface lies
/// above: the field's own quantile from 2¹⁶ samples (value noise is not Gaussian).
double patchThreshold(double share, uint32_t layer);

/// σ of the mean of k×k point samples one lattice cell apart, over the σ of one sample: what
/// binning k×k render samples of a one-octave field leaves of its contrast (1/k if the samples
/// were independent; more, since neighbours share lattice values).
double binnedNoiseStdRatio(int k, uint32_t layer);

}  // namespace tunnelsim::render
