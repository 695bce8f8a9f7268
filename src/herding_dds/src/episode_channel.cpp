#include "herding_dds/episode_channel.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>
#include <vector>

namespace herding_dds {

namespace {
constexpr std::size_t kMaxLine = 65536;  // 64 KiB

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}
}  // namespace

EpisodeCommand parse_episode_command(const std::string& line) {
  const std::vector<std::string> w = words(line);
  const std::string quoted = "episode command '" + line.substr(0, 200) + "': ";
  if (w.empty()) throw EpisodeCommandError(quoted + "empty, expected 'end' or 'episode ...'");
  EpisodeCommand c;
  if (w[0] == "end") {
    if (w.size() != 1) throw EpisodeCommandError(quoted + "'end' takes no arguments");
    return c;
  }
  if (w[0] != "episode") {
    throw EpisodeCommandError(quoted + "unknown command '" + w[0] +
                              "', expected 'end' or 'episode'");
  }
  if (w.size() != 4) {
    throw EpisodeCommandError(quoted + "expected 'episode SESSION CONFIG STATS' (4 words, got " +
                              std::to_string(w.size()) + ")");
  }
  c.kind = EpisodeCommand::Kind::kEpisode;
  std::size_t used = 0;
  unsigned long long session = 0;
  try {
    session = std::stoull(w[1], &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != w[1].size() || w[1][0] == '-' || session == 0 ||
      session > 0xFFFFFFFFULL) {
    throw EpisodeCommandError(quoted + "SESSION '" + w[1] + "' is not a session id (1..2^32-1)");
  }
  c.session_id = static_cast<std::uint32_t>(session);
  c.config_path = w[2];
  c.stats_path = w[3];
  return c;
}

std::string format_episode_command(const EpisodeCommand& c) {
  if (c.kind == EpisodeCommand::Kind::kEnd) return "end";
  return "episode " + std::to_string(c.session_id) + " " + c.config_path + " " + c.stats_path;
}

LineChannel::LineChannel(int fd) : fd_(fd) {}

LineChannel::~LineChannel() {
  if (fd_ >= 0) ::close(fd_);
}

LineChannel::LineChannel(LineChannel&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)) {}

LineChannel& LineChannel::operator=(LineChannel&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

std::pair<LineChannel, int> LineChannel::socket_pair() {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
  }
  return {LineChannel(fds[0]), fds[1]};
}

bool LineChannel::send(const std::string& line) {
  const std::string data = line + "\n";
  std::size_t sent = 0;
  while (sent < data.size()) {
    // MSG_NOSIGNAL: a gone child is a false return, not a SIGPIPE for the supervisor.
    const ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) {
      const ssize_t w = ::write(fd_, data.data() + sent, data.size() - sent);  // a pipe
      if (w <= 0) return false;
      sent += static_cast<std::size_t>(w);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

std::optional<std::string> LineChannel::read_line(double timeout_s, bool* closed) {
  using Clock = std::chrono::steady_clock;
  if (closed) *closed = false;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(0.0, timeout_s)));
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (buffer_.size() > kMaxLine) {
      throw EpisodeCommandError("episode channel: a line longer than 64 KiB");
    }
    int wait_ms = -1;
    if (timeout_s >= 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() < 0) return std::nullopt;
      wait_ms = static_cast<int>(left.count()) + 1;
    }
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0)
      throw std::runtime_error(std::string("episode channel: poll: ") + std::strerror(errno));
    if (r == 0) {
      if (timeout_s >= 0 && Clock::now() >= deadline) return std::nullopt;
      continue;
    }
    char chunk[4096];
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (closed) *closed = true;
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

std::optional<std::string> LineChannel::next_line(const std::function<bool()>& stop) {
  for (;;) {
    bool closed = false;
    auto line = read_line(0.1, &closed);
    if (line) return line;
    if (closed || stop()) return std::nullopt;
  }
}

}  // namespace herding_dds
