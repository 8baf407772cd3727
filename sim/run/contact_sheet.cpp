#include "sim/run/contact_sheet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sim/module/pmw3901.hpp"

namespace tunnelsim::sim {
namespace {

struct Named {
  const char* name;
  Facing facing;
};
const Named kSurfaces[] = {{"floor", Facing::Floor}, {"side wall", Facing::LeftWall}, {"ceiling", Facing::Ceiling}};

struct Preset {
  const char* name;
  LightingPreset preset;
};
const Preset kPresets[] = {{"no LEDs", LightingPreset::NoLeds},
                           {"LEDs", LightingPreset::Leds},
                           {"structured light", LightingPreset::StructuredLight},
                           {"LEDs + structured light", LightingPreset::LedsAndStructuredLight}};

constexpr int kPanel = 256;  // pixels per panel side
constexpr int kLabel = 40;   // label band height

/// A frame's darkest pixel and its 99th percentile: the range drawTiles stretches (a lone
/// saturated spot would set the scale otherwise).
std::pair<int, int> displayRange(const cv::Mat& frame) {
  std::vector<uint8_t> sorted(frame.begin<uint8_t>(), frame.end<uint8_t>());
  std::sort(sorted.begin(), sorted.end());
  return {sorted.front(), std::max(sorted.front() + 1, int(sorted[sorted.size() * 99 / 100]))};
}

}  // namespace

FlowOutput flowToNextFrame(Scenario& scenario, const Scenario::SensorView& first, double t_s, Px4FlowDetail* detail) {
  if (first.frame.rows != Px4FlowGeometry::kFrameSize || first.frame.cols != Px4FlowGeometry::kFrameSize) {
    throw std::invalid_argument(fmt::format("compute_flow reads the PX4Flow's {0}×{0} frames, not this sensor's {1}×{2}",
                                            Px4FlowGeometry::kFrameSize, first.frame.cols, first.frame.rows));
  }
  const double next_t = t_s + scenario.camera().framePeriod_us() * 1e-6;
  const Scenario::SensorView second = scenario.view(next_t);
  return px4flowComputeFlow(first.frame.ptr<uint8_t>(), second.frame.ptr<uint8_t>(), {},
                            uint32_t(next_t * 1e6 - t_s * 1e6), scenario.config().module.flow.px4flow, detail);
}

std::vector<SheetCell> sheetCells(const ScenarioConfig& base, double t_s, int settle_frames) {
  std::vector<SheetCell> cells;
  for (const Named& surface : kSurfaces) {
    for (const Preset& preset : kPresets) {
      ScenarioConfig c = base;
      c.trajectory.facing = surface.facing;
      c.module.lighting = preset.preset;
      Scenario scenario(c);
      SheetCell cell;
      cell.surface = surface.name;
      cell.lighting = preset.name;
      const Scenario::SensorView first = scenario.view(t_s, settle_frames);
      CameraSensor& camera = scenario.camera();
      cell.exposure_s = camera.exposure_s();
      cell.gain = camera.gain();
      cell.frame = first.frame;
      // The rendered view through the camera's own transfer (companding included), without noise.
      const cv::Mat& radiance = first.native.radiance;
      cell.native_8bit.create(radiance.size(), CV_8U);
      for (int y = 0; y < radiance.rows; ++y)
        for (int x = 0; x < radiance.cols; ++x)
          cell.native_8bit.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(camera.expectedDn8(radiance.at<float>(y, x)));
      if (c.module.flow.method == FlowMethodKind::Pmw3901) {
        // The chip's own surface quality: SQUAL, its features / 4 (compute_flow reads 64×64 only).
        cell.quality_name = "SQUAL";
        const int features = Pmw3901(c.module.flow.pmw3901).onFrame(first.frame, cell.exposure_s, 0, c.trajectory.standoff_m).features;
        cell.quality = std::min(255, features / 4);
      } else {
        cell.quality = flowToNextFrame(scenario, first, t_s, &cell.tiles).quality;
      }
      cells.push_back(cell);
    }
  }
  return cells;
}

cv::Mat composeSheet(const std::vector<SheetCell>& cells) {
  const int columns = std::size(kPresets);
  const int rows = static_cast<int>((cells.size() + columns - 1) / columns);
  const int cell_w = 2 * kPanel + 8, cell_h = kPanel + kLabel;
  cv::Mat sheet(rows * cell_h, columns * cell_w, CV_8U, cv::Scalar(255));
  for (size_t i = 0; i < cells.size(); ++i) {
    const SheetCell& c = cells[i];
    const int x = int(i % columns) * cell_w, y = int(i / columns) * cell_h;
    cv::Mat frame_big;
    cv::resize(c.frame, frame_big, cv::Size(kPanel, kPanel), 0, 0, cv::INTER_NEAREST);
    frame_big.copyTo(sheet(cv::Rect(x, y + kLabel, kPanel, kPanel)));
    // The rendered view at whatever resolution it was drawn (render_samples_per_binned_px).
    cv::Mat native_panel = sheet(cv::Rect(x + kPanel + 4, y + kLabel, kPanel, kPanel));
    cv::resize(c.native_8bit, native_panel, native_panel.size(), 0, 0, cv::INTER_NEAREST);
    const cv::Scalar ink(0);
    cv::putText(sheet, fmt::format("{} / {}", c.surface, c.lighting), {x + 4, y + 16},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(sheet, fmt::format("{} {}   exposure {:.2f} ms  gain {:.2f}", c.quality_name, c.quality, c.exposure_s * 1e3, c.gain),
                {x + 4, y + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  return sheet;
}

cv::Mat composeTileSheet(const std::vector<SheetCell>& cells) {
  const int columns = std::size(kPresets);
  const int rows = static_cast<int>((cells.size() + columns - 1) / columns);
  const int cell_w = kPanel + 8, cell_h = kPanel + kLabel;
  cv::Mat sheet(rows * cell_h, columns * cell_w, CV_8UC3, cv::Scalar::all(255));
  for (size_t i = 0; i < cells.size(); ++i) {
    const SheetCell& c = cells[i];
    const int x = int(i % columns) * cell_w, y = int(i / columns) * cell_h;
    drawTiles(c.frame, c.tiles, kPanel / c.frame.cols).copyTo(sheet(cv::Rect(x, y + kLabel, kPanel, kPanel)));
    const cv::Scalar ink = cv::Scalar::all(0);
    cv::putText(sheet, fmt::format("{} / {}", c.surface, c.lighting), {x + 4, y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                ink, 1, cv::LINE_AA);
    const auto [lo, hi] = displayRange(c.frame);
    cv::putText(sheet, fmt::format("featured {} matched {} q {} DN {}-{}", c.tiles.featuredCount(),
                                   c.tiles.meancount, c.quality, lo, hi),
                {x + 4, y + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.36, ink, 1, cv::LINE_AA);
  }
  return sheet;
}

cv::Mat drawTiles(const cv::Mat& frame, const Px4FlowDetail& detail, int scale) {
  CV_Assert(frame.type() == CV_8U && scale >= 1);
  const auto [lo, hi] = displayRange(frame);  // a dark frame's dots and texture show
  cv::Mat stretched, big, out;
  frame.convertTo(stretched, CV_8U, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
  cv::resize(stretched, big, frame.size() * scale, 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(big, out, cv::COLOR_GRAY2BGR);
  const cv::Scalar grey(160, 160, 160), green(0, 200, 0), amber(0, 170, 255);
  constexpr int kTile = Px4FlowGeometry::kTileSize, kWindow = 4, kWindowOffset = 2;
  for (const Px4FlowTile& t : detail.tiles) {
    const cv::Point corner(t.x * scale, t.y * scale);
    const cv::Point window = corner + cv::Point(kWindowOffset, kWindowOffset) * scale;
    cv::rectangle(out, cv::Rect(window, cv::Size(kWindow, kWindow) * scale), grey, 1);
    if (!t.featured) continue;
    cv::rectangle(out, cv::Rect(corner, cv::Size(kTile, kTile) * scale), t.accepted ? green : amber, 1);
    if (!t.accepted) continue;
    const cv::Point centre = corner + cv::Point(kTile, kTile) * scale / 2;
    cv::arrowedLine(out, centre, centre + cv::Point(t.dx, t.dy) * scale, green, 1, cv::LINE_AA, 0, 0.2);
  }
  return out;
}

cv::Mat composeFrameGrid(const std::vector<LabelledFrame>& frames, int columns) {
  const int side = 192, label = 34, cell_w = side + 8;
  columns = std::max(1, std::min<int>(columns, int(frames.size())));
  const int rows = (int(frames.size()) + columns - 1) / columns;
  cv::Mat sheet(std::max(rows, 1) * (side + label), columns * cell_w, CV_8U, cv::Scalar(255));
  for (size_t i = 0; i < frames.size(); ++i) {
    const int x = int(i % columns) * cell_w, y = int(i / columns) * (side + label);
    if (!frames[i].frame.empty()) {
      cv::Mat big;
      cv::resize(frames[i].frame, big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
      big.copyTo(sheet(cv::Rect(x, y + label, side, side)));
    }
    // Labels may be long: two lines of at most ~30 characters.
    const std::string& text = frames[i].label;
    cv::putText(sheet, text.substr(0, 30), {x + 2, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0), 1, cv::LINE_AA);
    if (text.size() > 30) {
      cv::putText(sheet, text.substr(30, 30), {x + 2, y + 29}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0), 1, cv::LINE_AA);
    }
  }
  return sheet;
}

}  // namespace tunnelsim::sim
