// Number options of the command lines (the `ipas` program, the mission processes): CLI11
// validators that parse the whole text themselves and refuse what is no number, a number beyond
// its type (CLI11 2.1 turns an out-of-range integer into the type's largest value) and one outside
// its range, in the words the scenario loader uses for the same key ("--seed: must be ..., got
// '...'"). Integers are read as CLI11 and yaml-cpp read them (C forms: 10, 0x0a, 012), so a text
// means the same number on the command line as in a scenario; CLI11's own conversion then sees
// only values it converts exactly. Header only.
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "util/option_problem.h"

namespace ipas::runtime {

// The ranges of the options that have no scenario key.
struct CliRanges {
  static constexpr util::Range wait_s = util::Range::OpenClosed(0.0, 3600.0);  // a peer wait
  static constexpr util::Range timeout_s = util::Range::OpenClosed(0.0, 1e6);  // a whole mission
  static constexpr util::Range start_delay_s = util::Range::Closed(0.0, 3600.0);
  // Simulated s per wall s: beyond 1000 a tick of 0.05 s lasts under 50 us, no realtime left.
  static constexpr util::Range realtime = util::Range::OpenClosed(0.0, 1000.0);
  static constexpr util::Range idle_s = util::Range::OpenClosed(0.0, 1e6);
  static constexpr util::IntRange every{0, 1000000};   // ticks; a mission has at most 10^6
  static constexpr util::IntRange threads{0, 1024};    // 0: every core
  static constexpr util::IntRange reps{1, 100000};
  static constexpr util::IntRange fields{0, 10000000};
  static constexpr util::IntRange restart_count{1, 1000000};
};

namespace cli_detail {
inline std::string Quoted(const std::string& s) { return "'" + s + "'"; }
}  // namespace cli_detail

// The whole text as an integer in r; false and *why on anything else (also beyond long long).
inline bool ParseInteger(const std::string& text, const util::IntRange& r, long long* v,
                         std::string* why) {
  char* end = nullptr;
  errno = 0;
  *v = text.empty() || std::isspace(static_cast<unsigned char>(text[0]))
           ? 0
           : std::strtoll(text.c_str(), &end, 0);
  if (end != text.c_str() + text.size() || errno == ERANGE) {
    *why = util::IntegerExpected(r) + ", got " + cli_detail::Quoted(text);
    return false;
  }
  if (!r.Contains(*v)) {
    *why = util::OutOfRange(r, *v);
    return false;
  }
  return true;
}

// The whole text as a finite number in r (strtod's forms: 5, 0.1, 1e-3); false and *why else.
inline bool ParseNumber(const std::string& text, const util::Range& r, double* v,
                        std::string* why) {
  char* end = nullptr;
  errno = 0;
  *v = text.empty() || std::isspace(static_cast<unsigned char>(text[0]))
           ? std::nan("")
           : std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(*v)) {
    *why = util::NumberExpected(r) + ", got " + cli_detail::Quoted(text);
    return false;
  }
  if (!r.Contains(*v)) {
    *why = util::OutOfRange(r, *v);
    return false;
  }
  return true;
}

inline CLI::Validator IntegerIn(const util::IntRange& r) {
  return CLI::Validator(
      [r](std::string& text) {
        long long v = 0;
        std::string why;
        return ParseInteger(text, r, &v, &why) ? std::string() : why;
      },
      r.Text());
}

inline CLI::Validator NumberIn(const util::Range& r) {
  return CLI::Validator(
      [r](std::string& text) {
        double v = 0.0;
        std::string why;
        return ParseNumber(text, r, &v, &why) ? std::string() : why;
      },
      r.Text());
}

// A seed: any integer in [0, 2^64 - 1], as the scenario's seed keys.
inline CLI::Validator SeedValue() {
  return CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        errno = 0;
        // strtoull would take "-1" as 2^64 - 1.
        const bool digits = !text.empty() && std::isalnum(static_cast<unsigned char>(text[0]));
        if (digits) std::strtoull(text.c_str(), &end, 0);
        if (!digits || end != text.c_str() + text.size() || errno == ERANGE)
          return "must be a non-negative integer seed (at most 18446744073709551615), got " +
                 cli_detail::Quoted(text);
        return std::string();
      },
      "[0, 2^64 - 1]");
}

// A comma list of integers in r, each item a value or an ascending range A-B ("1-5,8"), at most
// max_items in all; false and *why (naming the item) on anything else.
inline bool ParseIntegerList(const std::string& text, const util::IntRange& r,
                             std::size_t max_items, std::vector<int>* out, std::string* why) {
  out->clear();
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const std::size_t dash = item.find('-', 1);
    long long a = 0, b = 0;
    if (!ParseInteger(item.substr(0, dash), r, &a, why)) return false;
    b = a;
    if (dash != std::string::npos && !ParseInteger(item.substr(dash + 1), r, &b, why))
      return false;
    if (b < a) {
      *why = "a range A-B needs A <= B, got " + cli_detail::Quoted(item);
      return false;
    }
    if (static_cast<double>(out->size()) + static_cast<double>(b - a + 1) > max_items) {
      *why = "must have at most " + std::to_string(max_items) + " values, got more in " +
             cli_detail::Quoted(text);
      return false;
    }
    for (long long k = a; k <= b; ++k) out->push_back(static_cast<int>(k));
    at = comma + 1;
  }
  return true;
}

// A comma list of finite numbers in r; false and *why on anything else.
inline bool ParseNumberList(const std::string& text, const util::Range& r,
                            std::vector<double>* out, std::string* why) {
  out->clear();
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    double v = 0.0;
    if (!ParseNumber(text.substr(at, comma - at), r, &v, why)) return false;
    out->push_back(v);
    at = comma + 1;
  }
  return true;
}

inline CLI::Validator IntegerListIn(const util::IntRange& r, std::size_t max_items) {
  return CLI::Validator(
      [r, max_items](std::string& text) {
        std::vector<int> v;
        std::string why;
        return ParseIntegerList(text, r, max_items, &v, &why) ? std::string() : why;
      },
      "LIST " + r.Text());
}

inline CLI::Validator NumberListIn(const util::Range& r) {
  return CLI::Validator(
      [r](std::string& text) {
        std::vector<double> v;
        std::string why;
        return ParseNumberList(text, r, &v, &why) ? std::string() : why;
      },
      "LIST " + r.Text());
}

}  // namespace ipas::runtime
