// The check of field::BasisOptions (the scenario's field.{n_p, theta_guess} and
// sensors.noise_std): what the scenario loader refuses in YAML, for options built in code too.
// Returns every problem, each key relative to the struct ("n_p"); RequireValid throws
// std::invalid_argument("key: message") with the first. The width formula is an enumeration and
// not checked.
#pragma once

#include "field/basis.h"
#include "util/option_problem.h"

namespace ipas::field {

// The allowed values of BasisOptions' numbers.
struct BasisOptionRanges {
  static constexpr util::IntRange n_p{4, 10000};  // and a perfect square
  static constexpr util::Range theta_guess = util::Range::Above(0.0);
  static constexpr util::Range noise_std = util::Range::Above(0.0);
};

// n_p (a perfect square in range), theta_guess, noise_std, and with the released width formula
// theta_guess > noise_std (its nu takes ln(theta_guess / sigma), which must be positive).
util::OptionProblems CheckBasisOptions(const BasisOptions& options,
                                       const util::KeyNamer& name = nullptr);
void RequireValid(const BasisOptions& options);

}  // namespace ipas::field
