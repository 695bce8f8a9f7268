#include "test_sample_support.hpp"

#include <poll.h>
#include <spawn.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

extern char** environ;

namespace herding_dds_test {

int spawn(const char* const* argv) {
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    throw std::runtime_error(std::string("posix_spawn failed for ") + argv[0]);
  }
  return pid;
}

int spawn_reading_stdout(const char* const* argv, int* stdout_fd) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = 0;
  const int rc =
      posix_spawn(&pid, argv[0], &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error(std::string("posix_spawn failed for ") + argv[0]);
  }
  *stdout_fd = fds[0];
  return pid;
}

bool wait_for_line(int fd, const std::string& line, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string pending;
  for (;;) {
    const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             deadline - std::chrono::steady_clock::now())
                             .count();
    if (left_ms <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left_ms)) <= 0) continue;
    char buf[256];
    const ssize_t n = read(fd, buf, sizeof(buf));
    if (n <= 0) return false;  // the child closed its stdout (exited) without the line
    pending.append(buf, static_cast<std::size_t>(n));
    for (std::size_t eol; (eol = pending.find('\n')) != std::string::npos;) {
      if (pending.compare(0, eol, line) == 0 && eol == line.size()) return true;
      pending.erase(0, eol + 1);
    }
  }
}

const char* peer_path() {
  const char* path = std::getenv("HERDING_DDS_TEST_PEER");
  if (!path) throw std::runtime_error("HERDING_DDS_TEST_PEER is not set (run through ctest)");
  return path;
}

}  // namespace herding_dds_test
