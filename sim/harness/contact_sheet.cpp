#include "sim/harness/contact_sheet.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "sim/module/px4flow.hpp"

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

}  // namespace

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
      const double next_t = t_s + camera.framePeriod_us() * 1e-6;
      const Scenario::SensorView second = scenario.view(next_t);
      cell.frame = first.frame;
      // The rendered view through the camera's own transfer (companding included), without noise.
      const cv::Mat& radiance = first.native.radiance;
      cell.native_8bit.create(radiance.size(), CV_8U);
      for (int y = 0; y < radiance.rows; ++y)
        for (int x = 0; x < radiance.cols; ++x)
          cell.native_8bit.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(camera.expectedDn8(radiance.at<float>(y, x)));
      cell.quality = px4flowComputeFlow(first.frame.ptr<uint8_t>(), second.frame.ptr<uint8_t>(), {},
                                        uint32_t(next_t * 1e6 - t_s * 1e6), c.module.flow.px4flow)
                         .quality;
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
    cv::putText(sheet, fmt::format("quality {}   exposure {:.2f} ms  gain {:.2f}", c.quality, c.exposure_s * 1e3, c.gain),
                {x + 4, y + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  return sheet;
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
