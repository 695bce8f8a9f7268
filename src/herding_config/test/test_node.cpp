#include "herding_config/node.hpp"

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "herding_config/document.hpp"

using herding_config::ConfigError;
using herding_config::Document;
using herding_config::Node;
using herding_config::Range;

namespace {
// The error of `read` on the root of `yaml`.
template <typename F>
ConfigError error_of(const std::string& yaml, F read) {
  const Document d = Document::parse(yaml, "n.yaml");
  return herding_config::test::error_of([&] { read(d.root()); });
}
}  // namespace

// Tests that a number outside its range names the key, line, column, the range and the value.
TEST(Node, RealOutOfRangeNamesRangeAndValue) {
  const auto e = error_of("a:\n  b: 1.5\n",
                          [](const Node& r) { r.get("a").get("b").real(Range::between(0, 1)); });
  EXPECT_STREQ(e.what(), "n.yaml:2:6: a.b: out of range: expected a number in [0, 1], got 1.5");
  EXPECT_NE(
      std::string(error_of("a: 0", [](const Node& r) { r.get("a").real(Range::above(0)); }).what())
          .find("expected a number > 0, got 0"),
      std::string::npos);
}

// Tests that text, lists, maps and non-finite values are refused as numbers saying what came.
TEST(Node, RealRefusesWhatIsNotAFiniteNumber) {
  auto message = [](const std::string& yaml) {
    return error_of(yaml, [](const Node& r) { r.get("a").real(); }).message();
  };
  EXPECT_EQ(message("a: fast"), "expected a number, got 'fast'");
  EXPECT_EQ(message("a: [1]"), "expected a number, got a list");
  EXPECT_EQ(message("a: {b: 1}"), "expected a number, got a map");
  EXPECT_EQ(message("a: .nan"), "expected a finite number, got '.nan'");
  EXPECT_EQ(message("a:"), "expected a number, got nothing");
}

// Tests that whole numbers keep 64 bits exactly and refuse fractions and out-of-range values.
TEST(Node, WholeNumbers) {
  const Document d = Document::parse("a: 18446744073709551615\nb: 1e3\n", "n.yaml");
  EXPECT_EQ(d.root().get("a").whole<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(d.root().get("b").whole<int>(1, 1000), 1000);
  EXPECT_EQ(error_of("a: 1.5", [](const Node& r) { r.get("a").whole<int>(0, 9); }).message(),
            "expected a whole number in [0, 9], got '1.5'");
  EXPECT_EQ(error_of("a: -1", [](const Node& r) { r.get("a").whole<std::uint32_t>(); }).message(),
            "out of range: expected a whole number in [0, 4294967295], got -1");
}

// Tests that booleans follow YAML 1.2's core schema and that choices list the valid names.
TEST(Node, BooleansAndChoices) {
  const Document d = Document::parse("a: True\nb: false\n", "n.yaml");
  EXPECT_TRUE(d.root().get("a").boolean());
  EXPECT_FALSE(d.root().get("b").boolean());
  EXPECT_EQ(error_of("a: maybe", [](const Node& r) { r.get("a").boolean(); }).message(),
            "expected true or false, got 'maybe'");
  const auto e = error_of("a: wolf", [](const Node& r) {
    r.get("a").choice<int>({{"dog", 1}, {"sheep", 2}, {"cat", 3}});
  });
  EXPECT_EQ(e.message(), "expected one of dog, sheep or cat, got 'wolf'");
  EXPECT_EQ(e.key(), "a");
}

// Tests that list items and map entries carry their own keys and that a key given twice is an
// error at its second occurrence.
TEST(Node, ItemsAndEntriesHaveKeys) {
  const Document d = Document::parse("l: [1, 2]\nm: {x: 1, y: 2}\n", "n.yaml");
  const auto items = d.root().get("l").items();
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].key(), "l[1]");
  const auto entries = d.root().get("m").entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].second.key(), "m.y");
  const auto twice = error_of("m:\n  x: 1\n  x: 2\n", [](const Node& r) { r.get("m").entries(); });
  EXPECT_EQ(twice.key(), "m.x");
  EXPECT_EQ(twice.line(), 3);
  EXPECT_EQ(twice.message(), "key given twice in this map");
  EXPECT_EQ(error_of("l: []", [](const Node& r) { r.get("l").items(true); }).message(),
            "expected a non-empty list, got an empty one");
}

// Tests that parameter maps take numbers and booleans and name the parameter that is neither.
TEST(Node, Parameters) {
  const Document d = Document::parse("p: {alpha: 2, memory: false}\nq:\n", "n.yaml");
  const auto p = d.root().get("p").parameters();
  EXPECT_EQ(p.at("alpha"), 2.0);
  EXPECT_EQ(p.at("memory"), 0.0);
  EXPECT_TRUE(d.root().get("q").parameters().empty());
  EXPECT_EQ(error_of("p: {alpha: [1]}", [](const Node& r) { r.get("p").parameters(); }).key(),
            "p.alpha");
}

// Tests that fail_at names the child key and points at the child when it is given, else at
// the map.
TEST(Node, FailAtPointsAtTheChildOrItsMap) {
  const auto given = error_of("a:\n  b: 1\n", [](const Node& r) { r.get("a").fail_at("b", "x"); });
  EXPECT_EQ(given.key(), "a.b");
  EXPECT_EQ(given.line(), 2);
  const auto absent = error_of("a:\n  b: 1\n", [](const Node& r) { r.get("a").fail_at("c", "x"); });
  EXPECT_EQ(absent.key(), "a.c");
  EXPECT_EQ(absent.line(), 2);  // the map's first line
}
