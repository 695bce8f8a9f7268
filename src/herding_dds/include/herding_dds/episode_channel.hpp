// The line channel between a supervisor (experiment_runner) and a child it keeps across the
// episodes of a batch (ode_world, dog_agent, sheep_agent with --episodes). It is the child's
// stdin, one end of a Unix socket pair whose other end only the supervisor holds: no other
// process can send an episode command, so it needs no DDS permissions and cannot be forged
// on the bus. Commands and answers are single text lines (docs/architecture.md, "Reused
// processes"):
//   supervisor: end                               child: ended   (stats of the episode written)
//   supervisor: episode SESSION CONFIG STATS      child: ready   (next episode set up)
//   child, on any error: error TEXT, then it exits.
// End of file (the supervisor is gone) ends the child.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace herding_dds {

// A command that is not one of the protocol's; what() names the line and what was expected.
class EpisodeCommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EpisodeCommand {
  enum class Kind { kEnd, kEpisode };
  Kind kind = Kind::kEnd;
  std::uint32_t session_id = 0;  // kEpisode: the WorldState session of the next episode
  std::string config_path;       // kEpisode: this process's configuration for it
  std::string stats_path;        // kEpisode: where its counters go when it ends
};

// Parses one line (without its newline). Throws EpisodeCommandError.
EpisodeCommand parse_episode_command(const std::string& line);
// The line of `command` (without its newline); parse_episode_command reads it back.
std::string format_episode_command(const EpisodeCommand& command);

// Reads and writes newline-terminated lines on a socket or pipe it owns (closes it).
class LineChannel {
 public:
  explicit LineChannel(int fd);
  ~LineChannel();
  LineChannel(LineChannel&& other) noexcept;
  LineChannel& operator=(LineChannel&& other) noexcept;
  LineChannel(const LineChannel&) = delete;
  LineChannel& operator=(const LineChannel&) = delete;

  // A connected pair (AF_UNIX, SOCK_STREAM, close-on-exec): first for this process, second
  // for the child (the supervisor dup2()s it onto the child's stdin, then closes it).
  static std::pair<LineChannel, int> socket_pair();

  // Writes `line` and a newline; false if the other end is gone.
  bool send(const std::string& line);
  // The next line, waiting at most timeout_s (< 0: no limit). nullopt on timeout; sets
  // *closed (when given) and returns nullopt when the other end closed. Lines longer than
  // 64 KiB throw EpisodeCommandError.
  std::optional<std::string> read_line(double timeout_s, bool* closed = nullptr);
  // The next line, however long it takes, checking `stop` every 0.1 s: nullopt once the other
  // end closed or `stop()` returned true (a signal, a failed episode).
  std::optional<std::string> next_line(const std::function<bool()>& stop);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace herding_dds
