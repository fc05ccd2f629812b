// The check of field::DiffusionOptions (the scenario's dynamics.{alpha, q, alpha_per_basis}):
// what the scenario loader refuses in YAML, for options built in code too. Returns every
// problem, each key relative to the struct ("q", "alpha_per_basis[3]"); RequireValid throws
// std::invalid_argument("key: message") with the first. The projection is an enumeration and not
// checked.
#pragma once

#include "field/dynamics.h"
#include "util/option_problem.h"

namespace ipas::field {

// The allowed values of DiffusionOptions' numbers.
struct DiffusionOptionRanges {
  static constexpr util::Range alpha = util::Range::AtLeast(0.0);    // (5.13) diffusivity
  static constexpr util::Range q = util::Range::Above(0.0);          // Q^c = q I
  static constexpr util::Range alpha_n = util::Range::AtLeast(0.0);  // (6.1) each alpha_n
};

// alpha, q, and alpha_per_basis: empty (alpha everywhere) or n_p entries, each >= 0.
util::OptionProblems CheckDiffusionOptions(const DiffusionOptions& options, int n_p);
void RequireValid(const DiffusionOptions& options, int n_p);

}  // namespace ipas::field
