#include "config/yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

namespace ipas::config {

std::string Show(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "null";
}

std::string FormatNumber(double x) { return util::FormatNumber(x); }

namespace {
bool FitsInt(long long v) {
  return v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
}
}  // namespace

Section::Section(YAML::Node node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(path_ + ": must be a mapping, got " + Show(node_));
  }
}

bool Section::Has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key];
}

std::string Section::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Section::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(KeyPath(key) + ": " + what);
}

bool Section::Get(const std::string& key, YAML::Node* out) {
  used_.insert(key);
  if (!Has(key)) return false;
  *out = node_[key];
  return true;
}

double Section::Number(const std::string& key, double def, const util::Range& allowed) {
  YAML::Node n;
  if (!Get(key, &n)) return def;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    Fail(key, util::NumberExpected(allowed) + ", got " + Show(n));
  return v;
}

int Section::Integer(const std::string& key, int def, const util::IntRange& allowed) {
  YAML::Node n;
  if (!Get(key, &n)) return def;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v))
    Fail(key, util::IntegerExpected(allowed) + ", got " + Show(n));
  // Beyond an int it is beyond `allowed` too.
  if (!FitsInt(v)) Fail(key, util::OutOfRange(allowed, v));
  return static_cast<int>(v);
}

std::uint64_t Section::Seed(const std::string& key, std::uint64_t def) {
  YAML::Node n;
  if (!Get(key, &n)) return def;
  unsigned long long v = 0;
  if (!n.IsScalar() || (!n.Scalar().empty() && n.Scalar()[0] == '-') ||
      !YAML::convert<unsigned long long>::decode(n, v)) {
    Fail(key, "must be a non-negative integer seed, got " + Show(n));
  }
  return v;
}

bool Section::Boolean(const std::string& key, bool def) {
  YAML::Node n;
  if (!Get(key, &n)) return def;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(key, "must be true or false, got " + Show(n));
  }
  return v;
}

std::string Section::Text(const std::string& key, const std::string& def) {
  YAML::Node n;
  if (!Get(key, &n)) return def;
  if (!n.IsScalar()) Fail(key, "must be a string, got " + Show(n));
  return n.Scalar();
}

std::string Section::Choice(const std::string& key, const std::string& def,
                            const std::vector<std::string>& allowed) {
  YAML::Node n;
  std::string all;
  for (const auto& a : allowed) all += (all.empty() ? "" : " | ") + a;
  if (!Get(key, &n)) return def;
  if (n.IsScalar()) {
    for (const auto& a : allowed)
      if (n.Scalar() == a) return a;
  }
  Fail(key, "must be one of " + all + ", got " + Show(n));
}

std::vector<double> Section::NumberList(const std::string& key, std::size_t min_len,
                                        std::size_t max_len) {
  YAML::Node n;
  std::vector<double> out;
  if (!Get(key, &n)) return out;
  if (!n.IsSequence()) Fail(key, "must be a list of numbers, got " + Show(n));
  if (n.size() < min_len || n.size() > max_len)
    Fail(key, util::EntriesExpected(min_len, max_len, n.size()));
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v)) {
      Fail(key + "[" + std::to_string(i) + "]", "must be a finite number, got " + Show(n[i]));
    }
    out.push_back(v);
  }
  return out;
}

std::vector<int> Section::IntegerList(const std::string& key, std::size_t len,
                                      const util::IntRange& allowed) {
  YAML::Node n;
  std::vector<int> out;
  if (!Get(key, &n)) return out;
  if (!n.IsSequence() || n.size() != len) {
    Fail(key, "must be a list of " + std::to_string(len) + " integers, got " + Show(n));
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    long long v = 0;
    if (!n[i].IsScalar() || !YAML::convert<long long>::decode(n[i], v) || !FitsInt(v))
      Fail(key + "[" + std::to_string(i) + "]",
           util::IntegerExpected(allowed) + ", got " + Show(n[i]));
    out.push_back(static_cast<int>(v));
  }
  return out;
}

Section Section::Child(const std::string& key) {
  YAML::Node n;
  if (!Get(key, &n)) return Section(YAML::Node(), KeyPath(key));
  return Section(n, KeyPath(key));
}

std::vector<Section> Section::MapList(const std::string& key, std::size_t max_len) {
  YAML::Node n;
  std::vector<Section> out;
  if (!Get(key, &n)) return out;
  if (!n.IsSequence()) Fail(key, "must be a list of mappings");
  if (n.size() > max_len) Fail(key, "must have at most " + std::to_string(max_len) + " items");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(path + ": must be a mapping");
    out.emplace_back(n[i], path);
  }
  return out;
}

void Section::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A key that is not a plain scalar (a list or a mapping as key) is no key of ours.
    if (!kv.first.IsScalar())
      throw ConfigError((path_.empty() ? std::string("top level") : path_) +
                        ": keys must be plain names, got a " +
                        (kv.first.IsSequence() ? "list" : "mapping"));
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      throw ConfigError(KeyPath(k) + ": unknown key (known here: " + known + ")");
    }
  }
}

namespace {
std::string Where(const YAML::Mark& a, const YAML::Mark& b) {
  if (a.line == b.line)
    return "line " + std::to_string(a.line + 1) + ", columns " + std::to_string(a.column + 1) +
           " and " + std::to_string(b.column + 1);
  return "lines " + std::to_string(a.line + 1) + " and " + std::to_string(b.line + 1);
}

std::string JoinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
}  // namespace

void RequireUniqueKeys(const YAML::Node& node, const std::string& path) {
  if (!node) return;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      RequireUniqueKeys(node[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    // A key that is no plain scalar is refused by Section::Finish; its value is never read.
    if (!kv.first.IsScalar()) continue;
    const std::string& key = kv.first.Scalar();
    const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
    if (!fresh)
      throw ConfigError(JoinPath(path, key) + ": is given twice, at " +
                        Where(it->second, kv.first.Mark()) + " (a key may appear once)");
    RequireUniqueKeys(kv.second, JoinPath(path, key));
  }
}

YAML::Node LoadYamlFile(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw ConfigError(file + ": is a directory, not a scenario file");
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open the file (" + std::strerror(errno) + ")");
  try {
    YAML::Node node = YAML::Load(in);
    if (in.bad()) throw ConfigError(file + ": cannot read the file (" + std::strerror(errno) + ")");
    return node;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

}  // namespace ipas::config
