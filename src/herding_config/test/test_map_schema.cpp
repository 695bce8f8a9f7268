#include "herding_config/map_schema.hpp"

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "herding_config/document.hpp"

using herding_config::ConfigError;
using herding_config::Document;
using herding_config::MapSchema;
using herding_config::Node;
using herding_config::Range;

namespace {
enum class Mode { kFast, kSlow };

struct Settings {
  double rate_hz = 50.0;
  int count = 1;
  bool on = false;
  std::string name = "none";
  Mode mode = Mode::kSlow;
  std::vector<std::uint32_t> ids;
  double inner_m = 0.0;
};

// One schema for the whole test file format, as each real format declares its own.
void read(const Node& root, Settings* s) {
  MapSchema(root)
      .real("rate_hz", &s->rate_hz, Range::above(0))
      .whole("count", &s->count, 1, 10)
      .boolean("on", &s->on)
      .text("name", &s->name)
      .required()
      .choice("mode", &s->mode, {{"fast", Mode::kFast}, {"slow", Mode::kSlow}})
      .whole_list("ids", &s->ids)
      .section("inner", [&](const Node& n) { MapSchema(n).real("x_m", &s->inner_m).read(); })
      .read();
}

ConfigError error_of(const std::string& yaml) {
  Settings s;
  return herding_config::test::error_of([&] { read(Document::parse(yaml, "m.yaml").root(), &s); });
}
}  // namespace

// Tests that declared keys are read and absent ones keep their defaults.
TEST(MapSchema, ReadsDeclaredKeysAndKeepsDefaults) {
  Settings s;
  read(Document::parse("name: a\nmode: fast\nids: [3, 4]\ninner: {x_m: 0.5}\n", "m.yaml").root(),
       &s);
  EXPECT_EQ(s.name, "a");
  EXPECT_EQ(s.mode, Mode::kFast);
  EXPECT_EQ(s.ids, (std::vector<std::uint32_t>{3, 4}));
  EXPECT_EQ(s.inner_m, 0.5);
  EXPECT_EQ(s.rate_hz, 50.0);
  EXPECT_EQ(s.count, 1);
}

// Tests that an unknown key is an error at its line naming the nested key and the known ones.
TEST(MapSchema, UnknownKeyIsAnErrorListingTheKnownOnes) {
  const auto e = error_of("name: a\ninner:\n  y_m: 1\n");
  EXPECT_EQ(e.key(), "inner.y_m");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.message(), "unknown key (expected one of: x_m)");
  EXPECT_EQ(error_of("name: a\nrat_hz: 1\n").message(),
            "unknown key (expected one of: rate_hz, count, on, name, mode, ids, inner)");
}

// Tests that a key given twice is an error at its second line.
TEST(MapSchema, KeyGivenTwiceIsAnError) {
  const auto e = error_of("name: a\ncount: 1\ncount: 2\n");
  EXPECT_EQ(e.key(), "count");
  EXPECT_EQ(e.line(), 3);
}

// Tests that a missing required key is an error naming it, and that a wrong type names what was
// expected.
TEST(MapSchema, MissingRequiredAndWrongTypes) {
  const auto missing = error_of("count: 2\n");
  EXPECT_EQ(missing.key(), "name");
  EXPECT_EQ(missing.message(), "missing (required)");
  EXPECT_STREQ(error_of("name: a\nrate_hz: -1\n").what(),
               "m.yaml:2:10: rate_hz: out of range: expected a number > 0, got -1");
  EXPECT_EQ(error_of("name: a\nmode: medium\n").message(), "expected fast or slow, got 'medium'");
  EXPECT_EQ(error_of("name: a\nids: [1, x]\n").key(), "ids[1]");
  EXPECT_EQ(error_of("- 1\n").message(), "expected a map, got a list");
}

// Tests that keys are read in declaration order, whatever the file's order, so that a later
// section may use what an earlier one read.
TEST(MapSchema, ReadsInDeclarationOrder) {
  std::vector<std::string> order;
  MapSchema(Document::parse("b: 1\na: 2\n", "m.yaml").root())
      .section("a", [&](const Node&) { order.push_back("a"); })
      .section("b", [&](const Node&) { order.push_back("b"); })
      .read();
  EXPECT_EQ(order, (std::vector<std::string>{"a", "b"}));
}
