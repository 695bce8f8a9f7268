#include <gtest/gtest.h>

#include <algorithm>

#include "immune_core/immune_dog.hpp"
#include "immune_core/registry.hpp"

namespace immune_core {
namespace {

// A strategy added the documented way: one small class and one static registrar.
class StandStillDog : public DogStrategy {
 public:
  explicit StandStillDog(const Parameters& p) {
    ParameterBinder("stand-still").bind("speed_mps", &speed_mps).apply(p);
  }
  Decision decide(const Observation& o, const std::vector<PeerSignal>&) override {
    Decision d;
    d.target_m = o.position_m;
    d.has_target = true;
    d.velocity_mps = {speed_mps, 0.0};
    d.has_velocity = true;
    return d;
  }
  std::string name() const override { return "stand-still"; }
  double speed_mps = 0.0;
};
const DogStrategyRegistrar kStandStill("stand-still", [](const Parameters& p) {
  return std::make_unique<StandStillDog>(p);
});

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Tests that the built-ins are registered under their names and build working objects.
TEST(Registry, BuiltInsByName) {
  const auto dogs = StrategyRegistry::instance().dog_strategy_names();
  for (const char* n : {"immune", "immune-dynamic", "greedy", "strombom"}) {
    EXPECT_TRUE(contains(dogs, n)) << n;
    auto s = make_dog_strategy(n);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->name(), n);
  }
  const auto sheep = StrategyRegistry::instance().sheep_model_names();
  for (const char* n : {"paper", "strombom"}) {
    EXPECT_TRUE(contains(sheep, n)) << n;
    EXPECT_EQ(make_sheep_model(n)->name(), n);
  }
}

// Tests that parameters reach the strategy by name ("immune-dynamic" switches dynamics on).
TEST(Registry, ParametersReachTheStrategy) {
  auto s = make_dog_strategy("immune", {{"alpha", 2.0},
                                        {"beta", 3.0},
                                        {"K", 0.5},
                                        {"k_a", 1.5},
                                        {"rho_0_m", 0.2},
                                        {"F_max", 5.0},
                                        {"band_half_width_m", 0.05},
                                        {"standoff_m", 0.5},
                                        {"wall_rho_0_m", 0.1},
                                        {"memory_capacity", 17}});
  auto* dog = dynamic_cast<ImmuneDog*>(s.get());
  ASSERT_NE(dog, nullptr);
  EXPECT_EQ(dog->params().network.alpha, 2.0);
  EXPECT_EQ(dog->params().network.beta, 3.0);
  EXPECT_EQ(dog->params().network.natural_death_rate, 0.5);
  EXPECT_EQ(dog->params().field.k_a, 1.5);
  EXPECT_EQ(dog->params().field.rho_0_m, 0.2);
  EXPECT_EQ(dog->params().field.F_max, 5.0);
  EXPECT_EQ(dog->params().field.band_half_width_m, 0.05);
  EXPECT_EQ(dog->params().field.standoff_m, 0.5);
  EXPECT_EQ(dog->params().field.wall_rho_0_m, 0.1);
  EXPECT_EQ(dog->memory().capacity(), 17);
  EXPECT_FALSE(dog->params().network.dynamic);
  auto dyn = make_dog_strategy("immune-dynamic");
  EXPECT_TRUE(dynamic_cast<ImmuneDog*>(dyn.get())->params().network.dynamic);
}

// Tests that unknown names (strategy or parameter) are errors that name what was wrong.
TEST(Registry, UnknownNamesAreErrors) {
  try {
    make_dog_strategy("sheepdog-9000");
    FAIL();
  } catch (const UnknownStrategyError& e) {
    EXPECT_NE(std::string(e.what()).find("sheepdog-9000"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("immune"), std::string::npos);
  }
  EXPECT_THROW(make_sheep_model("goat"), UnknownStrategyError);
  for (const char* n : {"immune", "immune-dynamic", "greedy", "strombom"}) {
    try {
      make_dog_strategy(n, {{"alpah", 1.0}});
      FAIL() << n;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), "alpah") << n;
    }
  }
  for (const char* n : {"paper", "strombom"}) {
    EXPECT_THROW(make_sheep_model(n, {{"speed", 1.0}}), ParameterError) << n;
  }
}

// Tests that a strategy registered by a static registrar is made by name with its parameters.
TEST(Registry, StaticRegistrarAddsAStrategy) {
  auto s = make_dog_strategy("stand-still", {{"speed_mps", 0.25}});
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->decide(Observation{}, {}).velocity_mps.x(), 0.25);
}

}  // namespace
}  // namespace immune_core
