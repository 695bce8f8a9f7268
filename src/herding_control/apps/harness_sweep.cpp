// harness_sweep: success rate of the registered dog strategies over random starts on the
// point-robot harness (the agents' control path on the kinematic point world; no physics, no
// DDS), the table of docs/immune_model.md section 10. It answers "which strategy herds more
// often, before any physics" in seconds.
//
//   harness_sweep [--runs 100] [--seed 42] [--time-limit-s 90]
//                 [--strategies immune,immune-dynamic,greedy,strombom]
//                 [--cell 2x2:paper]...   (dogs x sheep : sheep model; default: the doc's four)
//                 [--random-zone] [--zone-radius-m R] [--partial] [--dump-failures DIR]
//                 [--param STRATEGY:KEY=VALUE]...
//
// Protocol: HarnessConfig defaults (arena, zone, speeds, 50 Hz, the agents' default perception
// and heading controller), strategies from the registry with default parameters, sheep from
// the registry seeded per robot as sheep_agent seeds them (make_seeded_sheep_model, agent
// seed 1), one std::mt19937 stream per cell seeded --seed, dogs uniform in x in [-1, 1],
// y in [-0.8, 0.8], sheep the same but at least 0.35 m from the zone centre, every robot
// facing the zone centre; every strategy of a cell gets the same starts. Success: every sheep
// in the zone within the time limit.
//
// --random-zone also draws the zone centre per start (uniform, the whole circle at least 0.05 m
// inside the walls; sheep then at least radius + 0.1 m from it), after the robots of that start;
// --zone-radius-m replaces the default radius; --partial adds the median (and lowest) fraction of
// the flock in the zone at the end; --dump-failures writes each failed episode's start and its
// trajectory (every 0.25 s) to DIR/<dogs>x<sheep>_<strategy>_<run>.csv, for failure analysis
// (tools/classify_failures.py).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "herding_cli/program.hpp"
#include "herding_control/point_robot_harness.hpp"
#include "herding_control/sheep_brain.hpp"
#include "herding_stats/intervals.hpp"
#include "immune_core/registry.hpp"

namespace {

struct Cell {
  int dogs = 0;
  int sheep = 0;
  std::string sheep_model;
  std::string label() const {
    return std::to_string(dogs) + " x " + std::to_string(sheep) + ", " + sheep_model + " sheep";
  }
};

// "2x3:strombom" -> {2, 3, "strombom"}; throws CLI::ValidationError naming what was expected.
Cell parse_cell(const std::string& text) {
  Cell c;
  char x = 0, colon = 0;
  std::istringstream in(text);
  if (!(in >> c.dogs >> x >> c.sheep >> colon)) c.dogs = 0;
  std::getline(in, c.sheep_model);
  if (c.dogs < 1 || c.sheep < 1 || x != 'x' || colon != ':' || c.sheep_model.empty()) {
    throw CLI::ValidationError("--cell",
                               "'" + text + "': expected DOGSxSHEEP:MODEL, e.g. 2x2:paper");
  }
  return c;
}

struct Start {
  std::vector<Eigen::Vector2d> dogs_m, sheep_m;
  herding_geometry::Circle zone;
};

struct Protocol {
  std::map<std::string, immune_core::Parameters> params;  // per strategy name
  bool random_zone = false;
  double time_limit_s = 90.0;
  std::string dump_dir;  // empty: no trajectories
};

// The starts of one cell, drawn from one stream seeded `seed` (the doc's protocol; with
// random_zone the zone is drawn after the dogs, before the sheep, of each start).
std::vector<Start> draw_starts(const Cell& cell, int runs, unsigned seed,
                               const herding_geometry::Circle& zone, const Protocol& protocol) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uy(-0.8, 0.8);
  const herding_geometry::Rect arena = herding_geometry::ArenaConfig{}.bounds;
  const double margin_m = zone.radius_m + 0.05;
  std::uniform_real_distribution<double> zx(arena.x_min_m + margin_m, arena.x_max_m - margin_m);
  std::uniform_real_distribution<double> zy(arena.y_min_m + margin_m, arena.y_max_m - margin_m);
  const double clear_m = protocol.random_zone ? zone.radius_m + 0.1 : 0.35;
  std::vector<Start> starts(static_cast<std::size_t>(runs));
  for (auto& s : starts) {
    s.zone = zone;
    for (int d = 0; d < cell.dogs; ++d) s.dogs_m.emplace_back(ux(rng), uy(rng));
    if (protocol.random_zone) {
      s.zone.x_m = zx(rng);  // x, then y: the stream's order
      s.zone.y_m = zy(rng);
    }
    for (int k = 0; k < cell.sheep; ++k) {
      Eigen::Vector2d p;
      do {
        p = {ux(rng), uy(rng)};
      } while ((p - immune_core::centre_of(s.zone)).norm() < clear_m);
      s.sheep_m.push_back(p);
    }
  }
  return starts;
}

