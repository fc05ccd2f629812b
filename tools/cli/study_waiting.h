// `ipas study waiting`: the Monte Carlo study of Sec. 6.2.1 on the released study script's
// moving-peaks fields: exact waiting plans against no-wait plans and the loose and strict local
// no-wait pruning (3.9). Deterministic for a given seed whatever the thread count (every field
// has its own derived seed); only the wall times vary. Also the shared field draw of `ipas
// bench planners`.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "field/grid.h"
#include "field/moving_peaks.h"

namespace ipas::study {

// The released study code's settings (docs/ALGORITHMS.md, Time-expanded planners).
struct WaitingSettings {
  int n_r = 40;
  double lo = -10.0, hi = 10.0;  // workspace [lo, hi]^2
  double speed_mps = 1.0;
  double t_final_s = 100.0;
  int min_peaks = 3, max_peaks = 40;
  double alpha_w_max = 0.1, alpha_m_max = 1.0, c_lo_max = 0.1;

  double TStep(const field::Grid& grid) const { return grid.delta() / speed_mps; }
  // t_j = j t_step for j = 0..n_layers-1 covers [0, t_final].
  int Layers(const field::Grid& grid) const;
};

// One field of the study, drawn as the released script draws it: alpha_w = 0.1 U, alpha_m = U,
// N_P = 3 + round(37 U) (so 3 and 40 are half as likely as the others); each peak's initial and
// final coefficients alike (field::MovingPeaksField::RandomReleasedStudy); the table rescaled to
// [c_lo, 1] with c_lo = 0.1 U. U is our generator's, not MATLAB's: the draws follow theirs in
// law, not in value.
struct WaitingInstance {
  int index = 0;
  std::uint64_t seed = 0;  // the field's own seed
  int n_p = 0;
  double alpha_w = 0.0, alpha_m = 0.0, c_lo = 0.0;
  field::MovingPeaksField field{{}};
};

WaitingInstance DrawWaitingInstance(const WaitingSettings& s, std::uint64_t study_seed, int index);

// threat(j, v) on the study grid, rescaled to [c_lo, 1].
Eigen::MatrixXd WaitingThreat(const WaitingSettings& s, const field::Grid& grid,
                              const WaitingInstance& instance);

struct WaitingStudyOptions {
  int fields = 2000;
  std::uint64_t seed = 2024;
  int threads = 2;  // 0: every core
  bool progress = true;
  bool plot = true;
  std::string out_dir;
  WaitingSettings settings;
};

// Runs the study and writes fields.csv and summary.md under out_dir (and figures when
// python3-matplotlib is installed); prints the summary. Returns 0, or 1 when an internal check
// fails (A* and the dynamic programme disagree, a planner finds no path).
int RunWaitingStudy(const WaitingStudyOptions& options);

}  // namespace ipas::study
