#pragma once
// One description per options struct, used to read YAML (collecting every problem with
// file:line and key path, rejecting unknown keys with a "did you mean"), to write the resolved
// values back, and to describe every key with its default, its bounds and what it sets (the
// configuration reference, docs/configuration.md). A struct S is described by
// `void bind(Binder&, S&)`, each key's meaning given by `b.doc("...")` before it.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tunnelsim::sim {

struct ConfigIssue {
  std::string file;
  int line = 0;         ///< 1-based; 0 when unknown
  std::string key;      ///< dotted key path
  std::string message;
  std::string text() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

/// Allowed interval of a number; open ends exclude the bound.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Bounds positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Bounds between(double lo, double hi) { return {lo, hi}; }
  std::optional<std::string> violation(double v) const;
  /// "> 0", ">= 1", "[0, 1]"; "" when any number goes.
  std::string text() const;
};

/// One key as the description gives it.
struct KeyDoc {
  std::string path;           ///< dotted key path; a map's entries as <name>
  std::string kind;           ///< number, integer, true/false, string, name, [x, y, z], list, section, map
  std::string default_value;  ///< as `tunnelsim config` writes it ("" for a section or map)
  std::string allowed;        ///< the bounds or the names ("" when anything of its kind goes)
  std::string doc;            ///< what it sets
};

class Binder {
 public:
  /// Reads `node` (a map); problems go to `issues`.
  static Binder reader(YAML::Node node, std::string file, std::string path, std::vector<ConfigIssue>* issues);
  /// Writes values into `out`.
  static Binder writer(YAML::Node out);
  /// Describes every key it is shown (with the values bound as their defaults) into `docs`.
  static Binder describer(std::vector<KeyDoc>* docs, std::string path = "");

  bool reading() const { return issues_ != nullptr; }
  bool describing() const { return docs_ != nullptr; }
  /// What the next key sets (kept by a describer, ignored otherwise).
  Binder& doc(std::string text) {
    doc_ = std::move(text);
    return *this;
  }

  void field(const std::string& key, double& v, Bounds b = {});
  void field(const std::string& key, float& v, Bounds b = {});
  void field(const std::string& key, int& v, Bounds b = {});
  void field(const std::string& key, uint64_t& v);
  void field(const std::string& key, bool& v);
  void field(const std::string& key, std::string& v);
  void field(const std::string& key, Eigen::Vector3d& v);
  void field(const std::string& key, std::vector<Eigen::Vector3d>& v);
  void field(const std::string& key, std::vector<std::string>& v);

  template <class E>
  void choice(const std::string& key, E& v, const std::vector<std::pair<std::string, E>>& names);

  template <class S>
  void section(const std::string& key, S& s) {
    if (describing()) {
      describe(key, "section", "", "");
      Binder sub = describer(docs_, join(key));
      bind(sub, s);
      return;
    }
    if (!reading()) {
      out_[key] = written(s);
      return;
    }
    known_.insert(key);
    const YAML::Node child = node_[key];
    if (!child) return;
    if (!child.IsMap()) {
      issue(child, key, "expected a map of keys");
      return;
    }
    Binder sub = reader(child, file_, join(key), issues_);
    bind(sub, s);
    sub.finish();
  }

  /// A map of user-named entries (e.g. materials), each a struct S.
  template <class S>
  void map(const std::string& key, std::map<std::string, S>& m) {
    if (describing()) {
      describe(key, "map", "", "");
      S entry{};
      Binder sub = describer(docs_, join(key) + ".<name>");
      bind(sub, entry);
      return;
    }
    if (!reading()) {
      YAML::Node child(YAML::NodeType::Map);
      for (auto& [name, s] : m) child[name] = written(s);
      out_[key] = child;
      return;
    }
    known_.insert(key);
    const YAML::Node child = node_[key];
    if (!child) return;
    if (!child.IsMap()) {
      issue(child, key, "expected a map of named entries");
      return;
    }
    for (const auto& kv : child) {
      const std::string name = kv.first.as<std::string>();
      if (!kv.second.IsMap()) {
        issue(kv.second, key + "." + name, "expected a map of keys");
        continue;
      }
      Binder sub = reader(kv.second, file_, join(key) + "." + name, issues_);
      bind(sub, m[name]);  // an existing entry is overlaid, a new one starts from defaults
      sub.finish();
    }
  }

  /// A map from user names to strings (e.g. mesh material names).
  void stringMap(const std::string& key, std::map<std::string, std::string>& m);

  /// Reports keys of this map that no field asked for.
  void finish();
  /// Records a problem at a node of this map.
  void issue(const YAML::Node& at, const std::string& key, const std::string& message);
  /// The raw node of a key (reading only), marking it known.
  YAML::Node raw(const std::string& key);
  const std::string& file() const { return file_; }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  Binder() = default;
  /// A struct's values as a YAML map.
  template <class S>
  static YAML::Node written(S& s) {
    YAML::Node out(YAML::NodeType::Map);
    Binder w = writer(out);
    bind(w, s);
    return out;
  }
  template <class T>
  bool readScalar(const std::string& key, T& v, const char* expected);
  /// A value out: into the writer's map, or as the describer's record of the key.
  void write(const std::string& key, const YAML::Node& value, const std::string& kind,
             const std::string& allowed = "");
  void describe(const std::string& key, const std::string& kind, const std::string& default_value,
                const std::string& allowed);

  YAML::Node node_;
  YAML::Node out_;
  std::string file_, path_;
  std::vector<ConfigIssue>* issues_ = nullptr;
  std::vector<KeyDoc>* docs_ = nullptr;
  std::string doc_;  ///< what the next key sets
  std::set<std::string> known_;
};

template <class E>
void Binder::choice(const std::string& key, E& v, const std::vector<std::pair<std::string, E>>& names) {
  if (!reading()) {
    std::string list;
    for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + name;
    for (const auto& [name, value] : names)
      if (value == v) write(key, YAML::Node(name), "name", list);
    return;
  }
  std::string text;
  for (const auto& [name, value] : names)
    if (value == v) text = name;
  if (!readScalar(key, text, "a name")) return;
  for (const auto& [name, value] : names) {
    if (name == text) {
      v = value;
      return;
    }
  }
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + name;
  issue(node_[key], key, "expected one of " + list + ", got '" + text + "'");
}

/// Problems of a hand-parsed YAML file (batch, fit), each with its line, thrown together.
struct IssueList {
  std::string file;
  std::vector<ConfigIssue> issues;
  void add(const YAML::Node& at, const std::string& key, const std::string& message);
  /// Adds "unknown key" (with a did-you-mean) for each key of `map` not in `known`; `where` is
  /// the map's key path ("" at the top).
  void unknownKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& where);
};

/// Parses a YAML file; a missing file or a syntax error becomes a ConfigError with its line.
/// `what` names the file's role in the message ("batch file", "check suite").
YAML::Node loadYamlFile(const std::string& path, const std::string& what);

/// Runs a loader; a yaml-cpp exception escaping it (a node of another shape than the loader
/// expects: a list where a name belongs, a key that is itself a map, a scalar document) becomes
/// a ConfigError at that node's line, so bad input only ever ends as a ConfigError.
template <typename F>
auto reportingYamlShape(const std::string& path, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const YAML::Exception& e) {
    throw ConfigError({{path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "unexpected YAML here: " + e.msg}});
  }
}

/// Levenshtein distance, for "did you mean" hints.
int editDistance(const std::string& a, const std::string& b);

}  // namespace tunnelsim::sim
