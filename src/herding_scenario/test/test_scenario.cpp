#include "herding_scenario/scenario.hpp"

#include "herding_scenario/placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace er = herding_scenario;

namespace {
const std::string kBase = R"(format_version: 1
name: t
safety_zone: {x_m: 0.75, y_m: 0.5, radius_m: 0.25}
robots:
  - {id: 1, role: dog, pose: {x_m: -0.9, y_m: 0.0}}
  - {id: 11, role: sheep, pose: {x_m: 0.0, y_m: -0.4}}
episode: {time_limit_s: 60}
)";

// Parses `text` expecting a ScenarioError; returns it.
er::ScenarioError expect_error(const std::string& text) {
  try {
    er::parse_scenario(text, "bad.yaml");
  } catch (const er::ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return er::ScenarioError("", 0, 0, "", "");
}
std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}
}  // namespace

// Tests that every shipped scenario loads, and that the paper's 2/2 scene has D1 nearer to S2
// than to S1 at the start, as in the paper's Fig. 8.
TEST(Scenario, ShippedScenariosLoad) {
  for (const std::string f :
       {"paper_1dog_1sheep", "paper_2dogs_2sheep", "physical_2dogs_1sheep", "dog_failure",
        "sheep_joins", "large_flock", "generalisation/gen_1dog_1sheep",
        "generalisation/gen_2dogs_1sheep", "generalisation/gen_2dogs_2sheep",
        "generalisation/gen_1dog_3sheep", "generalisation/gen_3dogs_5sheep",
        "generalisation/gen_4dogs_10sheep", "generalisation/gen_6dogs_50sheep",
        "generalisation/gen_2dogs_2sheep_zone_frame",
        "generalisation/paper_2dogs_2sheep_zone_frame", "generalisation/scaled_6dogs_50sheep",
        "generalisation/scaled_10dogs_100sheep", "generalisation/scaled_20dogs_300sheep"}) {
    const std::string path = std::string(SCENARIO_DIR) + "/" + f + ".yaml";
    er::Scenario s;
    ASSERT_NO_THROW(s = er::load_scenario(path)) << path;
    EXPECT_EQ(s.name, f.substr(f.find('/') + 1));
    const auto placed = er::place_robots(s, 7);
    EXPECT_EQ(placed.size(), s.robots.size());
  }
  const auto s = er::load_scenario(std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml");
  auto pos = [&](const std::string& name) {
    for (const auto& r : s.robots)
      if (r.name == name) return *r.pose;
    ADD_FAILURE() << name;
    return er::Pose{};
  };
  const auto d1 = pos("D1"), s1 = pos("S1"), s2 = pos("S2");
  EXPECT_LT(std::hypot(d1.x_m - s2.x_m, d1.y_m - s2.y_m),
            std::hypot(d1.x_m - s1.x_m, d1.y_m - s1.y_m));
  const auto large = er::load_scenario(std::string(SCENARIO_DIR) + "/large_flock.yaml");
  EXPECT_GE(large.dogs_list().size(), 5u);
  EXPECT_EQ(large.sheep_list().size(), 50u);
}

namespace {
// Sheep per square metre of the arena outside the zone's clearance disc, where they are drawn.
double starting_sheep_density(const er::Scenario& s) {
  const auto& b = s.arena.bounds;
  const double clear_m = s.arena.safety_zone.radius_m + s.placement.sheep_zone_clearance_m;
  return static_cast<double>(s.sheep_list().size()) /
         (b.length_m() * b.width_m() - M_PI * clear_m * clear_m);
}
}  // namespace

// Tests that the scaled cells keep their sizing rules (docs/scenarios.md "Scaled cells"): the
// flock's square footprints fill at most 25 % of the zone, the flock starts as dense as 3/5's
// (within 2 %), every robot places on every seed tried, the robots are planar, and the time
// limit is 3/5's scaled by the larger of the arena's width and the sheep per dog (rounded up).
TEST(Scenario, ScaledCellsKeepPackingAndDensity) {
  const auto cell_3_5 =
      er::load_scenario(std::string(SCENARIO_DIR) + "/generalisation/gen_3dogs_5sheep.yaml");
  const double density_3_5 = starting_sheep_density(cell_3_5);
  const auto width_m = [](const er::Scenario& s) {
    return s.arena.bounds.x_max_m - s.arena.bounds.x_min_m;
  };
  const auto sheep_per_dog = [](const er::Scenario& s) {
    return static_cast<double>(s.sheep_list().size()) / static_cast<double>(s.dogs_list().size());
  };
  for (const std::string f :
       {"scaled_6dogs_50sheep", "scaled_10dogs_100sheep", "scaled_20dogs_300sheep"}) {
    const auto s = er::load_scenario(std::string(SCENARIO_DIR) + "/generalisation/" + f + ".yaml");
    const double footprint_m2 = std::pow(2.0 * s.robot_radius_m, 2);
    const double zone_m2 = M_PI * std::pow(s.arena.safety_zone.radius_m, 2);
    EXPECT_LE(static_cast<double>(s.sheep_list().size()) * footprint_m2 / zone_m2, 0.25) << f;
    EXPECT_NEAR(starting_sheep_density(s) / density_3_5, 1.0, 0.02) << f;
    EXPECT_EQ(s.robot_dynamics, "planar") << f;
    const double scale =
        std::max(width_m(s) / width_m(cell_3_5), sheep_per_dog(s) / sheep_per_dog(cell_3_5));
    EXPECT_GE(s.time_limit_s, cell_3_5.time_limit_s * scale - 1e-9) << f;
    EXPECT_LE(s.time_limit_s, cell_3_5.time_limit_s * scale + 60.0) << f;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      EXPECT_EQ(er::place_robots(s, seed).size(), s.robots.size()) << f << " seed " << seed;
    }
  }
}