std::unique_ptr<immune_core::DogStrategy> make_strategy(const std::string& name,
                                                        const Protocol& protocol) {
  const auto it = protocol.params.find(name);
  return immune_core::make_dog_strategy(
      name, it == protocol.params.end() ? immune_core::Parameters{} : it->second);
}

// "immune_plus:k_a=2" -> params["immune_plus"]["k_a"] = 2; throws CLI::ValidationError.
void parse_param(const std::string& text, Protocol* protocol) {
  const auto colon = text.find(':'), eq = text.find('=');
  double value = 0.0;
  std::size_t used = 0;
  try {
    if (colon != std::string::npos && eq != std::string::npos && eq > colon + 1)
      value = std::stod(text.substr(eq + 1), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || eq + 1 + used != text.size()) {
    throw CLI::ValidationError("--param",
                               "'" + text + "': expected STRATEGY:KEY=NUMBER, e.g. immune:beta=2");
  }
  protocol->params[text.substr(0, colon)][text.substr(colon + 1, eq - colon - 1)] = value;
}

struct Outcome {
  bool success = false;
  double time_s = 0.0;
  double fraction_in_zone = 0.0;
};

// One episode; with a dump directory a failed one leaves its trajectory there.
Outcome run_episode(const Cell& cell, const std::string& strategy, const Start& s, int run,
                    herding_control::HarnessConfig config, const Protocol& protocol) {
  config.arena.safety_zone = s.zone;
  herding_control::PointRobotHarness h(config);
  std::vector<std::uint32_t> ids;
  for (int d = 0; d < cell.dogs; ++d) {
    ids.push_back(static_cast<std::uint32_t>(1 + d));
    h.add_dog(ids.back(), s.dogs_m[static_cast<std::size_t>(d)], make_strategy(strategy, protocol));
  }
  for (int k = 0; k < cell.sheep; ++k) {
    const auto id = static_cast<std::uint32_t>(100 + k);
    ids.push_back(id);
    h.add_sheep(id, s.sheep_m[static_cast<std::size_t>(k)],
                herding_control::make_seeded_sheep_model({cell.sheep_model, {}},
                                                         config.sheep_agent.seed, id));
  }
  std::ostringstream trace;
  const auto sample = [&] {
    for (auto id : ids) {
      const auto& r = h.robot(id);
      trace << h.time_s() << ',' << id << ',' << (id < 100 ? "dog" : "sheep") << ','
            << r.position_m.x() << ',' << r.position_m.y() << ','
            << (id < 100 ? h.last_decision(id).target_sheep_id : 0u) << '\n';
    }
  };
  const int every = std::max(1, static_cast<int>(std::lround(0.25 / config.dt_s)));
  Outcome out;
  while (h.time_s() < protocol.time_limit_s && !h.all_sheep_in_zone()) {
    h.step();
    if (!protocol.dump_dir.empty() && h.tick() % static_cast<std::uint64_t>(every) == 0) sample();
  }
  out.success = h.all_sheep_in_zone();
  out.time_s = h.time_s();
  int in = 0;
  for (int k = 0; k < cell.sheep; ++k) in += h.sheep_in_zone(static_cast<std::uint32_t>(100 + k));
  out.fraction_in_zone = static_cast<double>(in) / cell.sheep;
  if (!out.success && !protocol.dump_dir.empty()) {
    const std::string path = protocol.dump_dir + "/" + std::to_string(cell.dogs) + "x" +
                             std::to_string(cell.sheep) + "_" + strategy + "_" +
                             std::to_string(run) + ".csv";
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path);
    f << "# zone " << s.zone.x_m << ' ' << s.zone.y_m << ' ' << s.zone.radius_m
      << "\nt_s,id,role,x_m,y_m,target\n"
      << trace.str();
  }
  return out;
}

