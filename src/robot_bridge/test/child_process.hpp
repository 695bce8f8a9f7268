// A child process for the tests that run the bridge and the emulator as programs, as on the
// field: its output goes to a log file; it is terminated (SIGTERM, then SIGKILL) on scope exit.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace robot_bridge_test {

class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log) : log_(log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool running() {
    if (pid_ <= 0) return false;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }
  // Sends `signal` and waits up to 2 s for the exit (then SIGKILL). Returns the exit code, or
  // -1 when it did not exit by itself.
  int stop(int signal = SIGTERM) {
    if (pid_ > 0) {
      kill(pid_, signal);
      for (int i = 0; i < 100 && pid_ > 0; ++i) {
        if (waitpid(pid_, &status_, WNOHANG) == pid_) pid_ = -1;
        if (pid_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (pid_ > 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status_, 0);
        pid_ = -1;
        return -1;
      }
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  std::string log_tail() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    const std::string t = s.str();
    return t.size() > 1500 ? t.substr(t.size() - 1500) : t;
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  std::string log_;
};

}  // namespace robot_bridge_test