// Tests that an unknown key is an error naming file, line and the full key path.
TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  const auto e = expect_error(
      replace(kBase, "episode: {time_limit_s: 60}", "episode: {time_limit_s: 60, hold_tim_s: 2}"));
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "episode.hold_tim_s");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("bad.yaml:7:"), std::string::npos) << e.what();
}

// Tests that a wrong type is an error naming the key and what was expected.
TEST(Scenario, WrongTypeIsAnError) {
  const auto e = expect_error(replace(kBase, "x_m: -0.9", "x_m: left"));
  EXPECT_EQ(e.key(), "robots[0].pose.x_m");
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos) << e.what();
  const auto e2 = expect_error(replace(kBase, "role: dog", "role: wolf"));
  EXPECT_EQ(e2.key(), "robots[0].role");
}

// Tests that a missing required field is an error naming it.
TEST(Scenario, MissingFieldIsAnError) {
  const auto e = expect_error(replace(kBase, "episode: {time_limit_s: 60}", "episode: {}"));
  EXPECT_EQ(e.key(), "episode.time_limit_s");
  EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
  const auto e2 =
      expect_error(replace(kBase, "safety_zone: {x_m: 0.75, y_m: 0.5, radius_m: 0.25}\n", ""));
  EXPECT_EQ(e2.key(), "safety_zone");
}

// Tests that impossible values are rejected: negative radius, robot outside the arena,
// duplicate ids, events on unknown robots, physics rate not a multiple of the control rate.
TEST(Scenario, ImpossibleValuesAreErrors) {
  EXPECT_EQ(expect_error(replace(kBase, "radius_m: 0.25", "radius_m: -0.25")).key(),
            "safety_zone.radius_m");
  const auto out = expect_error(replace(kBase, "x_m: -0.9", "x_m: -1.5"));
  EXPECT_EQ(out.key(), "robots[0].pose");
  EXPECT_NE(std::string(out.what()).find("outside the arena"), std::string::npos);
  EXPECT_EQ(out.line(), 5);
  EXPECT_EQ(expect_error(replace(kBase, "id: 11", "id: 1")).key(), "robots[1].id");
  EXPECT_EQ(expect_error(kBase + "events:\n  - {at_s: 1, action: fail, robot: 5}\n").key(),
            "events[0].robot");
  EXPECT_EQ(expect_error(kBase + "events:\n  - {at_s: 99, action: fail, robot: 1}\n").key(),
            "events[0].at_s");
  EXPECT_EQ(expect_error(kBase + "clock: {physics_rate_hz: 1000, control_rate_hz: 30}\n").key(),
            "clock.physics_rate_hz");
  EXPECT_EQ(
      expect_error(replace(kBase, "  - {id: 11, role: sheep, pose: {x_m: 0.0, y_m: -0.4}}\n", ""))
          .key(),
      "robots");  // no sheep
  EXPECT_NE(std::string(expect_error("a: [").what()).find("not valid YAML"), std::string::npos);
}

