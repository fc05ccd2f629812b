#include "field/released_study_record.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ipas::field {

namespace {

using Columns = std::vector<Eigen::Matrix<double, 5, 1>>;

Eigen::Matrix<double, 5, Eigen::Dynamic> ToMatrix(const Columns& cols) {
  Eigen::Matrix<double, 5, Eigen::Dynamic> m(5, static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = cols[k];
  return m;
}

}  // namespace

double ReleasedStudyRecord::Number(const std::string& key) const {
  const auto it = numbers.find(key);
  if (it == numbers.end()) throw std::runtime_error(source + ": no '" + key + "' line");
  return it->second;
}

ReleasedStudyRecord ReadReleasedStudyRecord(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  ReleasedStudyRecord r;
  r.source = path;
  Columns initial, final;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    auto fail = [&] {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": cannot read '" + line + "'");
    };
    if (key == "initial" || key == "final") {
      Eigen::Matrix<double, 5, 1> c;
      for (int i = 0; i < 5; ++i)
        if (!(ls >> c(i))) fail();
      (key == "initial" ? initial : final).push_back(c);
    } else if (key == "value") {
      ReleasedStudyRecord::Value v;
      if (!(ls >> v.layer >> v.vertex >> v.c) || v.layer < 0 || v.vertex < 0) fail();
      r.values.push_back(v);
    } else {
      double x = 0.0;
      if (!(ls >> x)) fail();
      r.numbers[key] = x;
    }
    std::string rest;
    if (ls >> rest) fail();
  }
  if (initial.empty() || initial.size() != final.size()) {
    throw std::runtime_error(path + ": " + std::to_string(initial.size()) + " initial and " +
                             std::to_string(final.size()) + " final peaks (need the same, > 0)");
  }
  r.initial = ToMatrix(initial);
  r.final = ToMatrix(final);
  return r;
}

}  // namespace ipas::field
