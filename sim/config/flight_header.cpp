#include "sim/config/flight_header.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>

#include "sim/config/scenario_yaml.hpp"

namespace tunnelsim::sim {
namespace {

/// The C++ enumerator of a choice's YAML name, for the options that are enums.
const std::map<std::string, std::map<std::string, std::string>> kEnums = {
    {"axis", {{"norm", "estimator::FlowAxis::Norm"}, {"x", "estimator::FlowAxis::X"}, {"y", "estimator::FlowAxis::Y"}}},
    {"combine",
     {{"mean", "estimator::PredictionCombine::Mean"},
      {"median", "estimator::PredictionCombine::Median"},
      {"least_squares", "estimator::PredictionCombine::LeastSquares"}}},
    {"velocity",
     {{"read_interval", "estimator::PredictionVelocity::ReadInterval"},
      {"integration_timespan", "estimator::PredictionVelocity::IntegrationTimespan"}}},
};
/// Keys of MeasurementOptions: a section other than `standard` holds them in `.measurement`.
const std::set<std::string> kMeasurementKeys = {"axis", "range_scale", "range_offset_cm", "gyro_compensation"};
/// Sections the flight build flies (compare_velocity_readings is a host-side table choice).
const std::set<std::string> kFlown = {"standard", "prediction", "hold_last", "imu_prediction", "kalman"};

std::string cppValue(const std::string& key, const YAML::Node& v) {
  const auto e = kEnums.find(key);
  if (e != kEnums.end()) return e->second.at(v.Scalar());
  const std::string text = v.Scalar();
  if (text == "true" || text == "false") return text;
  if (text.find_first_of(".eE") != std::string::npos) return fmt::format("estimator::Real({:.17g})", v.as<double>());
  return text;
}

}  // namespace

std::string flightOptionsHeader(const estimator::EstimatorsOptions& options, const std::string& source) {
  std::string body;
  for (const auto& section : estimatorsYaml(options)) {
    const std::string name = section.first.as<std::string>();
    if (!kFlown.count(name)) continue;
    for (const auto& field : section.second) {
      const std::string key = field.first.as<std::string>();
      const std::string member = name != "standard" && kMeasurementKeys.count(key) ? "measurement." + key : key;
      body += fmt::format("  o.{}.{} = {};\n", name, member, cppValue(key, field.second));
    }
  }
  return fmt::format(
      "#pragma once\n"
      "// Written by `tunnelsim flight-options {}`: every estimator option the module flies.\n"
      "// Build the flight estimators with it: -DFLIGHT_OPTIONS_HEADER=<this file> (estimator/flight).\n"
      "#include \"flight_options.hpp\"\n\n"
      "namespace tunnelsim::flight {{\n\n"
      "constexpr FlightOptions makeFlightOptions() {{\n"
      "  FlightOptions o{{}};\n{}  return o;\n}}\n\n"
      "inline constexpr FlightOptions kFlightOptions = makeFlightOptions();\n\n"
      "}}  // namespace tunnelsim::flight\n",
      source, body);
}

}  // namespace tunnelsim::sim