// Tests that a zone region whose circle could leave the arena, a separation that lets robots
// overlap and an unknown placement key are errors naming their key and line.
TEST(Scenario, BadPlacementIsAnError) {
  const std::string zone = "safety_zone: {x_m: 0.75, y_m: 0.5, radius_m: 0.25}";
  const auto e = expect_error(
      replace(kBase, zone,
              "safety_zone: {radius_m: 0.25, region: {x_min_m: -0.9, x_max_m: 0.8, y_min_m: 0, "
              "y_max_m: 0.1}}"));
  EXPECT_EQ(e.key(), "safety_zone.region");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("reaches outside the arena"), std::string::npos);
  const auto sep = expect_error(kBase + "placement: {min_separation_m: 0.05}\n");
  EXPECT_EQ(sep.key(), "placement.min_separation_m");
  EXPECT_EQ(expect_error(kBase + "placement: {min_sep_m: 0.1}\n").key(), "placement.min_sep_m");
  EXPECT_EQ(expect_error(replace(kBase, zone, "safety_zone: {radius_m: 0.25}")).key(),
            "safety_zone.x_m");
}

// Tests that the paper sheep's flee radius has one name: the old key detection_range_m is
// refused with both meanings, and a sensor range below the flee radius is an error.
TEST(Scenario, FleeRadiusIsNotTheSensorRange) {
  const auto old = expect_error(kBase + "sheep: {params: {paper: {detection_range_m: 0.3}}}\n");
  EXPECT_EQ(old.key(), "sheep.params.paper.detection_range_m");
  EXPECT_NE(std::string(old.what()).find("flee_radius_m"), std::string::npos) << old.what();
  EXPECT_NO_THROW(
      er::parse_scenario(kBase + "sheep: {params: {paper: {flee_radius_m: 0.3}}}\n", "ok.yaml"));
  const auto blind = expect_error(kBase + "sheep: {perception: {detection_range_m: 0.2}}\n");
  EXPECT_EQ(blind.key(), "sheep.perception.detection_range_m");
  EXPECT_NE(std::string(blind.what()).find("flee radius"), std::string::npos) << blind.what();
}

// Tests that per-strategy parameters follow a --strategy override.
TEST(Scenario, StrategyOverridePicksItsParameters) {
  const auto s = er::parse_scenario(
      kBase + "dogs:\n  strategy: immune\n  params:\n    immune: {alpha: 2}\n    greedy: {}\n",
      "x.yaml");
  EXPECT_EQ(s.dogs.behaviour().params.at("alpha"), 2.0);
  EXPECT_EQ(s.dogs.behaviour("greedy").name, "greedy");
  EXPECT_TRUE(s.dogs.behaviour("greedy").params.empty());
}

// Tests that a key given twice is an error at its second line (yaml-cpp would keep the first
// and ignore the second without a word).
TEST(Scenario, KeyGivenTwiceIsAnError) {
  const auto e = expect_error(replace(kBase, "name: t\n", "name: t\nseed: 1\nseed: 7\n"));
  EXPECT_EQ(e.key(), "seed");
  EXPECT_EQ(e.line(), 4);
  const auto p = expect_error(kBase + "dogs:\n  params:\n    immune: {alpha: 2, alpha: 3}\n");
  EXPECT_EQ(p.key(), "dogs.params.immune.alpha");
}

// Tests that strategy and sheep model names and their parameters are checked when the
// scenario loads, with the line of the mistake: unknown names, parameters for a misspelled
// strategy, unknown parameters and values a strategy refuses.
TEST(Scenario, StrategyNamesAndParametersAreChecked) {
  const auto unknown = expect_error(kBase + "dogs:\n  strategy: nosuch\n");
  EXPECT_EQ(unknown.key(), "dogs.strategy");
  EXPECT_EQ(unknown.line(), 9);
  EXPECT_NE(std::string(unknown.what()).find("immune-dynamic"), std::string::npos)
      << unknown.what();  // the known names are listed
  const auto misspelled = expect_error(kBase + "dogs:\n  params:\n    imune: {alpha: 2}\n");
  EXPECT_EQ(misspelled.key(), "dogs.params.imune");
  EXPECT_EQ(misspelled.line(), 10);
  const auto param = expect_error(kBase + "dogs:\n  params:\n    immune:\n      alpah: 2\n");
  EXPECT_EQ(param.key(), "dogs.params.immune.alpah");
  EXPECT_EQ(param.line(), 11);
  EXPECT_NE(std::string(param.what()).find("alpah"), std::string::npos) << param.what();
  EXPECT_EQ(expect_error(kBase + "sheep:\n  model: wolf\n").key(), "sheep.model");
  EXPECT_EQ(expect_error(kBase + "sheep:\n  params:\n    paper: {nope: 1}\n").key(),
            "sheep.params.paper.nope");
  // A strategy picked on the command line is checked against the same registry.
  const auto s = er::parse_scenario(kBase, "ok.yaml");
  EXPECT_NO_THROW(er::check_dog_strategy(s, "greedy", "--strategy"));
  EXPECT_THROW(er::check_dog_strategy(s, "gredy", "--strategy"), er::StrategyChoiceError);
}

