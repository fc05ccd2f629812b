#include "field/basis_check.h"

#include <cmath>
#include <string>

namespace ipas::field {

util::OptionProblems CheckBasisOptions(const BasisOptions& o, const util::KeyNamer& name) {
  using R = BasisOptionRanges;
  util::OptionProblems out;
  if (util::CheckInteger("n_p", o.n_p, R::n_p, &out)) {
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(o.n_p))));
    if (side * side != o.n_p)
      out.push_back(
          {"n_p", "must be a perfect square >= 4 (4, 9, 16, ...), got " + std::to_string(o.n_p)});
  }
  const bool guess = util::CheckNumber("theta_guess", o.theta_guess, R::theta_guess, &out);
  const bool noise = util::CheckNumber("noise_std", o.noise_std, R::noise_std, &out);
  if (guess && noise && o.width == WidthFormula::kReleased && !(o.theta_guess > o.noise_std)) {
    out.push_back({"theta_guess", "must exceed " + util::NameOf(name, "noise_std") + " (" +
                                      util::FormatNumber(o.noise_std) +
                                      ") for the released width formula, got " +
                                      util::FormatNumber(o.theta_guess)});
  }
  return out;
}

void RequireValid(const BasisOptions& options) { util::ThrowIfAny(CheckBasisOptions(options)); }

}  // namespace ipas::field
