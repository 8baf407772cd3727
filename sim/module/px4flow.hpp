#pragma once
// The PX4Flow firmware's block-matching flow (`compute_flow` in PX4/Flow src/modules/flow/flow.c),
// reproduced to the integer: same tile grid, feature test, SAD search with its tie-breaking,
// truncating half-pixel refinement, mean and quality steps.

#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "sim/module/flow_method.hpp"

namespace tunnelsim::sim {

struct Px4FlowOptions {
  int search_size = 8;           ///< BFLOW_MAX_PIX: integer search range ±S
  int feature_threshold = 40;    ///< BFLOW_F_THLD: minimum compute_diff of a tile
  int value_threshold = 5000;    ///< BFLOW_V_THLD: a tile's best SAD must be below it
  bool gyro_compensation = false;          ///< BFLOW_GYRO_COM
  float gyro_compensation_threshold = 0.01f;  ///< GYRO_COMP_THR, rad/s
  float focal_length_mm = 16.0f;           ///< LENS_FOCAL_LEN
  /// The firmware reads the gyro at the top of its main loop, before it waits for the next
  /// frame: this long after the previous frame arrived (compute_flow, the integral, the I2C
  /// buffer). An estimate: under one 400 Hz frame period, since the firmware keeps 400 Hz.
  int gyro_read_after_frame_us = 1500;
};

/// LENS_FOCAL_LEN in binned pixels (4 × 6 µm), as the firmware build computes `f / (4 · 6) · 1000`:
/// one multiply by the float nearest 1000/24 (its compiler folds the divide and the multiply).
float px4flowFocalLengthPx(float focal_length_mm);

/// The firmware's frame geometry: 64×64 frames, 8×8 tiles on a 5×5 grid.
struct Px4FlowGeometry {
  static constexpr int kFrameSize = 64;
  static constexpr int kTileSize = 8;
  static constexpr int kNumBlocks = 5;
};

/// Per-tile detail of one compute_flow call, for tests and pictures.
struct Px4FlowTile {
  int x = 0, y = 0;          ///< tile's top-left corner
  uint32_t diff = 0;         ///< compute_diff feature value
  bool featured = false;     ///< diff >= feature threshold
  uint32_t sad = 0;          ///< best integer SAD (if featured)
  bool accepted = false;     ///< sad < value threshold
  int dx = 0, dy = 0;        ///< integer shift
  int subpixel_dir = 8;      ///< 0..7, 8 = none
};

struct Px4FlowDetail {
  std::array<Px4FlowTile, 25> tiles;
  int meancount = 0;  ///< the accepted tiles
  /// The tiles that passed the feature check.
  int featuredCount() const {
    return int(std::count_if(tiles.begin(), tiles.end(), [](const Px4FlowTile& t) { return t.featured; }));
  }
};

/// compute_diff: 24 absolute neighbour differences on the tile's centre 4×4 pixels.
uint32_t px4flowComputeDiff(const uint8_t* image, int x, int y, int row_size);

/// How the SADs are computed. The firmware's __USAD8/__USADA8 are what x86's PSADBW and
/// MPSADBW compute, so the SIMD kernel gives the scalar one's results bit for bit (tested on
/// every kind of frame pair); the scalar kernel is the portable fallback and the test oracle.
enum class Px4FlowKernel {
  Best,    ///< the fastest this CPU runs (chosen once, at run time)
  Scalar,  ///< plain C++, the firmware's loops as written
  Avx2,    ///< MPSADBW over 16 shifts at a time (needs AVX2 and search_size <= 8)
};
/// The kernel Best stands for on this CPU with these options.
Px4FlowKernel px4flowResolveKernel(Px4FlowKernel kernel, const Px4FlowOptions& options);
const char* px4flowKernelName(Px4FlowKernel kernel);

/// One compute_flow call on two 64×64 8-bit frames (image1 = previous, image2 = current);
/// `gyro` in the flow's axes, `dt_us` the camera's interval between the two images.
FlowOutput px4flowComputeFlow(const uint8_t* image1, const uint8_t* image2, const GyroRates& gyro,
                              uint32_t dt_us, const Px4FlowOptions& options,
                              Px4FlowDetail* detail = nullptr, Px4FlowKernel kernel = Px4FlowKernel::Best);

/// The firmware method behind the per-frame interface.
class Px4Flow final : public FlowMethod {
 public:
  explicit Px4Flow(Px4FlowOptions options) : options_(options) {}
  FlowOutput process(const cv::Mat& frame, const GyroRates& gyro, uint32_t dt_us) override;

 private:
  Px4FlowOptions options_;
  cv::Mat previous_, current_;  ///< kept buffers, swapped each frame
};

}  // namespace tunnelsim::sim
