// The files Fast DDS 2.9's shared-memory transport keeps in /dev/shm, and the removal of those a
// dead process left behind. A participant makes a segment (fastrtps_<16 hex digits>) with a lock
// file (_el) it holds while it lives, and listens on ports (fastrtps_port<N>, N the RTPS port,
// with a lock file _el or _sl its listeners hold and a mutex sem.fastrtps_port<N>_mutex). Fast
// DDS removes them when the participant is deleted; a process killed by a signal it does not
// handle (SIGKILL) leaves its own, and the ports it wrote to, behind for good (the ports count
// their users). `fastdds shm clean` removes the segments whose lock is not held; this does the
// same check for one mission's files, and also that no live process has any of them open or
// mapped. POSIX and /proc only, no Fast DDS call.
#pragma once

#include <set>
#include <string>
#include <vector>

namespace ipas::transport {

// Fast DDS's entries of `dir`: fastrtps_*, fast_datasharing_* and their sem.* mutexes.
std::set<std::string> ShmEntries(const std::string& dir = "/dev/shm");

// The group an entry belongs to (removed together): "fastrtps_port7411" for
// "sem.fastrtps_port7411_mutex", "fastrtps_port7411_el" and itself; "fastrtps_<id>" for
// "fastrtps_<id>_el".
std::string ShmGroup(const std::string& entry);

// Whether `group` is a port of DDS domain `domain` (RTPS ports 7400 + 250 domain + 0..249).
bool IsDomainPort(const std::string& group, int domain);

struct ShmSweep {
  std::vector<std::string> removed;  // entries removed
  std::vector<std::string> in_use;   // groups of the mission kept: a lock held, or a file open or
                                     // mapped by a live process
};

// Removes the abandoned groups of one mission from `dir`: those with an entry that is not in
// `before` (the entries when the mission started), and the ports of `domain`, of which no lock
// file is held (/proc/locks) and no entry is open or mapped by a live process (/proc/*/fd,
// /proc/*/maps). Entries of other groups are never touched. When some process could not be
// inspected (another user's, without the rights), only groups with a lock file are judged.
ShmSweep RemoveAbandonedShm(const std::set<std::string>& before, int domain,
                            const std::string& dir = "/dev/shm");

}  // namespace ipas::transport
