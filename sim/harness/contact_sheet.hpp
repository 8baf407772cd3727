#pragma once
// A picture of what the sensor sees: each surface under each lighting preset, the 64×64 frame
// the firmware works on beside the 256×256 view it was binned from, labelled with its quality.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/harness/scenario.hpp"

namespace tunnelsim::sim {

struct SheetCell {
  std::string surface, lighting;
  cv::Mat frame;          ///< 8-bit 64×64, as the firmware gets it
  cv::Mat native_8bit;    ///< the 256×256 radiance at the same exposure and gain, without noise
  int quality = 0;        ///< compute_flow quality against the next frame
  double exposure_s = 0, gain = 0;
};

/// Renders every surface × lighting preset of `base` at time t, after AEC/AGC settled for
/// `settle_frames` frames at that pose.
std::vector<SheetCell> sheetCells(const ScenarioConfig& base, double t_s, int settle_frames = 200);
/// Lays the cells out: a row per surface, a column per preset.
cv::Mat composeSheet(const std::vector<SheetCell>& cells);

/// One labelled frame per batch run (from runs/<id>/frame.png), in a grid of `columns`.
struct LabelledFrame {
  std::string label;
  cv::Mat frame;
};
cv::Mat composeFrameGrid(const std::vector<LabelledFrame>& frames, int columns);

}  // namespace tunnelsim::sim