// Tests that the zone must lie inside the arena as a whole circle, that a sheep may not start
// penned, and that fixed start poses may not overlap each other or an obstacle.
TEST(Scenario, ImpossibleLayoutsAreErrors) {
  const auto zone = expect_error(replace(kBase, "radius_m: 0.25", "radius_m: 5"));
  EXPECT_EQ(zone.key(), "safety_zone");
  EXPECT_NE(std::string(zone.what()).find("outside the arena"), std::string::npos) << zone.what();
  const auto penned = expect_error(replace(kBase, "x_m: 0.0, y_m: -0.4", "x_m: 0.75, y_m: 0.5"));
  EXPECT_EQ(penned.key(), "robots[1].pose");
  EXPECT_NE(std::string(penned.what()).find("inside the safety zone"), std::string::npos);
  const auto overlap = expect_error(replace(kBase, "x_m: 0.0, y_m: -0.4", "x_m: -0.88, y_m: 0.0"));
  EXPECT_EQ(overlap.key(), "robots[1].pose");
  EXPECT_NE(std::string(overlap.what()).find("overlaps robot 1"), std::string::npos);
  EXPECT_EQ(expect_error(
                replace(kBase, "name: t\n",
                        "name: t\narena: {obstacles: [{x_m: -0.9, y_m: 0.0, radius_m: 0.05}]}\n"))
                .key(),
            "robots[0].pose");
}

