// Writes an episode's result files, each atomically (a temporary file in the same folder, then
// rename), so a reader never sees half a file and an interrupted run leaves whole files.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "experiment_runner/episode_monitor.hpp"

namespace experiment_runner {

class ResultWriter {
 public:
  // Creates `dir` (and parents). Throws std::runtime_error naming the path on failure.
  explicit ResultWriter(std::string dir);

  // Writes `content` to dir/name via dir/.name.tmp.<pid> and rename(2).
  void write_atomic(const std::string& name, const std::string& content) const;
  // summary.json (with `extra` merged in), trajectories.csv, events.jsonl.
  void write_episode(const EpisodeMonitor& monitor, const nlohmann::json& extra = {}) const;
  // Runs tools/plot_episode.py on the folder (figures/); returns false (and says why on
  // stderr) when python3/matplotlib or the script is unavailable. Never throws.
  bool plot(const std::string& script_path) const;

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

// Writes any file atomically (same scheme as ResultWriter::write_atomic).
void write_file_atomic(const std::string& path, const std::string& content);

// tools/plot_episode.py / plot_batch.py: $HERDING_TOOLS_DIR, then the source tree this was
// built from, then the install share folder. Empty if not found.
std::string find_tool(const std::string& name);

}  // namespace experiment_runner
