// One field of the released Sec. 6.2.1 study script as tools/compare_authors_waiting exports it
// from their code run in Octave: the drawn coefficients, weights and their planners' costs, so
// ipas can rebuild the same field and plan it. Text, one item a line; reads files only.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ipas::field {

struct ReleasedStudyRecord {
  // Rows as in their script: weight, mu_x, mu_y, sigma_x, sigma_y; one column per peak.
  Eigen::Matrix<double, 5, Eigen::Dynamic> initial, final;
  // Every other "key value" line: seed, n_peaks, min_assigned, max_assigned, wait_weight,
  // move_weight, cost_nowait, cost_wait, cost_wait_loose, waits, ...
  std::map<std::string, double> numbers;
  // "value LAYER VERTEX C" lines: their rescaled field value at a layer and vertex (their
  // vertex numbering, which is ours: 0-based, x fastest).
  struct Value {
    int layer = 0, vertex = 0;
    double c = 0.0;
  };
  std::vector<Value> values;

  // The number under `key`; throws std::runtime_error naming the file when it is missing.
  double Number(const std::string& key) const;
  std::string source;  // the file it was read from
};

// Lines: "# ..." comments, "initial w mx my sx sy", "final w mx my sx sy", "value j v c",
// "key number". Throws std::runtime_error with the file and line on anything else, and when
// the two coefficient sets differ in size or are empty.
ReleasedStudyRecord ReadReleasedStudyRecord(const std::string& path);

}  // namespace ipas::field