// Tests that two robots of one name are an error (results are keyed by name), and that a
// robot model file that does not exist is an error naming the key.
TEST(Scenario, DuplicateNamesAndMissingFilesAreErrors) {
  const auto names =
      expect_error(replace(replace(kBase, "{id: 1, role: dog,", "{id: 1, role: dog, name: X,"),
                           "{id: 11, role: sheep,", "{id: 11, role: sheep, name: X,"));
  EXPECT_EQ(names.key(), "robots");
  EXPECT_NE(std::string(names.what()).find("both named 'X'"), std::string::npos) << names.what();
  const auto urdf = expect_error(kBase + "robot_model: {urdf: /nonexistent/robot.urdf}\n");
  EXPECT_EQ(urdf.key(), "robot_model.urdf");
  EXPECT_NE(std::string(urdf.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  const auto plugin = expect_error(kBase + "plugins: [/nonexistent/libdog.so]\n");
  EXPECT_EQ(plugin.key(), "plugins[0]");
  EXPECT_NE(std::string(plugin.what()).find("/nonexistent/libdog.so"), std::string::npos);
}

// Tests that a scenario given as a bare file name (no folder) resolves relative paths against
// the working directory instead of failing (absolute("") threw before).
TEST(Scenario, BareFileNameHasTheWorkingDirectoryAsBase) {
  const auto s = er::parse_scenario(kBase, "copy.yaml");
  EXPECT_EQ(s.base_dir(), std::filesystem::current_path().lexically_normal().string());
}

// Tests that a robot URDF the world cannot drive (one wheel joint) is a scenario error naming
// robot_model.urdf and the reason, before anything starts; that named wheel joints are checked
// against the URDF; and that one wheel name alone is an error.
TEST(Scenario, RobotModelIsCheckedWhenTheScenarioLoads) {
  const std::string shipped =
      std::string(SCENARIO_DIR) + "/../src/ode_world/urdf/mirosot_robot.urdf";
  std::stringstream text;
  text << std::ifstream(shipped).rdbuf();
  const std::string one_wheel_urdf = ::testing::TempDir() + "one_wheel.urdf";
  std::ofstream(one_wheel_urdf) << replace(text.str(),
                                           "<joint name=\"right_wheel_joint\" type=\"continuous\">",
                                           "<joint name=\"right_wheel_joint\" type=\"fixed\">");
  const auto one = expect_error(kBase + "robot_model: {urdf: " + one_wheel_urdf + "}\n");
  EXPECT_EQ(one.key(), "robot_model.urdf");
  EXPECT_NE(std::string(one.what()).find("found 1 candidate wheel joints"), std::string::npos)
      << one.what();
  EXPECT_NE(std::string(one.what()).find("robot_model"), std::string::npos) << one.what();

  const std::string named = "robot_model: {urdf: " + shipped +
                            ", left_wheel_joint: left_wheel_joint, right_wheel_joint: ";
  const auto wrong = expect_error(kBase + named + "nope}\n");
  EXPECT_EQ(wrong.key(), "robot_model.urdf");
  EXPECT_NE(std::string(wrong.what()).find("nope"), std::string::npos) << wrong.what();
  const auto alone = expect_error(kBase + "robot_model: {urdf: " + shipped +
                                  ", left_wheel_joint: left_wheel_joint}\n");
  EXPECT_EQ(alone.key(), "robot_model.left_wheel_joint");
  const auto s = er::parse_scenario(kBase + named + "right_wheel_joint}\n", "ok.yaml");
  EXPECT_EQ(s.right_wheel_joint, "right_wheel_joint");
}

// Tests that robot_model.dynamics is wheeled unless the scenario says planar and that any
// other value is an error naming the key.
TEST(Scenario, RobotDynamicsIsWheeledOrPlanar) {
  EXPECT_EQ(er::parse_scenario(kBase, "w.yaml").robot_dynamics, "wheeled");
  EXPECT_EQ(
      er::parse_scenario(kBase + "robot_model: {dynamics: planar}\n", "p.yaml").robot_dynamics,
      "planar");
  const auto bad = expect_error(kBase + "robot_model: {dynamics: hovering}\n");
  EXPECT_EQ(bad.key(), "robot_model.dynamics");
  EXPECT_NE(std::string(bad.what()).find("planar"), std::string::npos) << bad.what();
}

// Tests that robot_model.solver is exact with 10 iterations unless the scenario says
// otherwise, and that another solver or an iteration count out of range is an error naming
// the key.
TEST(Scenario, PhysicsSolverIsExactOrQuick) {
  const auto exact = er::parse_scenario(kBase, "e.yaml");
  EXPECT_EQ(exact.physics_solver, "exact");
  EXPECT_EQ(exact.solver_iterations, 10);
  const auto quick =
      er::parse_scenario(kBase + "robot_model: {solver: quick, solver_iterations: 20}\n", "q.yaml");
  EXPECT_EQ(quick.physics_solver, "quick");
  EXPECT_EQ(quick.solver_iterations, 20);
  const auto bad = expect_error(kBase + "robot_model: {solver: guess}\n");
  EXPECT_EQ(bad.key(), "robot_model.solver");
  EXPECT_NE(std::string(bad.what()).find("quick"), std::string::npos) << bad.what();
  EXPECT_EQ(expect_error(kBase + "robot_model: {solver_iterations: 0}\n").key(),
            "robot_model.solver_iterations");
}

// Tests that names are checked at load: the scenario name must be a folder name inside
// results/ ("../../p" and "a/b" are refused), and every name valid UTF-8 without control
// characters (a stray byte once ran a whole episode and then lost its summary).
TEST(Scenario, NamesMustBeValidUtf8AndTheScenarioNameAFolderName) {
  for (const char* bad : {"\"../../p\"", "a/b", "\"..\"", "\"\""}) {
    const auto e = expect_error(replace(kBase, "name: t", std::string("name: ") + bad));
    EXPECT_EQ(e.key(), "name") << bad;
    EXPECT_EQ(e.line(), 2) << bad;
  }
  const auto utf = expect_error(replace(kBase, "name: t", "name: \"t\xff\""));
  EXPECT_NE(std::string(utf.what()).find("not valid UTF-8"), std::string::npos) << utf.what();
  const auto robot =
      expect_error(replace(kBase, "{id: 1, role: dog,", "{id: 1, role: dog, name: \"D\xc3\x28\","));
  EXPECT_EQ(robot.key(), "robots[0].name");
  EXPECT_NE(std::string(robot.what()).find("not valid UTF-8"), std::string::npos) << robot.what();
  const auto control = expect_error(replace(kBase, "name: t", "name: \"t\\x01\""));
  EXPECT_NE(std::string(control.what()).find("control character"), std::string::npos);
  // What is fine stays fine: non-ASCII letters, spaces, shell metacharacters (no shell runs).
  EXPECT_NO_THROW(
      er::parse_scenario(replace(kBase, "name: t", "name: \"Schäfer x';y\""), "ok.yaml"));
}

// Tests that the scenario's URDF is checked in full at load (here a NaN mass), so a bad model
// is a scenario error (exit 2) before any process starts, not a world that dies after.
TEST(Scenario, BadUrdfIsAScenarioError) {
  std::ifstream in(std::string(URDF_DIR) + "/mirosot_robot.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path =
      ::testing::TempDir() + "/nan_mass_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(path) << replace(urdf, "<mass value=\"0.43\"/>", "<mass value=\"nan\"/>");
  const auto e = expect_error(kBase + "robot_model: {urdf: " + path + "}\n");
  EXPECT_EQ(e.key(), "robot_model.urdf");
  EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  std::filesystem::remove(path);
}

// Tests that a URDF whose collision geometry is wider than the arena (a 1e6 m box), and a URDF
// over the 16 MiB cap of every configuration file, are scenario errors naming
// robot_model.urdf and the limit, so nothing starts (issue 28).
TEST(Scenario, UrdfWiderThanTheArenaOrOverTheCapIsAScenarioError) {
  std::ifstream in(std::string(URDF_DIR) + "/mirosot_robot.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string huge =
      ::testing::TempDir() + "/huge_box_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(huge) << replace(urdf, "<box size=\"0.075 0.075 0.065\"/>",
                                 "<box size=\"1e6 1e6 0.065\"/>");
  const auto wide = expect_error(kBase + "robot_model: {urdf: " + huge + "}\n");
  EXPECT_EQ(wide.key(), "robot_model.urdf");
  EXPECT_NE(std::string(wide.what()).find("more than the arena's"), std::string::npos)
      << wide.what();
  std::filesystem::remove(huge);
  const std::string big = ::testing::TempDir() + "/big_" + std::to_string(::getpid()) + ".urdf";
  {
    std::ofstream out(big);
    out << urdf;
    const std::string comment = "<!--" + std::string(1 << 20, 'x') + "-->\n";
    for (int i = 0; i < 17; ++i) out << comment;
  }
  const auto over = expect_error(kBase + "robot_model: {urdf: " + big + "}\n");
  EXPECT_EQ(over.key(), "robot_model.urdf");
  EXPECT_NE(std::string(over.what()).find("at most 16 MiB"), std::string::npos) << over.what();
  std::filesystem::remove(big);
}

// Tests that clock rates the world cannot run (1e6 Hz physics with 0.1 Hz control: 1e7 steps
// per tick), absurd or negative durations and a hold time longer than the episode are
// scenario errors naming the key and the limit (issue 28).
TEST(Scenario, RatesAndDurationsTheWorldCannotRunAreErrors) {
  const auto rates =
      expect_error(kBase + "clock: {physics_rate_hz: 1000000, control_rate_hz: 0.1}\n");
  EXPECT_EQ(rates.key(), "clock.physics_rate_hz");
  EXPECT_NE(std::string(rates.what()).find("at most 10000"), std::string::npos) << rates.what();
  EXPECT_EQ(expect_error(replace(kBase, "time_limit_s: 60", "time_limit_s: -5")).key(),
            "episode.time_limit_s");
  const auto absurd = expect_error(replace(kBase, "time_limit_s: 60", "time_limit_s: 1e6"));
  EXPECT_EQ(absurd.key(), "episode.time_limit_s");
  const auto ticks = expect_error(replace(kBase, "time_limit_s: 60", "time_limit_s: 80000") +
                                  "clock: {physics_rate_hz: 1000, control_rate_hz: 1000}\n");
  EXPECT_EQ(ticks.key(), "episode.time_limit_s");
  EXPECT_NE(std::string(ticks.what()).find("at most 1e+07"), std::string::npos) << ticks.what();
  const auto hold =
      expect_error(replace(kBase, "time_limit_s: 60", "time_limit_s: 5, hold_time_s: 6"));
  EXPECT_EQ(hold.key(), "episode.hold_time_s");
  EXPECT_NO_THROW(
      er::parse_scenario(kBase + "clock: {physics_rate_hz: 10000, control_rate_hz: 1}\n", "ok"));
}
