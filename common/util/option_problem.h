// What an options check reports, and the words it reports it in. Each options struct has one
// check next to it (ipas/options_check.h, estimation/network_check.h, field/basis_check.h,
// field/dynamics_check.h, config/scenario_check.h) that returns its problems, each as the key
// that has it, relative to the struct checked ("n_s", "network.rounds", "inject[2].tick"), and
// what is wrong with it ("must be an integer in [1, 100000], got 0"). The scenario loader
// prefixes each key with its YAML path, and words its own refusals of a value that is no number
// with the same ranges, so a refusal reads the same whether the options came from YAML or code.
// Standard library only.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ipas::util {

struct OptionProblem {
  std::string key;      // relative to the struct checked
  std::string message;  // "must be ..., got ..."
};
using OptionProblems = std::vector<OptionProblem>;

// How a check names an option that a message mentions ("must be greater than lambda_1 (5)"):
// by its key when empty; the scenario loader names each by its YAML path ("ipas.lambda_1").
using KeyNamer = std::function<std::string(const std::string& key)>;
std::string NameOf(const KeyNamer& namer, const std::string& key);
// prefix + key, for a struct held whole in one YAML section ("truth." + "theta").
KeyNamer Prefixed(const std::string& prefix);
// Appends `more` to `out` with each key renamed by `namer` (a nested struct's problems).
void AppendRenamed(const OptionProblems& more, const KeyNamer& namer, OptionProblems* out);

// An interval of real numbers, each end closed or open (an infinite end is unbounded).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static constexpr Range Any() { return {}; }
  static constexpr Range AtLeast(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }
  static constexpr Range Above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static constexpr Range OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }

  bool Contains(double v) const;  // false for NaN
  // "any number", "> 0", ">= 1", "<= 5", "[0, 3600]", "(0, 1)", "(0, 3600]".
  std::string Text() const;
};

// A closed interval of integers; hi = LLONG_MAX is unbounded.
struct IntRange {
  long long lo = 0, hi = std::numeric_limits<long long>::max();

  bool Contains(long long v) const { return v >= lo && v <= hi; }
  // "[1, 100000]", or ">= 0" when unbounded.
  std::string Text() const;
};

// Shortest decimal form of x for messages (5, 0.1, 1e+12, nan, inf).
std::string FormatNumber(double x);

// "must be a number > 0", "must be a number in [0, 1]": a message's start for a value that is no
// finite number (the caller adds ", got ...").
std::string NumberExpected(const Range& r);
// "must be > 0, got -0.1", "must be in (0, 1), got 1".
std::string OutOfRange(const Range& r, double v);
// "must be an integer in [1, 100000]" (the caller adds ", got ...").
std::string IntegerExpected(const IntRange& r);
// "must be an integer in [1, 100000], got 0".
std::string OutOfRange(const IntRange& r, long long v);
// "must have 36 entries, got 3", "must have 2 to 5 entries, got 1".
std::string EntriesExpected(std::size_t min_len, std::size_t max_len, std::size_t got);
// "must be one of kill | stop, got 'melt'".
std::string ChoiceExpected(const std::vector<std::string>& allowed, const std::string& got);

// Each appends {key, message} to `out` when v is not a finite number in r (not in r) and
// returns whether v passed.
bool CheckNumber(const std::string& key, double v, const Range& r, OptionProblems* out);
bool CheckInteger(const std::string& key, long long v, const IntRange& r, OptionProblems* out);

// Throws std::invalid_argument("key: message") with the first of `problems`, if there is one.
void ThrowIfAny(const OptionProblems& problems);

}  // namespace ipas::util
