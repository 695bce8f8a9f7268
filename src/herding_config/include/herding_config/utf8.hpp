// UTF-8 well-formedness, for the readers that must refuse text a parser or a JSON/CSV writer
// would read past or carry broken (scenario names, URDF files).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace herding_config {

// The character of `text` that starts at byte `at` (< text.size()).
struct Utf8Char {
  bool valid = false;      // a well-formed sequence: not cut short, not overlong, no surrogate
  std::size_t length = 0;  // its bytes when valid
  std::uint32_t code_point = 0;  // its Unicode scalar value when valid
  std::size_t bad_byte = 0;      // when not valid: the offset in `text` of the offending byte
};
Utf8Char utf8_char_at(const std::string& text, std::size_t at);

}  // namespace herding_config
