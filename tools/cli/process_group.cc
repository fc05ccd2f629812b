#include "process_group.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "transport/shutdown.h"

extern char** environ;

namespace ipas::cli {

using Clock = std::chrono::steady_clock;

ProcessGroup::~ProcessGroup() { KillAll(); }

namespace {

// The program to exec: `program` itself when it names a path, else the first executable of that
// name on PATH; "" when there is none.
std::string ResolveProgram(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* env = std::getenv("PATH");
  std::string path = env != nullptr ? env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = path.find(':', start);
    std::string dir = path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) return "";
    start = end + 1;
  }
}

// Starts argv with stdout and stderr appended to log_file (if any); the child gets death_signal
// when this thread ends (PR_SET_PDEATHSIG). 0, or the errno of what failed (the exec's too).
int Spawn(const std::vector<std::string>& argv, const std::string& log_file, int death_signal,
          pid_t* pid) {
  if (argv.empty()) return EINVAL;
  // Everything the child needs is made here: between fork and exec only async-signal-safe calls.
  const std::string program = ResolveProgram(argv[0]);
  if (program.empty()) return ENOENT;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int report[2];  // the exec's errno, back to us; closed by a successful exec (O_CLOEXEC)
  if (pipe2(report, O_CLOEXEC) != 0) return errno;
  const pid_t parent = getpid();
  const pid_t child = fork();
  if (child < 0) {
    const int err = errno;
    close(report[0]);
    close(report[1]);
    return err;
  }
  if (child == 0) {
    int err = 0;
    if (prctl(PR_SET_PDEATHSIG, death_signal) != 0) err = errno;
    // The launcher may have died before the prctl: then no signal will come.
    if (err == 0 && getppid() != parent) _exit(127);
    if (err == 0 && !log_file.empty()) {
      const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) err = errno;
      if (fd > 2) close(fd);
    }
    if (err == 0) {
      execve(program.c_str(), args.data(), environ);
      err = errno;
    }
    ssize_t ignored = write(report[1], &err, sizeof err);
    (void)ignored;
    _exit(127);
  }
  close(report[1]);
  int err = 0;
  ssize_t n;
  do {
    n = read(report[0], &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitpid(child, nullptr, 0);
    return err;
  }
  *pid = child;
  return 0;
}

}  // namespace

bool ProcessGroup::Start(const ProcessSpec& spec) {
  pid_t pid = -1;
  const int err = Spawn(spec.argv, spec.log_file, spec.stop_signal, &pid);
  const char* program = spec.argv.empty() ? "" : spec.argv[0].c_str();
  specs_.push_back(spec);
  pids_.push_back(err == 0 ? pid : -1);
  rc_.push_back(-1);
  signal_.push_back(0);
  restarted_.push_back(0);
  done_.push_back(err != 0);
  if (err != 0) {
    std::fprintf(stderr, "ipas: cannot start %s (%s): %s\n", spec.name.c_str(), program,
                 std::strerror(err));
    return false;
  }
  return true;
}

bool ProcessGroup::Restart(std::size_t i) {
  const ProcessSpec& s = specs_[i];
  if (stopping_ || transport::ShutdownRequested() || signal_[i] == 0 || restarted_[i] >= s.restarts)
    return false;
  std::vector<std::string> argv = s.argv;
  argv.insert(argv.end(), s.restart_args.begin(), s.restart_args.end());
  pid_t pid = -1;
  const int n = restarted_[i] + 1;
  if (s.pass_restart_count) {
    argv.push_back("--restart-count");
    argv.push_back(std::to_string(n));
  }
  std::fprintf(stderr, "ipas: %s died (signal %d); restarting it (%d of %d)\n", s.name.c_str(),
               signal_[i], n, s.restarts);
  if (Spawn(argv, s.log_file, s.stop_signal, &pid) != 0) {
    std::fprintf(stderr, "ipas: cannot restart %s\n", s.name.c_str());
    return false;  // stays done: Reap does not look at it again
  }
  restarted_[i] = n;
  pids_[i] = pid;
  rc_[i] = -1;
  signal_[i] = 0;
  done_[i] = false;
  return true;
}

bool ProcessGroup::Reap(std::size_t i, bool block) {
  if (done_[i]) return true;
  int st = 0;
  const pid_t r = waitpid(pids_[i], &st, block ? 0 : WNOHANG);
  if (r == pids_[i] || (r < 0 && errno == ECHILD)) {
    done_[i] = true;
    rc_[i] = r == pids_[i] && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    signal_[i] = r == pids_[i] && WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    if (!block && Restart(i)) return false;
  }
  return done_[i];
}

bool ProcessGroup::Running(std::size_t i) { return !Reap(i, false); }

std::vector<int> ProcessGroup::WaitAll(std::chrono::duration<double> bound) {
  // A SIGINT/SIGTERM to the launcher stops the children instead of orphaning them.
  transport::InstallShutdownHandlers();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(bound);
  auto all_done = [&] {
    bool all = true;
    for (std::size_t i = 0; i < pids_.size(); ++i) all = Reap(i, false) && all;
    return all;
  };
  while (!all_done() && Clock::now() < deadline && !transport::ShutdownRequested())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!all_done()) {
    if (transport::ShutdownRequested())
      std::fprintf(stderr, "ipas: interrupted: stopping the mission processes\n");
    else
      std::fprintf(stderr, "ipas: the mission processes did not finish within %.0f s: stopping "
                           "them\n", bound.count());
  }
  KillAll();
  return rc_;
}

void ProcessGroup::KillAll() {
  stopping_ = true;
  // The requested signal first (the processes delete their DDS participants and /dev/shm files),
  // then SIGTERM, then SIGKILL, each with a bounded grace period.
  for (int round = 0; round < 3; ++round) {
    bool any = false;
    for (std::size_t i = 0; i < pids_.size(); ++i) {
      if (Reap(i, false)) continue;
      any = true;
      const int sig = round == 0 ? specs_[i].stop_signal : (round == 1 ? SIGTERM : SIGKILL);
      kill(pids_[i], sig);
    }
    if (!any) return;
    for (int k = 0; k < 300; ++k) {
      bool all = true;
      for (std::size_t i = 0; i < pids_.size(); ++i) all = Reap(i, false) && all;
      if (all) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  for (std::size_t i = 0; i < pids_.size(); ++i) Reap(i, true);
}

}  // namespace ipas::cli
