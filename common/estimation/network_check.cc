#include "estimation/network_check.h"

namespace ipas::estimation {

util::OptionProblems CheckNetworkOptions(const NetworkOptions& o) {
  using R = NetworkOptionRanges;
  util::OptionProblems out;
  util::CheckInteger("rounds", o.rounds, R::rounds, &out);
  util::CheckNumber("radius", o.radius, R::radius, &out);
  util::CheckNumber("kcf_gain", o.kcf_gain, R::kcf_gain, &out);
  return out;
}

void RequireValid(const NetworkOptions& options) { util::ThrowIfAny(CheckNetworkOptions(options)); }

}  // namespace ipas::estimation
