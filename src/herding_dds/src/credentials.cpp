#include "herding_dds/credentials.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace herding_dds {
namespace {

// What make-security writes to DIR/layout: the permissions' layout this code reads. A folder
// made before (commands and signals in any partition) is made again: its dogs would
// otherwise be refused their partitions (writer_identities.hpp).
constexpr const char* kLayout = "identity-partitions";

bool current_layout(const std::string& dir) {
  std::ifstream f(dir + "/layout");
  std::string line;
  return std::getline(f, line) && line == kLayout;
}

bool complete(const std::string& dir, const std::vector<std::string>& identities) {
  if (!current_layout(dir)) return false;
  for (const auto& id : identities) {
    try {
      check_security_files({dir, id});
    } catch (const std::runtime_error&) {
      return false;
    }
  }
  return true;
}

// flock on DIR/.lock for the life of the object: one maker at a time.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir)
      : fd_(::open((dir + "/.lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0600)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) {
      throw std::runtime_error("DDS Security: cannot lock " + dir + "/.lock");
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

// $HERDING_MAKE_SECURITY_EXE, else lib/herding_dds/make-security under AMENT_PREFIX_PATH /
// CMAKE_PREFIX_PATH, else where this package was installed.
std::string make_security_program() {
  if (const char* v = std::getenv("HERDING_MAKE_SECURITY_EXE"); v && *v) return v;
  std::vector<std::string> candidates;
  for (const char* var : {"AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"}) {
    if (const char* v = std::getenv(var)) {
      std::stringstream ss(v);
      for (std::string p; std::getline(ss, p, ':');) {
        if (!p.empty()) candidates.push_back(p + "/lib/herding_dds/make-security");
      }
    }
  }
  candidates.push_back(HERDING_DDS_MAKE_SECURITY);
  for (const auto& c : candidates) {
    if (::access(c.c_str(), X_OK) == 0) return c;
  }
  return "";
}

std::string tail_of(const std::string& path, std::size_t max_bytes = 2000) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  return s.size() > max_bytes ? s.substr(s.size() - max_bytes) : s;
}

// Runs argv with stdout and stderr into `log`; a description of how it ended ("" when it
// exited 0).
std::string run_logged(const std::vector<std::string>& argv, const std::string& log,
                       double timeout_s) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return "cannot start " + argv[0];
  int status = 0;
  // openssl makes a key pair and signs two documents per identity: well under a second each.
  const int polls = static_cast<int>(timeout_s / 0.02);
  for (int i = 0; i < polls; ++i) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
      return WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                               : "signal " + std::to_string(WTERMSIG(status));
    }
    ::usleep(20000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return "still running after " + std::to_string(static_cast<int>(timeout_s)) + " s";
}

}  // namespace

std::string default_security_dir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  std::string base;
  if (xdg && *xdg) {
    base = xdg;
  } else if (home && *home) {
    base = std::string(home) + "/.cache";
  } else {
    base = "/tmp/herding-" + std::to_string(::getuid());
  }
  return base + "/herding/dds-security";
}

std::string security_dir_or_default(const std::string& explicit_dir) {
  std::string dir = explicit_dir;
  if (dir.empty()) {
    const char* env = std::getenv(kSecurityDirEnv);
    dir = env && *env ? env : default_security_dir();
  }
  return std::filesystem::absolute(dir).lexically_normal().string();
}

void ensure_identities(const std::string& dir, const std::vector<std::string>& identities,
                       const std::vector<std::uint32_t>& dog_ids) {
  if (complete(dir, identities)) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("DDS Security: cannot create " + dir + ": " + ec.message());
  FolderLock lock(dir);
  if (complete(dir, identities)) return;  // another process made them meanwhile
  const std::string maker = make_security_program();
  if (maker.empty()) {
    throw std::runtime_error(
        "DDS Security: herding_dds' make-security not found (build herding_dds, or run with "
        "--insecure)");
  }
  std::vector<std::string> argv = {maker, dir};
  if (!dog_ids.empty()) {
    std::string dogs;
    for (const auto id : dog_ids) dogs += (dogs.empty() ? "" : ",") + std::to_string(id);
    argv.push_back("--dogs");
    argv.push_back(dogs);
  }
  const std::string log = dir + "/make-security.log";
  const std::string failed = run_logged(argv, log, 120.0);
  if (!failed.empty() || !complete(dir, identities)) {
    throw std::runtime_error("DDS Security: making the credentials in " + dir +
                             " failed: " + (failed.empty() ? "identities still missing" : failed) +
                             "\n" + tail_of(log) + "(or run with --insecure for an unsecured bus)");
  }
}

std::optional<SecurityFiles> secure_this_program(const ProgramSecurity& s) {
  if (s.insecure) {
    ::unsetenv(kSecurityDirEnv);
    ::unsetenv(kIdentityEnv);
    std::fprintf(stderr,
                 "%s: WARNING: --insecure: an unsecured DDS bus. Anyone who can reach this "
                 "network can %s.\n",
                 s.program.c_str(), s.insecure_risk.c_str());
    return std::nullopt;
  }
  const std::string dir = security_dir_or_default("");
  const char* named = std::getenv(kIdentityEnv);
  const std::string identity = named && *named ? named : s.identity;
  ensure_identities(dir, {identity}, s.dog_ids);
  ::setenv(kSecurityDirEnv, dir.c_str(), 1);
  ::setenv(kIdentityEnv, identity.c_str(), 1);
  SecurityFiles files{dir, identity};
  check_security_files(files);
  return files;
}

}  // namespace herding_dds
