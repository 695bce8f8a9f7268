#include "experiment_runner/result_writer.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace experiment_runner {

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::filesystem::path p(path);
  const std::string tmp =
      (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid())))
          .string();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": rename failed: " + err);
  }
}

ResultWriter::ResultWriter(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_ + ": cannot create: " + ec.message());
}

void ResultWriter::write_atomic(const std::string& name, const std::string& content) const {
  write_file_atomic(dir_ + "/" + name, content);
}

void ResultWriter::write_episode(const EpisodeMonitor& monitor, const nlohmann::json& extra) const {
  auto summary = monitor.summary();
  if (extra.is_object()) summary.update(extra);
  // Data files first, summary last: a summary.json present means the rest is complete.
  write_atomic("trajectories.csv", monitor.trajectories_csv());
  write_atomic("events.jsonl", monitor.events_jsonl());
  write_atomic("summary.json", summary.dump(2) + "\n");
}

std::string find_tool(const std::string& name) {
  std::vector<std::string> candidates;
  if (const char* d = std::getenv("HERDING_TOOLS_DIR")) candidates.push_back(std::string(d) + "/" + name);
  candidates.push_back(std::string(EXPERIMENT_RUNNER_SOURCE_TOOLS_DIR) + "/" + name);
  candidates.push_back(std::string(EXPERIMENT_RUNNER_INSTALL_SHARE_DIR) + "/tools/" + name);
  for (const auto& c : candidates) {
    if (::access(c.c_str(), R_OK) == 0) return c;
  }
  return "";
}

bool ResultWriter::plot(const std::string& script_path) const {
  if (script_path.empty()) {
    std::cerr << "experiment_runner: plot script not found; no figures\n";
    return false;
  }
  const std::string cmd = "/usr/bin/python3 '" + script_path + "' '" + dir_ + "' > '" + dir_ +
                          "/plot.log' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "experiment_runner: figures failed (see " << dir_ << "/plot.log)\n";
    return false;
  }
  return true;
}

}  // namespace experiment_runner
