#include "herding_config/utf8.hpp"

#include <gtest/gtest.h>

#include <string>

namespace herding_config {
namespace {

// Tests that ASCII, two-, three- and four-byte characters decode to their code points.
TEST(Utf8, DecodesEachLength) {
  const std::string text = "a\xC3\xA9\xE2\x82\xAC\xF0\x9F\x90\x91";  // a, e-acute, euro, sheep
  const std::size_t starts[] = {0, 1, 3, 6};
  const std::uint32_t points[] = {0x61, 0xE9, 0x20AC, 0x1F411};
  for (int i = 0; i < 4; ++i) {
    const Utf8Char ch = utf8_char_at(text, starts[i]);
    ASSERT_TRUE(ch.valid) << i;
    EXPECT_EQ(ch.code_point, points[i]);
    EXPECT_EQ(ch.length, static_cast<std::size_t>(i + 1));
  }
}

// Tests that a lead byte at the end of the text is refused, not read past (the TinyXML
// over-read that fuzz_urdf found).
TEST(Utf8, RefusesASequenceCutShortByTheEnd) {
  const std::string text = "ab\xE2\x82";
  const Utf8Char ch = utf8_char_at(text, 2);
  EXPECT_FALSE(ch.valid);
  EXPECT_EQ(ch.bad_byte, 2u);
}

// Tests that a continuation byte missing, an overlong form, a surrogate half and a stray
// continuation byte are refused, each naming the offending byte.
TEST(Utf8, RefusesMalformedSequences) {
  EXPECT_EQ(utf8_char_at(std::string("\xC3(", 2), 0).bad_byte, 1u);
  EXPECT_FALSE(utf8_char_at(std::string("\xC3(", 2), 0).valid);
  EXPECT_FALSE(utf8_char_at("\xC0\xAF", 0).valid);      // overlong '/'
  EXPECT_FALSE(utf8_char_at("\xED\xA0\x80", 0).valid);  // U+D800
  EXPECT_FALSE(utf8_char_at("\x80", 0).valid);
  EXPECT_FALSE(utf8_char_at("\xF4\x90\x80\x80", 0).valid);  // past U+10FFFF
}

}  // namespace
}  // namespace herding_config
