#include "transport/shm_files.h"

#include <dirent.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace ipas::transport {

namespace {

bool StartsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }
bool EndsWith(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  closedir(d);
  return out;
}

bool AllDigits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

using FileId = std::tuple<unsigned, unsigned, unsigned long long>;  // major, minor, inode

// The files a flock or POSIX lock is held on now, by any process.
std::set<FileId> HeldLocks() {
  std::set<FileId> held;
  std::ifstream f("/proc/locks");
  for (std::string line; std::getline(f, line);) {
    std::istringstream in(line);
    for (std::string tok; in >> tok;) {
      unsigned maj = 0, min = 0;
      unsigned long long ino = 0;
      char tail = 0;
      // "00:1a:123456": major and minor in hex, the inode in decimal.
      if (std::count(tok.begin(), tok.end(), ':') == 2 &&
          std::sscanf(tok.c_str(), "%x:%x:%llu%c", &maj, &min, &ino, &tail) == 3) {
        held.insert({maj, min, ino});
        break;
      }
    }
  }
  return held;
}

// The entries of `dir` (its canonical path, ending in '/') some live process has open or mapped;
// *uninspected is set when a process's files could not be read.
std::set<std::string> EntriesInUse(const std::string& prefix, bool* uninspected) {
  std::set<std::string> used;
  auto note = [&](std::string target) {
    if (!StartsWith(target, prefix)) return;
    target = target.substr(prefix.size());
    const std::string deleted = " (deleted)";
    if (EndsWith(target, deleted)) target.resize(target.size() - deleted.size());
    used.insert(target);
  };
  for (const std::string& pid : ListDir("/proc")) {
    if (!AllDigits(pid)) continue;
    const std::string base = "/proc/" + pid;
    DIR* d = opendir((base + "/fd").c_str());
    if (d == nullptr) {
      if (errno != ENOENT && access(base.c_str(), F_OK) == 0) *uninspected = true;
      continue;
    }
    while (const dirent* e = readdir(d)) {
      char buf[4096];
      const std::string link = base + "/fd/" + e->d_name;
      const ssize_t n = readlink(link.c_str(), buf, sizeof buf - 1);
      if (n > 0) note(std::string(buf, static_cast<std::size_t>(n)));
    }
    closedir(d);
    std::ifstream maps(base + "/maps");
    for (std::string line; std::getline(maps, line);) {
      const std::size_t slash = line.find('/');
      if (slash != std::string::npos) note(line.substr(slash));
    }
  }
  return used;
}

}  // namespace

std::set<std::string> ShmEntries(const std::string& dir) {
  std::set<std::string> out;
  for (const std::string& n : ListDir(dir)) {
    const std::string bare = StartsWith(n, "sem.") ? n.substr(4) : n;
    if (StartsWith(bare, "fastrtps_") || StartsWith(bare, "fast_datasharing_")) out.insert(n);
  }
  return out;
}

std::string ShmGroup(const std::string& entry) {
  std::string g = StartsWith(entry, "sem.") ? entry.substr(4) : entry;
  for (const char* suffix : {"_mutex", "_el", "_sl"})
    if (EndsWith(g, suffix)) {
      g.resize(g.size() - std::string(suffix).size());
      break;
    }
  return g;
}

bool IsDomainPort(const std::string& group, int domain) {
  const std::string p = "fastrtps_port";
  if (!StartsWith(group, p) || !AllDigits(group.substr(p.size())) || group.size() > p.size() + 6)
    return false;
  const long port = std::stol(group.substr(p.size()));
  const long first = 7400L + 250L * domain;
  return port >= first && port < first + 250;
}

ShmSweep RemoveAbandonedShm(const std::set<std::string>& before, int domain, const std::string& dir) {
  ShmSweep out;
  std::map<std::string, std::vector<std::string>> groups;  // every group now, with its entries
  for (const std::string& e : ShmEntries(dir)) groups[ShmGroup(e)].push_back(e);
  std::vector<std::string> candidates;
  for (const auto& [g, entries] : groups) {
    bool ours = IsDomainPort(g, domain);
    for (const std::string& e : entries) ours = ours || before.count(e) == 0;
    if (ours) candidates.push_back(g);
  }
  if (candidates.empty()) return out;
  std::error_code ec;
  std::string prefix = std::filesystem::canonical(dir, ec).string();
  if (ec) return out;
  prefix += "/";
  bool uninspected = false;
  const std::set<std::string> used = EntriesInUse(prefix, &uninspected);
  const std::set<FileId> held = HeldLocks();
  for (const std::string& g : candidates) {
    bool in_use = false, has_lock = false;
    for (const std::string& e : groups[g]) {
      in_use = in_use || used.count(e) > 0;
      if (!EndsWith(e, "_el") && !EndsWith(e, "_sl")) continue;
      has_lock = true;
      struct stat st {};
      if (stat((dir + "/" + e).c_str(), &st) == 0 &&
          held.count({major(st.st_dev), minor(st.st_dev), static_cast<unsigned long long>(st.st_ino)}) > 0)
        in_use = true;
    }
    if (in_use || (uninspected && !has_lock)) {
      out.in_use.push_back(g);
      continue;
    }
    for (const std::string& e : groups[g])
      if (std::remove((dir + "/" + e).c_str()) == 0) out.removed.push_back(e);
  }
  return out;
}

}  // namespace ipas::transport
