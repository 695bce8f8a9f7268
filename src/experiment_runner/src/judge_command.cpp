#include "judge_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "recording_judge.hpp"
#include "result_writer.hpp"

namespace experiment_runner {

namespace fs = std::filesystem;

namespace {

// The recording's folder, unless the run that made it wrote its own summary there.
std::string output_folder(const JudgeOptions& o) {
  if (!o.out_dir.empty()) return o.out_dir;
  const fs::path dir = fs::absolute(o.recording).parent_path();
  std::ifstream existing(dir / "summary.json");
  if (existing) {
    nlohmann::json summary = nlohmann::json::parse(existing, nullptr, false);
    if (!summary.is_object() || summary.value("mode", "") != "recording") {
      throw std::runtime_error((dir / "summary.json").string() +
                               " is a run's own result: give judge an --out folder");
    }
  }
  return dir.string();
}

}  // namespace

Outcome judge_command(const JudgeOptions& o) {
  EpisodeRequest request;
  request.seed = o.seed;
  request.strategy = o.strategy;
  const EpisodePlan plan = plan_episode(load_scenario(o.scenario), request);
  const std::string out = output_folder(o);
  const JudgedRecording judged = judge_recording(o.recording, plan);
  const ResultWriter results(out);
  results.write_episode(*judged.monitor, {{"recording", judged.recording}});
  bool figures = false;
  if (o.figures) figures = results.plot(find_plot_script("plot_episode.py"));
  if (!o.quiet) {
    std::cout << judged.monitor->text_summary() << "judged " << o.recording << " ("
              << judged.recording["world_states"] << " world states, "
              << judged.recording["time"].get<std::string>() << ")\nresults: " << out
              << "/ (summary.json, trajectories.csv, events.jsonl" << (figures ? ", figures/" : "")
              << ")\n";
  }
  return judged.monitor->outcome();
}

}  // namespace experiment_runner
