// Starts child processes (own process group each, stdout/stderr to log files), notices when
// one exits, and stops them all: SIGINT, then SIGKILL after a grace period. Never blocks
// forever: every wait has a deadline.
#pragma once

#include <spawn.h>
#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace experiment_runner {

struct ChildExit {
  std::string name;
  pid_t pid = 0;
  int exit_code = 0;  // valid when !signaled
  int signal = 0;     // valid when signaled
  bool signaled = false;
  bool expected = false;  // we stopped it
  // CPU the child (and any children it reaped) used, from wait4's rusage: where an episode's
  // time goes when every core is busy.
  double user_cpu_s = 0.0;
  double system_cpu_s = 0.0;
  std::string describe()
      const;  // "dog_agent[1] (pid 123) exited with code 2" / "killed by SIGSEGV"
  bool clean() const { return !signaled && exit_code == 0; }
};

class ProcessSupervisor {
 public:
  ProcessSupervisor() = default;
  ~ProcessSupervisor();  // stop_all()
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  // Starts argv[0] with `env` added to the environment; output goes to log_path; `stdin_fd`
  // (>= 0) becomes its stdin (an episode channel's child end; the caller closes its copy).
  // Throws std::runtime_error if the program cannot be started.
  pid_t start(const std::string& name, const std::vector<std::string>& argv,
              const std::string& log_path, const std::map<std::string, std::string>& env = {},
              int stdin_fd = -1);
  // The CPU each running child has used so far (from /proc; a child that cannot be read
  // counts 0), as ChildExit records that are not exits: name, pid and CPU only.
  std::vector<ChildExit> cpu_so_far() const;
  // Sends `signal` to the running child called `name`; false if there is none.
  bool kill(const std::string& name, int signal);
  // Reaps children that exited since the last call (non-blocking).
  std::vector<ChildExit> poll();
  // SIGINT to every running child, SIGKILL to those still alive after grace_s. Returns their
  // exits (marked expected).
  std::vector<ChildExit> stop_all(double grace_s = 3.0);
  std::size_t running() const { return children_.size(); }
  std::optional<std::string> log_of(const std::string& name) const;
  // Last lines of a child's log (for crash reports).
  std::string log_tail(const std::string& name, std::size_t lines = 15) const;

 private:
  struct Child {
    std::string name, log;
    bool stopping = false;
  };

  std::map<pid_t, Child> children_;
  std::map<std::string, std::string> logs_;
};

// Locates an executable of a colcon package: $HERDING_<NAME>_EXE, then
// <prefix>/lib/<package>/<exe> and <prefix>/bin/<exe> for each prefix in AMENT_PREFIX_PATH /
// CMAKE_PREFIX_PATH and the install tree next to this program, then PATH. Empty if not found.
std::string find_executable(const std::string& package, const std::string& exe);

// Sets `attr` so a spawned child starts with SIGINT/SIGTERM unblocked and default: the runner
// may block them in every thread (herding_dds::ShutdownSignal). `flags`: further
// POSIX_SPAWN_* flags to set with them.
void reset_child_signals(posix_spawnattr_t* attr, short flags = 0);

}  // namespace experiment_runner
