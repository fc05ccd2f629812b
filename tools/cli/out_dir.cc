#include "out_dir.h"

#include <filesystem>
#include <system_error>

#include "config/yaml_reader.h"

namespace ipas::cli {

void RequireFreshOut(const std::string& dir, bool force, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw config::ConfigError(option + ": '" + dir + "' exists and is not a directory");
  if (force || fs::is_empty(dir, ec)) return;
  throw config::ConfigError(option + ": '" + dir +
                            "' exists and is not empty (it would be written over; give --force "
                            "to write into it anyway, or another directory)");
}

}  // namespace ipas::cli
