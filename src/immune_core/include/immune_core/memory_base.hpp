// What the runner needs of a dog's long-term memory, whatever it stores: a file to load and
// save (dog_<id>.memory, carried from one episode to the next) and counts to report. The
// paper's memory of Fig. 3 (ImmuneMemory, `immune`) and the response memory of `immune_plus`
// (ResponseMemory) keep different things in different formats behind it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace immune_core {

class MemoryBase {
 public:
  virtual ~MemoryBase() = default;
  /// Throw std::runtime_error naming the file (and line, for load) on failure.
  virtual void save(const std::string& path) const = 0;
  virtual void load(const std::string& path) = 0;
  /// Entries held.
  virtual std::size_t size() const = 0;
  /// Recalls asked for and answered since construction (summary.json's hit rate).
  virtual std::uint64_t lookups() const = 0;
  virtual std::uint64_t hits() const = 0;
  /// Further counts the memory reports beside lookups and hits (summary.json), by name; none
  /// by default.
  virtual std::map<std::string, std::uint64_t> counters() const { return {}; }
};

}  // namespace immune_core
