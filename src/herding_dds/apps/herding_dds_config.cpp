// Prints the Cyclone DDS configuration herding programs use, so the same one can be given to
// Cyclone's own tools (ddsperf, cyclonedds-ros tools): CYCLONEDDS_URI="$(herding_dds_config)".
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "herding_dds/domain_config.hpp"

int main(int argc, char** argv) {
  if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf(
        "usage: herding_dds_config\n"
        "Prints the built-in loopback-only Cyclone DDS configuration (XML) that every herding\n"
        "executable uses when CYCLONEDDS_URI is unset. Use it for Cyclone's own tools:\n"
        "  CYCLONEDDS_URI=\"$(herding_dds_config)\" ddsperf ping\n"
        "HERDING_DDS_HEARTBEAT_MS (5-1000, default 5) sets its heartbeat interval, as it\n"
        "does for every herding executable.\n");
    return 0;
  }
  if (argc > 1) {
    std::fprintf(stderr, "herding_dds_config: unexpected argument '%s' (try --help)\n", argv[1]);
    return 2;
  }
  try {
    const int heartbeat_ms = herding_dds::heartbeat_ms_from_environment();
    std::printf("%s\n", herding_dds::localhost_config_xml(heartbeat_ms).c_str());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "herding_dds_config: %s\n", e.what());
    return 2;
  }
  return 0;
}
