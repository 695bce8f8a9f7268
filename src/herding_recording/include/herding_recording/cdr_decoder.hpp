// Decodes XCDR1 (plain CDR, little endian) payloads with nothing but an OMG IDL text: the
// `omgidl` schema of an MCAP channel. Supports what herding_msgs uses: modules, @final
// structs, consts (skipped), integer/float/boolean/char primitives, string, sequence<T>,
// fixed arrays and nested structs by scoped name. Used to prove that a recording is readable
// by a tool that knows only the file (as Foxglove does), and to judge a recorded run.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace herding_recording {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CdrDecoder {
 public:
  // Parses the IDL text; throws CdrError naming the line on what it does not understand.
  explicit CdrDecoder(const std::string& idl_text);

  // Decodes a payload that starts with its 4-byte encapsulation header (CDR_LE). Throws
  // CdrError when the bytes do not fit the type (too short, too long, bad bool or string).
  nlohmann::json decode(const std::string& type_name, const std::uint8_t* data,
                        std::size_t size) const;
  nlohmann::json decode(const std::string& type_name, const std::vector<std::uint8_t>& d) const {
    return decode(type_name, d.data(), d.size());
  }

  bool has_struct(const std::string& scoped_name) const { return structs_.count(scoped_name); }
  std::vector<std::string> struct_names() const;

 private:
  struct TypeRef {
    std::string name;       // primitive name or scoped struct name
    bool sequence = false;  // sequence<name>
    std::size_t array = 0;  // fixed array length (0: none)
  };
  struct Member {
    std::string name;
    TypeRef type;
  };
  struct Struct {
    std::vector<Member> members;
  };
  class Stream;
  nlohmann::json decode_type(const TypeRef& t, Stream& s, bool element) const;
  nlohmann::json decode_struct(const std::string& name, Stream& s) const;
  std::string resolve(const std::string& name, const std::vector<std::string>& scope) const;

  std::map<std::string, Struct> structs_;
};

}  // namespace herding_recording
