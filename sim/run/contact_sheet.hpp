#pragma once
// A picture of what the sensor sees: each surface under each lighting preset, the 64×64 frame
// the firmware works on beside the 256×256 view it was binned from, labelled with its quality.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/run/scenario.hpp"
#include "sim/module/px4flow.hpp"

namespace tunnelsim::sim {

struct SheetCell {
  std::string surface, lighting;
  cv::Mat frame;          ///< 8-bit 64×64, as the firmware gets it
  cv::Mat native_8bit;    ///< the 256×256 radiance at the same exposure and gain, without noise
  int quality = 0;        ///< compute_flow quality against the next frame (a PMW3901: its SQUAL)
  std::string quality_name = "quality";
  Px4FlowDetail tiles;    ///< and what each of its tiles did
  double exposure_s = 0, gain = 0;
};

/// What `compute_flow` makes of `first` (the scenario's view at t) and the next frame its camera
/// takes, with each tile's detail. Throws std::invalid_argument unless the frames are the
/// PX4Flow's 64×64.
FlowOutput flowToNextFrame(Scenario& scenario, const Scenario::SensorView& first, double t_s, Px4FlowDetail* detail);

/// Renders every surface × lighting preset of `base` at time t, after AEC/AGC settled for
/// `settle_frames` frames at that pose.
std::vector<SheetCell> sheetCells(const ScenarioConfig& base, double t_s, int settle_frames = 200);
/// Lays the cells out: a row per surface, a column per preset.
cv::Mat composeSheet(const std::vector<SheetCell>& cells);
/// The same layout, each cell its frame with its tiles drawn over it (drawTiles), labelled with
/// the counts of tiles featured and matched, the quality and the DN range stretched.
cv::Mat composeTileSheet(const std::vector<SheetCell>& cells);

/// The frame `scale` times over, stretched from its darkest pixel to its 99th percentile, in
/// colour, with what `compute_flow` made of it (`detail`, of the pair this frame begins): every
/// tile's centre 4×4, the only pixels its feature check reads, outlined in grey; a tile whose
/// match was accepted outlined in green with its integer vote drawn from its centre (× `scale`),
/// amber when it passed the check but not the value threshold.
cv::Mat drawTiles(const cv::Mat& frame, const Px4FlowDetail& detail, int scale = 8);

/// One labelled frame per batch run (from runs/<id>/frame.png), in a grid of `columns`.
struct LabelledFrame {
  std::string label;
  cv::Mat frame;
};
cv::Mat composeFrameGrid(const std::vector<LabelledFrame>& frames, int columns);

}  // namespace tunnelsim::sim
