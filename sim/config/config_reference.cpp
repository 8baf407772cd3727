#include "sim/config/config_reference.hpp"

#include <fmt/format.h>

#include <map>
#include <vector>

#include "sim/config/keys.hpp"

namespace tunnelsim::sim {
namespace {

std::string cell(std::string text) {
  for (size_t at = 0; (at = text.find('|', at)) != std::string::npos; at += 2) text.replace(at, 1, "\\|");
  return text;
}

std::string parentOf(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

/// One table per section, in the order the description gives them: its keys with their
/// defaults, what they allow and what they set.
std::string tables(const std::vector<KeyDoc>& docs, const std::string& prefix) {
  std::vector<std::string> order{""};
  std::map<std::string, std::string> heading{{"", ""}}, rows;
  for (const KeyDoc& d : docs) {
    if (d.kind == "section" || d.kind == "map") {
      const std::string path = d.kind == "map" ? d.path + ".<name>" : d.path;
      order.push_back(path);
      heading[path] = d.doc;
      continue;
    }
    const std::string key = d.path.substr(d.path.rfind('.') + 1);
    rows[parentOf(d.path)] += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", key, d.kind, cell(d.default_value),
                                          cell(d.allowed), cell(d.doc));
  }
  std::string out;
  for (const std::string& section : order) {
    if (!rows.count(section)) continue;
    out += section.empty() ? "\n" : fmt::format("\n### `{}{}`\n\n", prefix, section);
    if (!heading[section].empty()) out += heading[section] + "\n\n";
    out += "| key | kind | default | allowed | what it sets |\n|---|---|---|---|---|\n" + rows[section];
  }
  return out;
}

}  // namespace

std::string configurationReference() {
  ScenarioConfig scenario;
  std::vector<KeyDoc> scenario_keys, scene_keys;
  Binder describe_scenario = Binder::describer(&scenario_keys);
  bind(describe_scenario, scenario);
  Binder describe_scene = Binder::describer(&scene_keys);
  bind(describe_scene, scenario.scene);
  return "# Configuration reference\n\n"
         "Every key a scenario and a scene take, with its default, what it allows and what it sets. This page is "
         "written by `tools/tunnelsim config --reference` from the description the loader reads with "
         "(`sim/config/*_keys.cpp`), and a test fails when it is stale. `tools/tunnelsim config SCENARIO.yaml` "
         "prints one scenario with every key resolved. A number's bounds are inclusive unless written with a "
         "parenthesis (`(0, inf]`, `> 0`). Where a key is missing, its default stands; an unknown key is an "
         "error, with the nearest known key as a suggestion.\n\n"
         "## Scenario (`configs/*.yaml`)\n\n"
         "`scene:` names a scene file (relative to the scenario), or is `{file: ..., <scene keys>}` to override "
         "that file's values, or a whole scene written inline (the keys under *Scene*, as `tunnelsim config` "
         "prints it).\n" +
         tables(scenario_keys, "") +
         "\n## Scene (`scenes/*.yaml`, or a scenario's `scene:`)\n\n"
         "Materials are named under `materials:` and given to the surfaces by name (`surfaces:`), or to a mesh's "
         "parts (`mesh.materials`). What each material key does to the image is in `docs/your_tunnel.md`.\n" +
         tables(scene_keys, "scene.");
}

}  // namespace tunnelsim::sim
