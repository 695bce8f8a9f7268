// herding_msgs in the ament index as ROS 2's tools read it (ament_index_cpp, the reader behind
// `ros2 interface list/show`), against the installed prefix (AMENT_PREFIX_PATH).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ament_index_cpp/get_package_share_directory.hpp"
#include "ament_index_cpp/get_resource.hpp"
#include "ament_index_cpp/get_resources.hpp"
#include "ament_index_cpp/has_resource.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The .msg files of the source tree, as "msg/<Name>.msg", sorted.
std::vector<std::string> source_msg_files() {
  const fs::path dir = fs::path(std::getenv("HERDING_MSGS_SOURCE_DIR")) / "msg";
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".msg")
      files.push_back("msg/" + entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

// Tests that herding_msgs is a rosidl interface package in the index: listed among the
// rosidl_interfaces resources, from the installed prefix, and known as a package (ros2 refuses
// an interface package it cannot find among `packages`).
TEST(InterfaceIndex, HerdingMsgsIsAnInterfacePackage) {
  const std::map<std::string, std::string> packages =
      ament_index_cpp::get_resources("rosidl_interfaces");
  ASSERT_EQ(packages.count("herding_msgs"), 1u);
  EXPECT_EQ(fs::canonical(packages.at("herding_msgs")),
            fs::canonical(std::getenv("AMENT_PREFIX_PATH")));
  EXPECT_TRUE(ament_index_cpp::has_resource("packages", "herding_msgs"));
}

// Tests that the resource lists every .msg file of the source tree, sorted, each installed
// unchanged where `ros2 interface show herding_msgs/msg/<Name>` looks (share/herding_msgs/msg),
// and none hidden by ros2's rule (a name with '_' is private).
TEST(InterfaceIndex, ListsEveryMsgFileInstalled) {
  std::string content;
  ASSERT_TRUE(ament_index_cpp::get_resource("rosidl_interfaces", "herding_msgs", content));
  const std::vector<std::string> listed = lines_of(content);
  const std::vector<std::string> expected = source_msg_files();
  ASSERT_GE(expected.size(), 9u);  // ArenaInfo ... WorldState, the nested Circle and Wall
  EXPECT_EQ(listed, expected);
  const fs::path share = ament_index_cpp::get_package_share_directory("herding_msgs");
  const fs::path source = std::getenv("HERDING_MSGS_SOURCE_DIR");
  for (const std::string& file : listed) {
    EXPECT_EQ(file.find('_'), std::string::npos) << file;
    ASSERT_TRUE(fs::is_regular_file(share / file)) << share / file;
    EXPECT_EQ(read_file(share / file), read_file(source / file)) << file;
  }
}