// One table cell: `strategy` from every start of `cell`.
void print_strategy(const Cell& cell, const std::string& strategy, const std::vector<Start>& starts,
                    const herding_control::HarnessConfig& config, const Protocol& protocol,
                    bool partial) {
  const int runs = static_cast<int>(starts.size());
  int ok = 0;
  double time_sum_s = 0.0;
  std::vector<double> fractions;
  for (int run = 0; run < runs; ++run) {
    const Outcome o =
        run_episode(cell, strategy, starts[static_cast<std::size_t>(run)], run, config, protocol);
    fractions.push_back(o.fraction_in_zone);
    if (o.success) {
      ++ok;
      time_sum_s += o.time_s;
    }
  }
  const auto w =
      herding_stats::wilson_interval(static_cast<std::size_t>(ok), static_cast<std::size_t>(runs));
  std::printf(" %.0f %% [%.0f, %.0f]", 100.0 * ok / runs, 100.0 * w.low, 100.0 * w.high);
  if (ok) {
    std::printf(", %.1f s", time_sum_s / ok);
  } else {
    std::printf(", -");
  }
  if (partial) {
    const double median = herding_stats::quantile(fractions, 0.5);
    const double lowest = *std::min_element(fractions.begin(), fractions.end());
    std::printf(", in zone %.0f %% (min %.0f %%)", 100.0 * median, 100.0 * lowest);
  }
}

// The program; main() reports an exception that escapes it (its command-line set-up is
// outside its own handlers) and exits non-zero instead of calling std::terminate.
int run_main(int argc, char** argv) {
  CLI::App app{"harness_sweep: success rate of dog strategies over random starts (point robots)"};
  int runs = 100;
  unsigned seed = 42;
  double time_limit_s = 90.0;
  std::vector<std::string> strategies{"immune", "immune-dynamic", "greedy", "strombom"};
  std::vector<std::string> cell_texts{"1x1:paper", "2x2:paper", "3x3:paper", "2x3:strombom"};
  app.add_option("--runs", runs, "random starts per cell")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of each cell's start generator");
  app.add_option("--time-limit-s", time_limit_s, "give up after this much sim time [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--strategies", strategies, "dog strategies (registry names)")->delimiter(',');
  app.add_option("--cell", cell_texts, "DOGSxSHEEP:SHEEP_MODEL (repeatable)");
  Protocol protocol;
  double zone_radius_m = 0.0;
  bool partial = false;
  app.add_flag("--random-zone", protocol.random_zone, "draw the zone centre per start too");
  app.add_option("--zone-radius-m", zone_radius_m, "zone radius [m]")
      ->check(CLI::PositiveNumber)
      ->default_str("the harness's");
  app.add_flag("--partial", partial,
               "also report the fraction of the flock in the zone at the end");
  app.add_option("--dump-failures", protocol.dump_dir, "write failed episodes' trajectories here")
      ->check(CLI::ExistingDirectory);
  std::vector<std::string> param_texts;
  app.add_option("--param", param_texts, "STRATEGY:KEY=VALUE, a strategy parameter (repeatable)");
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;
  protocol.time_limit_s = time_limit_s;

  try {
    std::vector<Cell> cells;
    for (const auto& t : cell_texts) cells.push_back(parse_cell(t));
    for (const auto& t : param_texts) parse_param(t, &protocol);
    // Unknown names fail here, before minutes of runs.
    for (const auto& s : strategies) make_strategy(s, protocol);
    for (const auto& c : cells) immune_core::make_sheep_model(c.sheep_model);

    herding_control::HarnessConfig config;
    if (zone_radius_m > 0.0) config.arena.safety_zone.radius_m = zone_radius_m;
    std::printf("| dogs x sheep | %s |\n|---|",
                [&] {
                  std::string h;
                  for (const auto& s : strategies) h += (h.empty() ? "" : " | ") + s;
                  return h;
                }()
                    .c_str());
    for (std::size_t i = 0; i < strategies.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (const auto& cell : cells) {
      const std::vector<Start> starts =
          draw_starts(cell, runs, seed, config.arena.safety_zone, protocol);
      std::printf("| %s |", cell.label().c_str());
      for (const auto& strategy : strategies) {
        print_strategy(cell, strategy, starts, config, protocol, partial);
        std::printf(" |");
        std::fflush(stdout);
      }
      std::printf("\n");
    }
    std::printf(
        "\n(success %% of %d starts [95 %% Wilson interval], mean time of the successes; "
        "seed %u, limit %.0f s, zone %s, radius %.2f m)\n",
        runs, seed, time_limit_s, protocol.random_zone ? "random" : "fixed",
        config.arena.safety_zone.radius_m);
    return 0;
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "harness_sweep: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("harness_sweep", run_main, argc, argv);
}
