#include "field/dynamics_check.h"

#include <string>

namespace ipas::field {

util::OptionProblems CheckDiffusionOptions(const DiffusionOptions& o, int n_p) {
  using R = DiffusionOptionRanges;
  util::OptionProblems out;
  util::CheckNumber("alpha", o.alpha, R::alpha, &out);
  util::CheckNumber("q", o.q, R::q, &out);
  const std::vector<double>& a = o.alpha_per_basis;
  if (a.empty()) return out;
  const std::size_t want = n_p < 0 ? 0 : static_cast<std::size_t>(n_p);
  if (a.size() != want) {
    out.push_back({"alpha_per_basis", util::EntriesExpected(want, want, a.size())});
    return out;
  }
  for (std::size_t i = 0; i < a.size(); ++i)
    util::CheckNumber("alpha_per_basis[" + std::to_string(i) + "]", a[i], R::alpha_n, &out);
  return out;
}

void RequireValid(const DiffusionOptions& options, int n_p) {
  util::ThrowIfAny(CheckDiffusionOptions(options, n_p));
}

}  // namespace ipas::field
