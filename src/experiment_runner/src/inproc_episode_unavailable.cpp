// Built when immune_core or ode_world was not found at configure time.
#include "experiment_runner/inproc_episode.hpp"

namespace experiment_runner {

bool inproc_available() { return false; }

EpisodeResult run_inproc_episode(const Scenario&, const InprocEpisodeOptions&) {
  EpisodeResult r;
  r.outcome = Outcome::kError;
  r.report =
      "--inproc is unavailable: experiment_runner was built without immune_core and/or "
      "ode_world (build them, then rebuild experiment_runner)\n";
  return r;
}

}  // namespace experiment_runner
