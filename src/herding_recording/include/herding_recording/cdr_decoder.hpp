// Decodes XCDR1 (plain CDR, little endian) payloads with nothing but an MCAP channel's schema:
// an OMG IDL text (`omgidl`: modules, @final structs, consts (skipped), integer/float/boolean/
// char primitives, string, sequence<T>, fixed arrays and nested structs by scoped name) or a
// ROS 2 .msg text with its dependencies as rosbag2 writes it (`ros2msg`: primitives, string,
// T[], T[N], T[<=N], nested messages; constants skipped). Used to prove that a recording is
// readable by a tool that knows only the file (as Foxglove does), and to judge a recorded run.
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
  // The decoder of an MCAP schema: "omgidl" or "ros2msg" (whose types are then named
  // "pkg/msg/Type", the first one `name`). Throws CdrError for another encoding, and naming
  // the line (of the section, for ros2msg) on what it does not understand.
  static CdrDecoder of_schema(const std::string& encoding, const std::string& name,
                              const std::string& data);

  // Decodes a payload that starts with its 4-byte encapsulation header (CDR_LE); a ros2msg
  // type may be named "pkg/Type" too. Throws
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
  CdrDecoder() = default;
  void parse_ros2msg(const std::string& root_type, const std::string& text);
  TypeRef ros2msg_type(const std::string& type, const std::string& struct_name,
                       const std::string& member, std::size_t line) const;
  class Stream;
  nlohmann::json decode_type(const TypeRef& t, Stream& s, bool element) const;
  nlohmann::json decode_struct(const std::string& name, Stream& s) const;
  std::string resolve(const std::string& name, const std::vector<std::string>& scope) const;

  std::map<std::string, Struct> structs_;
};

}  // namespace herding_recording
