#include <gtest/gtest.h>

#include <cmath>

#include "immune_core/parameters.hpp"

namespace immune_core {
namespace {

struct Fields {
  double alpha = 1.0;
  double rho_0_m = 0.15;
  int capacity = 10;
  bool dynamic = false;
};

ParameterBinder binder(Fields* f) {
  ParameterBinder b("test");
  b.bind("alpha", &f->alpha)
      .bind("rho_0_m", &f->rho_0_m, 1e-6, 10.0)
      .bind_int("capacity", &f->capacity, 1, 100)
      .bind_bool("dynamic", &f->dynamic);
  return b;
}

// Tests that known names set their fields with the right types.
TEST(ParameterBinder, AppliesKnownNames) {
  Fields f;
  binder(&f).apply({{"alpha", 2.5}, {"rho_0_m", 0.3}, {"capacity", 7}, {"dynamic", 1}});
  EXPECT_EQ(f.alpha, 2.5);
  EXPECT_EQ(f.rho_0_m, 0.3);
  EXPECT_EQ(f.capacity, 7);
  EXPECT_TRUE(f.dynamic);
}

// Tests that an unknown name is an error naming the key, and nothing is half-applied.
TEST(ParameterBinder, UnknownNameIsAnErrorNamingTheKey) {
  Fields f;
  try {
    binder(&f).apply({{"alpha", 9.0}, {"bogus_gain", 1.0}});
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "bogus_gain");
    EXPECT_NE(std::string(e.what()).find("bogus_gain"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << "lists known names";
  }
  EXPECT_EQ(f.alpha, 1.0);
}

// Tests that out-of-range, non-integral and non-boolean values are errors naming the key.
TEST(ParameterBinder, BadValuesAreErrors) {
  Fields f;
  auto key_of = [&f](const Parameters& p) {
    try {
      binder(&f).apply(p);
    } catch (const ParameterError& e) {
      return e.key();
    }
    return std::string("<none>");
  };
  EXPECT_EQ(key_of({{"rho_0_m", -1.0}}), "rho_0_m");
  EXPECT_EQ(key_of({{"capacity", 2.5}}), "capacity");
  EXPECT_EQ(key_of({{"capacity", 1000}}), "capacity");
  EXPECT_EQ(key_of({{"dynamic", 0.5}}), "dynamic");
  EXPECT_EQ(key_of({{"alpha", std::nan("")}}), "alpha");
  EXPECT_EQ(key_of({{"alpha", -3.0}}), "<none>");
}

}  // namespace
}  // namespace immune_core
