#include "sim/config/binder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace tunnelsim::sim {

std::string ConfigIssue::text() const {
  const std::string where = line > 0 ? fmt::format("{}:{}", file, line) : file;
  return key.empty() ? fmt::format("{}: {}", where, message)
                     : fmt::format("{}: {}: {}", where, key, message);
}

namespace {
std::string joinIssues(const std::vector<ConfigIssue>& issues) {
  std::string all;
  for (const ConfigIssue& i : issues) all += (all.empty() ? "" : "\n") + i.text();
  return all;
}
std::string number(double v) { return fmt::format("{}", v); }
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(joinIssues(issues)), issues_(std::move(issues)) {}

std::optional<std::string> Bounds::violation(double v) const {
  if (!std::isfinite(v)) return "expected a finite number";
  const bool low = lo_open ? v <= lo : v < lo;
  const bool high = hi_open ? v >= hi : v > hi;
  if (!low && !high) return std::nullopt;
  std::string range;
  if (std::isinf(hi)) range = fmt::format("{} {}", lo_open ? ">" : ">=", number(lo));
  else if (std::isinf(lo)) range = fmt::format("{} {}", hi_open ? "<" : "<=", number(hi));
  else range = fmt::format("in [{}, {}]", number(lo), number(hi));
  return fmt::format("expected a number {}, got {}", range, number(v));
}

std::string Bounds::text() const {
  if (std::isinf(lo) && std::isinf(hi)) return "";
  if (std::isinf(hi)) return fmt::format("{} {}", lo_open ? ">" : ">=", number(lo));
  if (std::isinf(lo)) return fmt::format("{} {}", hi_open ? "<" : "<=", number(hi));
  return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", number(lo), number(hi), hi_open ? ")" : "]");
}

Binder Binder::reader(YAML::Node node, std::string file, std::string path,
                      std::vector<ConfigIssue>* issues) {
  Binder b;
  b.node_ = node;
  b.file_ = std::move(file);
  b.path_ = std::move(path);
  b.issues_ = issues;
  return b;
}

Binder Binder::writer(YAML::Node out) {
  Binder b;
  b.out_ = out;
  return b;
}

Binder Binder::describer(std::vector<KeyDoc>* docs, std::string path) {
  Binder b;
  b.docs_ = docs;
  b.path_ = std::move(path);
  return b;
}

void Binder::write(const std::string& key, const YAML::Node& value, const std::string& kind,
                   const std::string& allowed) {
  if (!describing()) {
    out_[key] = value;
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << value;
  describe(key, kind, e.c_str(), allowed);
}

void Binder::describe(const std::string& key, const std::string& kind, const std::string& default_value,
                      const std::string& allowed) {
  docs_->push_back({join(key), kind, default_value, allowed, doc_});
  doc_.clear();
}

void Binder::issue(const YAML::Node& at, const std::string& key, const std::string& message) {
  if (!reading()) return;  // writing or describing: there is nothing to check
  const int line = at && at.Mark().line >= 0 ? at.Mark().line + 1
                                             : (node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0);
  issues_->push_back({file_, line, join(key), message});
}

YAML::Node Binder::raw(const std::string& key) {
  known_.insert(key);
  return node_[key];
}

template <class T>
bool Binder::readScalar(const std::string& key, T& v, const char* expected) {
  known_.insert(key);
  const YAML::Node n = node_[key];
  if (!n) return false;
  if (!n.IsScalar()) {
    issue(n, key, fmt::format("expected {}", expected));
    return false;
  }
  try {
    v = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    issue(n, key, fmt::format("expected {}, got '{}'", expected, n.Scalar()));
    return false;
  }
}

template bool Binder::readScalar<std::string>(const std::string&, std::string&, const char*);

void Binder::field(const std::string& key, double& v, Bounds b) {
  if (!reading()) return write(key, YAML::Node(number(v)), "number", b.text());
  double read = v;
  if (!readScalar(key, read, "a number")) return;
  if (auto bad = b.violation(read)) return issue(node_[key], key, *bad);
  v = read;
}

void Binder::field(const std::string& key, float& v, Bounds b) {
  double wide = v;
  field(key, wide, b);
  v = static_cast<float>(wide);
}

void Binder::field(const std::string& key, int& v, Bounds b) {
  if (!reading()) return write(key, YAML::Node(v), "integer", b.text());
  int read = v;
  if (!readScalar(key, read, "an integer")) return;
  if (auto bad = b.violation(read)) return issue(node_[key], key, *bad);
  v = read;
}

void Binder::field(const std::string& key, uint64_t& v) {
  if (!reading()) return write(key, YAML::Node(v), "integer", ">= 0");
  readScalar(key, v, "a non-negative integer");
}

void Binder::field(const std::string& key, bool& v) {
  if (!reading()) return write(key, YAML::Node(v), "true/false");
  readScalar(key, v, "true or false");
}

void Binder::field(const std::string& key, std::string& v) {
  if (!reading()) return write(key, YAML::Node(v), "string");
  readScalar(key, v, "a string");
}

void Binder::field(const std::string& key, Eigen::Vector3d& v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    for (int i = 0; i < 3; ++i) seq.push_back(number(v[i]));
    return write(key, seq, "[x, y, z]");
  }
  known_.insert(key);
  const YAML::Node n = node_[key];
  if (!n) return;
  if (!n.IsSequence() || n.size() != 3) return issue(n, key, "expected a list of 3 numbers");
  try {
    for (int i = 0; i < 3; ++i) v[i] = n[i].as<double>();
  } catch (const YAML::Exception&) {
    issue(n, key, "expected a list of 3 numbers");
  }
}

