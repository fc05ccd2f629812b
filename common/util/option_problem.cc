#include "util/option_problem.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ipas::util {

namespace {
bool Bracketed(const std::string& text) { return text[0] == '[' || text[0] == '('; }
}  // namespace

std::string NameOf(const KeyNamer& namer, const std::string& key) {
  return namer ? namer(key) : key;
}

KeyNamer Prefixed(const std::string& prefix) {
  return [prefix](const std::string& key) { return prefix + key; };
}

void AppendRenamed(const OptionProblems& more, const KeyNamer& namer, OptionProblems* out) {
  for (const OptionProblem& p : more) out->push_back({NameOf(namer, p.key), p.message});
}

bool Range::Contains(double v) const {
  const bool below = lo_open ? !(v > lo) : !(v >= lo);
  const bool above = hi_open ? !(v < hi) : !(v <= hi);
  return !below && !above;
}

std::string Range::Text() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "any number";
  if (hi_inf) return (lo_open ? "> " : ">= ") + FormatNumber(lo);
  if (lo_inf) return (hi_open ? "< " : "<= ") + FormatNumber(hi);
  return std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

std::string IntRange::Text() const {
  if (hi == std::numeric_limits<long long>::max()) return ">= " + std::to_string(lo);
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string FormatNumber(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

std::string NumberExpected(const Range& r) {
  const std::string t = r.Text();
  return "must be a number " + (Bracketed(t) ? "in " + t : t);
}

std::string OutOfRange(const Range& r, double v) {
  const std::string t = r.Text();
  return (Bracketed(t) ? "must be in " : "must be ") + t + ", got " + FormatNumber(v);
}

std::string IntegerExpected(const IntRange& r) { return "must be an integer in " + r.Text(); }

std::string OutOfRange(const IntRange& r, long long v) {
  return IntegerExpected(r) + ", got " + std::to_string(v);
}

std::string EntriesExpected(std::size_t min_len, std::size_t max_len, std::size_t got) {
  return "must have " +
         (min_len == max_len ? std::to_string(min_len)
                             : std::to_string(min_len) + " to " + std::to_string(max_len)) +
         " entries, got " + std::to_string(got);
}

std::string ChoiceExpected(const std::vector<std::string>& allowed, const std::string& got) {
  std::string all;
  for (const std::string& a : allowed) all += (all.empty() ? "" : " | ") + a;
  return "must be one of " + all + ", got '" + got + "'";
}

bool CheckNumber(const std::string& key, double v, const Range& r, OptionProblems* out) {
  if (!std::isfinite(v)) {
    out->push_back({key, NumberExpected(r) + ", got " + FormatNumber(v)});
    return false;
  }
  if (!r.Contains(v)) {
    out->push_back({key, OutOfRange(r, v)});
    return false;
  }
  return true;
}

bool CheckInteger(const std::string& key, long long v, const IntRange& r, OptionProblems* out) {
  if (r.Contains(v)) return true;
  out->push_back({key, OutOfRange(r, v)});
  return false;
}

void ThrowIfAny(const OptionProblems& problems) {
  if (!problems.empty())
    throw std::invalid_argument(problems.front().key + ": " + problems.front().message);
}

}  // namespace ipas::util
