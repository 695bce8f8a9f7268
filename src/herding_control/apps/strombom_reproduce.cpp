// strombom_reproduce: Strömbom et al. 2014's single-shepherd simulations (J. R. Soc. Interface
// 11:20140719) on the point-robot harness, in the paper's own units: one length unit per metre
// of their field, one agent step per second (dt = 1 s), sheep step delta = 1, dog step
// delta_s = 1.5, r_s = 65, r_a = 2, h = 0.5, c = 1.05, rho_a = 2, rho_s = 1, e = 0.3, grazing
// probability 0.05 per step, the shepherd's f(N) = r_a N^(2/3), driving r_a sqrt(N) behind the
// centre, collecting r_a behind the furthest sheep, stopping within 3 r_a of any sheep.
//
//   strombom_reproduce [--runs 50] [--seed 1] [--flock 1,5,10,20,50] [--n-fraction 1]
//                      [--n K] [--max-steps 8000]
//
// Start: N sheep uniform in the upper right quarter [75, 150]^2 of the 150 x 150 field, the
// shepherd uniform in the lower left quarter [0, 75]^2, the target at the origin; the plane is
// open (walls 500 units away). Success: every sheep within f(N) + 5 r_a of the target within
// --max-steps. n (neighbours a sheep attends to) is --n if given, else round(n_fraction (N-1)).
// Agents are the harness's differential-drive robots with an unlimited turn rate (heading gain
// 1/dt), so a robot reaches its new heading within the step and drives at |v| cos(turn).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "herding_cli/program.hpp"
#include "herding_control/point_robot_harness.hpp"
#include "herding_control/sheep_brain.hpp"
#include "herding_stats/intervals.hpp"
#include "immune_core/registry.hpp"

namespace {

constexpr double kRa = 2.0;  // r_a, the agents' interaction distance

herding_control::HarnessConfig paper_world(double target_radius) {
  herding_control::HarnessConfig c;
  c.dt_s = 1.0;
  c.dog_max_speed_mps = 1.5;
  c.sheep_max_speed_mps = 1.0;
  c.max_angular_radps = 1e3;
  c.robot_radius_m = 0.01;  // point agents: only the walls use it
  c.resolve_overlaps = false;
  c.pen_sheep_in_zone = false;
  c.dog_perception_range_m = 1e4;
  c.sheep_perception_range_m = 1e4;  // r_s is the sheep model's own parameter
  c.arena.bounds = {-500.0, 650.0, -500.0, 650.0};
  c.arena.safety_zone = {0.0, 0.0, target_radius};
  for (herding_control::AgentConfig* a : {&c.dog_agent, &c.sheep_agent}) {
    a->control.heading_gain = 1.0 / c.dt_s;
    a->control.allow_reverse = false;
    a->control.default_dt_s = c.dt_s;
  }
  return c;
}

struct Row {
  int ok = 0;
  std::vector<double> steps;
};

Row run_flock(int N, int n, int runs, unsigned seed, int max_steps) {
  const double f_N = kRa * std::pow(N, 2.0 / 3.0);
  const herding_control::HarnessConfig config = paper_world(f_N + 5.0 * kRa);
  const immune_core::Parameters dog{
      {"r_a_m", kRa}, {"stop_factor", 3.0}, {"max_speed_mps", 1.5}, {"lookahead_s", 1.0}};
  const immune_core::Parameters sheep{{"r_s_m", 65.0},
                                      {"r_a_m", kRa},
                                      {"h", 0.5},
                                      {"c", 1.05},
                                      {"rho_a", 2.0},
                                      {"rho_s", 1.0},
                                      {"e", 0.3},
                                      {"max_speed_mps", 1.0},
                                      {"graze_probability", 0.05},
                                      {"graze_speed_mps", 1.0},
                                      {"n_neighbours", static_cast<double>(n)}};
  std::mt19937 rng(seed + static_cast<unsigned>(N));
  std::uniform_real_distribution<double> upper(75.0, 150.0), lower(0.0, 75.0);
  Row row;
  for (int r = 0; r < runs; ++r) {
    herding_control::PointRobotHarness h(config);
    h.add_dog(1, {lower(rng), lower(rng)}, immune_core::make_dog_strategy("strombom", dog));
    for (int k = 0; k < N; ++k) {
      const auto id = static_cast<std::uint32_t>(100 + k);
      const Eigen::Vector2d p(upper(rng), upper(rng));
      h.add_sheep(id, p,
                  herding_control::make_seeded_sheep_model(
                      {"strombom", sheep}, static_cast<std::uint64_t>(seed) * 7919 + r, id));
    }
    if (h.run_until_all_in_zone(static_cast<double>(max_steps))) {
      ++row.ok;
      row.steps.push_back(h.time_s());
    }
  }
  return row;
}

// The program; main() reports an exception that escapes it (its command-line set-up is
// outside its own handlers) and exits non-zero instead of calling std::terminate.
int run_main(int argc, char** argv) {
  CLI::App app{"strombom_reproduce: Strömbom et al. 2014's single shepherd in its own units"};
  int runs = 50, max_steps = 8000, n_fixed = -1;
  unsigned seed = 1;
  double n_fraction = 1.0;
  std::vector<int> flocks{1, 5, 10, 20, 50};
  app.add_option("--runs", runs, "simulations per flock size")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the start generator (and the sheep's noise)");
  app.add_option("--flock", flocks, "flock sizes N")->delimiter(',')->check(CLI::PositiveNumber);
  app.add_option("--n-fraction", n_fraction, "n = round(fraction * (N - 1)) unless --n")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--n", n_fixed, "n nearest neighbours, the same for every N")
      ->check(CLI::NonNegativeNumber)
      ->default_str("from --n-fraction");
  app.add_option("--max-steps", max_steps, "time limit in agent steps")->check(CLI::PositiveNumber);
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;
  try {
    std::printf(
        "| N | n | success | 95%% Wilson | steps to herd median [IQR] |\n|---|---|---|---|---|\n");
    for (int N : flocks) {
      const int n = n_fixed >= 0 ? std::min(n_fixed, N - 1)
                                 : static_cast<int>(std::lround(n_fraction * (N - 1)));
      const Row row = run_flock(N, n, runs, seed, max_steps);
      const auto w = herding_stats::wilson_interval(static_cast<std::size_t>(row.ok),
                                                    static_cast<std::size_t>(runs));
      std::printf("| %d | %d | %.0f%% | %.0f-%.0f%% |", N, n, 100.0 * row.ok / runs, 100.0 * w.low,
                  100.0 * w.high);
      if (row.ok) {
        std::printf(" %.0f [%.0f-%.0f] |\n", herding_stats::quantile(row.steps, 0.5),
                    herding_stats::quantile(row.steps, 0.25),
                    herding_stats::quantile(row.steps, 0.75));
      } else {
        std::printf(" - |\n");
      }
      std::fflush(stdout);
    }
    std::printf("\n(%d runs per N, seed %u, limit %d steps)\n", runs, seed, max_steps);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "strombom_reproduce: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("strombom_reproduce", run_main, argc, argv);
}