void Binder::field(const std::string& key, std::vector<Eigen::Vector3d>& v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const Eigen::Vector3d& p : v) {
      YAML::Node item(YAML::NodeType::Sequence);
      item.SetStyle(YAML::EmitterStyle::Flow);
      for (int i = 0; i < 3; ++i) item.push_back(number(p[i]));
      seq.push_back(item);
    }
    return write(key, seq, "list of [x, y, z]");
  }
  known_.insert(key);
  const YAML::Node n = node_[key];
  if (!n) return;
  const char* expected = "expected a list of [x, y, z] points";
  if (!n.IsSequence()) return issue(n, key, expected);
  std::vector<Eigen::Vector3d> read;
  for (const YAML::Node& item : n) {
    if (!item.IsSequence() || item.size() != 3) return issue(item, key, expected);
    try {
      read.emplace_back(item[0].as<double>(), item[1].as<double>(), item[2].as<double>());
    } catch (const YAML::Exception&) {
      return issue(item, key, expected);
    }
  }
  v = read;
}

void Binder::field(const std::string& key, std::vector<std::string>& v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    for (const std::string& item : v) seq.push_back(item);
    return write(key, seq, "list of strings");
  }
  known_.insert(key);
  const YAML::Node n = node_[key];
  if (!n) return;
  const char* expected = "expected a list of strings";
  if (!n.IsSequence()) return issue(n, key, expected);
  std::vector<std::string> read;
  for (const YAML::Node& item : n) {
    if (!item.IsScalar()) return issue(item, key, expected);
    read.push_back(item.as<std::string>());
  }
  v = read;
}

void Binder::stringMap(const std::string& key, std::map<std::string, std::string>& m) {
  if (!reading()) {
    YAML::Node child(YAML::NodeType::Map);
    for (const auto& [k, value] : m) child[k] = value;
    return write(key, child, "map of names");
  }
  known_.insert(key);
  const YAML::Node n = node_[key];
  if (!n) return;
  if (!n.IsMap()) return issue(n, key, "expected a map of names to names");
  for (const auto& kv : n) {
    if (!kv.second.IsScalar()) {
      issue(kv.second, key + "." + kv.first.as<std::string>(), "expected a string");
      continue;
    }
    m[kv.first.as<std::string>()] = kv.second.as<std::string>();
  }
}

void Binder::finish() {
  if (!reading() || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (known_.count(key)) continue;
    std::string hint;
    int best = 3;
    for (const std::string& k : known_) {
      const int d = editDistance(key, k);
      if (d < best) best = d, hint = k;
    }
    const std::string message = hint.empty()
                                    ? "unknown key"
                                    : fmt::format("unknown key (did you mean '{}'?)", hint);
    issue(kv.first, key, message);
  }
}

void IssueList::add(const YAML::Node& at, const std::string& key, const std::string& message) {
  issues.push_back({file, at && at.Mark().line >= 0 ? at.Mark().line + 1 : 0, key, message});
}

void IssueList::unknownKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (known.count(k)) continue;
    std::string hint;
    for (const std::string& c : known)
      if (editDistance(k, c) <= 2) hint = fmt::format(" (did you mean '{}'?)", c);
    add(kv.first, where.empty() ? k : where + "." + k, "unknown key" + hint);
  }
}

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  // A folder opens as a stream on Linux and then fails its first read with std::ios_base::failure,
  // which is no YAML exception: only regular files go to the parser.
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw ConfigError({{path, 0, "", "cannot read " + what}});
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError({{path, 0, "", "cannot read " + what}});
  } catch (const YAML::ParserException& e) {
    throw ConfigError({{path, e.mark.line + 1, "", "YAML syntax error: " + e.msg}});
  }
}

int editDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = int(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace tunnelsim::sim
