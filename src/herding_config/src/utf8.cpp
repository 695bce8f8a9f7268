#include "herding_config/utf8.hpp"

namespace herding_config {

Utf8Char utf8_char_at(const std::string& text, std::size_t at) {
  Utf8Char ch;
  ch.bad_byte = at;
  const auto lead = static_cast<unsigned char>(text[at]);
  const std::size_t length = lead < 0x80           ? 1
                             : (lead >> 5) == 0x6  ? 2
                             : (lead >> 4) == 0xE  ? 3
                             : (lead >> 3) == 0x1E ? 4
                                                   : 0;
  if (length == 0 || at + length > text.size()) return ch;
  std::uint32_t cp = length == 1 ? lead : lead & (0x7Fu >> length);
  for (std::size_t k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[at + k]);
    if ((next >> 6) != 0x2) {
      ch.bad_byte = at + k;
      return ch;
    }
    cp = (cp << 6) | (next & 0x3Fu);
  }
  // The shortest form only, and scalar values only (no surrogate halves, nothing past U+10FFFF).
  constexpr std::uint32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return ch;
  ch.valid = true;
  ch.length = length;
  ch.code_point = cp;
  return ch;
}

}  // namespace herding_config
