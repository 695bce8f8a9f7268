#include "process_supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "herding_dds/parent_watch.hpp"

extern char** environ;

namespace experiment_runner {

std::string ChildExit::describe() const {
  std::ostringstream o;
  o << name << " (pid " << pid << ") ";
  if (signaled) {
    const char* s = strsignal(signal);
    o << "killed by signal " << signal << " (" << (s ? s : "?") << ")";
  } else {
    o << "exited with code " << exit_code;
  }
  return o.str();
}

ProcessSupervisor::~ProcessSupervisor() { stop_all(1.0); }

pid_t ProcessSupervisor::start(const std::string& name, const std::vector<std::string>& argv,
                               const std::string& log_path,
                               const std::map<std::string, std::string>& env, int stdin_fd) {
  if (argv.empty()) throw std::invalid_argument("start: empty argv");
  if (::access(argv[0].c_str(), X_OK) != 0) {
    throw std::runtime_error(name + ": cannot execute " + argv[0]);
  }
  // Everything the child needs, prepared before it starts.
  // The child asks the kernel to signal it when we die (herding_dds::exit_with_parent) and
  // checks that we are still its parent: no child outlives a runner killed by SIGKILL.
  std::map<std::string, std::string> child_env = env;
  child_env.emplace(herding_dds::kParentPidEnv, std::to_string(::getpid()));
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const std::string key = kv.substr(0, kv.find('='));
    if (!child_env.count(key)) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : child_env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, args;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& a : argv_copy) args.push_back(a.data());
  args.push_back(nullptr);
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(name + ": cannot open log " + log_path);

  // posix_spawn (vfork-like in glibc) rather than fork: no copy of this multi-threaded
  // process's page tables, which made the four starts of an episode cost tens of ms.
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  // Own group: a terminal Ctrl-C reaches only us; we forward it.
  posix_spawnattr_setpgroup(&attr, 0);
  reset_child_signals(&attr, POSIX_SPAWN_SETPGROUP);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    ::close(fd);
    throw std::runtime_error(name + ": cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  ::close(fd);
  ::setpgid(pid, pid);
  children_[pid] = {name, log_path, false};
  logs_[name] = log_path;
  return pid;
}

namespace {
double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

ChildExit make_exit(const std::string& name, pid_t pid, int status, const rusage& usage,
                    bool expected) {
  ChildExit e;
  e.name = name;
  e.pid = pid;
  e.expected = expected;
  e.user_cpu_s = seconds(usage.ru_utime);
  e.system_cpu_s = seconds(usage.ru_stime);
  if (WIFSIGNALED(status)) {
    e.signaled = true;
    e.signal = WTERMSIG(status);
  } else {
    e.exit_code = WEXITSTATUS(status);
  }
  return e;
}
}  // namespace

std::vector<ChildExit> ProcessSupervisor::poll() {
  std::vector<ChildExit> out;
  for (auto it = children_.begin(); it != children_.end();) {
    int status = 0;
    rusage usage{};
    const pid_t r = ::wait4(it->first, &status, WNOHANG, &usage);
    if (r == it->first) {
      out.push_back(make_exit(it->second.name, it->first, status, usage, it->second.stopping));
      it = children_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

bool ProcessSupervisor::kill(const std::string& name, int signal) {
  for (const auto& [pid, child] : children_) {
    if (child.name == name) return ::kill(pid, signal) == 0;
  }
  return false;
}

std::vector<ChildExit> ProcessSupervisor::stop_all(double grace_s) {
  std::vector<ChildExit> out;
  std::set<pid_t> group;
  for (auto& [pid, c] : children_) {
    c.stopping = true;
    ::kill(-pid, SIGINT);
    group.insert(pid);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  auto any_left = [&] {
    for (pid_t pid : group) {
      if (children_.count(pid)) return true;
    }
    return false;
  };
  while (any_left() && std::chrono::steady_clock::now() < deadline) {
    for (auto& e : poll()) out.push_back(e);
    // Children exit within milliseconds of the signal: poll finely (this is episode time).
    if (any_left()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (pid_t pid : group) {
    const auto it = children_.find(pid);
    if (it == children_.end()) continue;
    ::kill(-pid, SIGKILL);
    int status = 0;
    rusage usage{};
    if (::wait4(pid, &status, 0, &usage) == pid)
      out.push_back(make_exit(it->second.name, pid, status, usage, true));
    children_.erase(it);
  }
  return out;
}

std::vector<ChildExit> ProcessSupervisor::cpu_so_far() const {
  std::vector<ChildExit> out;
  const double tick_s = 1.0 / static_cast<double>(::sysconf(_SC_CLK_TCK));
  for (const auto& [pid, c] : children_) {
    ChildExit e;
    e.name = c.name;
    e.pid = pid;
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat;
    std::getline(in, stat);
    // Fields after the command name (which may hold spaces): state is field 3, utime 14,
    // stime 15, in clock ticks (proc(5)).
    const auto close = stat.rfind(')');
    if (close != std::string::npos) {
      std::istringstream fields(stat.substr(close + 2));
      std::string f;
      std::vector<std::string> v;
      while (fields >> f && v.size() < 13) v.push_back(f);
      if (v.size() == 13) {
        e.user_cpu_s = std::stod(v[11]) * tick_s;
        e.system_cpu_s = std::stod(v[12]) * tick_s;
      }
    }
    out.push_back(e);
  }
  return out;
}

std::optional<std::string> ProcessSupervisor::log_of(const std::string& name) const {
  const auto it = logs_.find(name);
  if (it == logs_.end()) return std::nullopt;
  return it->second;
}

std::string ProcessSupervisor::log_tail(const std::string& name, std::size_t lines) const {
  const auto p = log_of(name);
  if (!p) return "";
  std::ifstream in(*p);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const auto& l : tail) out += "    | " + l + "\n";
  return out;
}

void reset_child_signals(posix_spawnattr_t* attr, short flags) {
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigmask(attr, &none);
  posix_spawnattr_setsigdefault(attr, &defaults);
  posix_spawnattr_setflags(
      attr, static_cast<short>(flags | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF));
}

std::string find_executable(const std::string& package, const std::string& exe) {
  std::string var = "HERDING_" + exe + "_EXE";
  std::transform(var.begin(), var.end(), var.begin(),
                 [](unsigned char c) { return c == '-' ? '_' : std::toupper(c); });
  if (const char* v = std::getenv(var.c_str())) {
    if (*v) return v;
  }
  std::vector<std::string> prefixes;
  for (const char* env : {"AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"}) {
    if (const char* v = std::getenv(env)) {
      std::stringstream ss(v);
      std::string p;
      while (std::getline(ss, p, ':'))
        if (!p.empty()) prefixes.push_back(p);
    }
  }
  // The install tree next to this program (install/experiment_runner/bin/experiment_runner).
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto install = self.parent_path().parent_path().parent_path();
    prefixes.push_back((install / package).string());
  }
  // The colcon install tree this package was installed into (install/<package>).
  prefixes.push_back(
      (std::filesystem::path(EXPERIMENT_RUNNER_INSTALL_PREFIX).parent_path() / package).string());
  for (const auto& p : prefixes) {
    for (const auto& c : {p + "/lib/" + package + "/" + exe, p + "/bin/" + exe}) {
      if (::access(c.c_str(), X_OK) == 0) return c;
    }
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string d;
    while (std::getline(ss, d, ':')) {
      const std::string c = d + "/" + exe;
      if (::access(c.c_str(), X_OK) == 0) return c;
    }
  }
  return "";
}

}  // namespace experiment_runner
