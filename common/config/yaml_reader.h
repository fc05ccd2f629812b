// Validating reader over a yaml-cpp node: every key read is checked for its type, every key not
// read is refused, and every error names the YAML path of the offending key and the allowed
// values. The ranges a number must lie in are the options checks' (util/option_problem.h): the
// reader is given them to word its refusal of a value that is no number, and checks nothing
// more. Throws ConfigError; never partially applies a bad file.
#pragma once

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "util/option_problem.h"

namespace ipas::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Section {
 public:
  Section(YAML::Node node, std::string path);

  const std::string& path() const { return path_; }
  bool Has(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

  // Numbers: a missing key gives the default; a value that is no finite number (no integer that
  // an int holds) is refused in words that name `allowed`, the range its options check applies.
  double Number(const std::string& key, double def, const util::Range& allowed);
  int Integer(const std::string& key, int def, const util::IntRange& allowed);
  std::uint64_t Seed(const std::string& key, std::uint64_t def);
  bool Boolean(const std::string& key, bool def);
  std::string Text(const std::string& key, const std::string& def);
  std::string Choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  std::vector<double> NumberList(const std::string& key, std::size_t min_len, std::size_t max_len);
  // A list of exactly len integers, each refused in words that name `allowed` unless an int
  // holds it (the options check applies `allowed`).
  std::vector<int> IntegerList(const std::string& key, std::size_t len,
                               const util::IntRange& allowed);
  // A nested mapping; a missing key yields an empty section.
  Section Child(const std::string& key);
  // A list of mappings, each a section named key[i]; a missing key yields none. Fails unless
  // the value is a sequence of mappings of at most max_len items.
  std::vector<Section> MapList(const std::string& key, std::size_t max_len);

  // Refuses any key of this mapping that was never read.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  // Marks key as known; false when it is absent or null.
  bool Get(const std::string& key, YAML::Node* out);
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

// Shortest decimal form of x for messages (5, 0.1, 1e+12): util::FormatNumber.
std::string FormatNumber(double x);
// A node as an error message shows it: 'scalar', a list, a mapping, null.
std::string Show(const YAML::Node& n);

// Parses a whole file (syntax errors carry the line and column). A directory, a missing or an
// unreadable file is refused naming the path (and the system's reason).
YAML::Node LoadYamlFile(const std::string& file);

// Refuses a mapping, at any depth under `node`, that holds a key twice (yaml-cpp keeps both
// pairs and node[key] would silently give the first): the message names the key's YAML path
// (`path` is node's own, "" at the top level) and the lines of both.
void RequireUniqueKeys(const YAML::Node& node, const std::string& path);

}  // namespace ipas::config
