// The output directory an `ipas` command is given (--out): a record or a study is never written
// over another one unless the user says so.
#pragma once

#include <string>

namespace ipas::cli {

// Refuses (config::ConfigError naming `option` and the path) a `dir` that exists and is not a
// directory, or a directory that is not empty unless `force`. A missing or empty directory passes.
void RequireFreshOut(const std::string& dir, bool force, const std::string& option = "--out");

}  // namespace ipas::cli
