// Child processes of the launcher: started, supervised (restarted when they die by a signal),
// waited for with a bound, stopped, and never left running when the launcher is gone. POSIX only.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace ipas::cli {

// One child process: a name for messages and its command line (argv[0] a path, or a program
// name looked up on PATH).
struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;
  int stop_signal = 15;  // SIGTERM; fast-discovery-server cleans /dev/shm only on SIGINT (2)
  std::string log_file;  // stdout and stderr go here (appended); empty: the launcher's
  // Supervision: a process that dies by a signal (not one of ours) is started again, with
  // restart_args appended, up to `restarts` times (the actor: faults.actor_restarts, --resume).
  int restarts = 0;
  std::vector<std::string> restart_args;
  bool pass_restart_count = false;  // also append "--restart-count K" (K = 1, 2, ...)
};


// Children started with fork and exec. WaitAll waits for them with a bound; whatever is left (or
// everything, once this launcher gets SIGINT/SIGTERM) gets SIGTERM, then SIGKILL. The destructor
// kills and reaps any child still running, so no process outlives the group. And should the
// launcher itself die (even by SIGKILL), every child gets its stop signal from the kernel
// (PR_SET_PDEATHSIG): none runs on as an orphan. The kernel sends it when the thread that started
// the child ends, so start children from the thread that waits for them (the main thread).
class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // False (and a message on stderr) when the program cannot be started (not found, not
  // executable: the exec's reason).
  bool Start(const ProcessSpec& spec);
  // Exit codes in Start order; -1: killed by a signal (or by us) or never started.
  std::vector<int> WaitAll(std::chrono::duration<double> bound);
  // SIGTERM, a grace period, then SIGKILL; reaps. Idempotent.
  void KillAll();
  const std::vector<ProcessSpec>& specs() const { return specs_; }
  // Whether children[i] still runs (not yet reaped).
  bool Running(std::size_t i);
  // How often children[i] was restarted (ProcessSpec::restarts).
  int restarted(std::size_t i) const { return restarted_[i]; }
  // The signal that ended children[i] (0: it exited, or still runs).
  int signal(std::size_t i) const { return signal_[i]; }

 private:
  bool Reap(std::size_t i, bool block);
  // A child that died by a signal while the group was not stopping, with restarts left, is
  // started again; true if it was.
  bool Restart(std::size_t i);
  std::vector<ProcessSpec> specs_;
  std::vector<pid_t> pids_;
  std::vector<int> rc_;
  std::vector<int> signal_;  // the signal that ended children[i], 0: it exited
  std::vector<int> restarted_;
  std::vector<bool> done_;
  bool stopping_ = false;
};

}  // namespace ipas::cli
