#include "herding_config/document.hpp"

#include <fstream>
#include <sstream>

namespace herding_config {

Document::Document(std::shared_ptr<const Source> source, YAML::Node yaml)
    : source_(source), root_(std::move(yaml), source, "") {}

Document Document::parse(const std::string& text, const std::string& file,
                         const std::string& base_dir) {
  auto source = std::make_shared<const Source>(Source{file, base_dir});
  try {
    return Document(source, YAML::Load(text));
  } catch (const YAML::Exception& e) {  // syntax errors and hostile nesting (DeepRecursion)
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ConfigError(file, line, column, "", "not valid YAML: " + e.msg);
  }
}

Document Document::load(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, 0, "", "cannot open " + what);
  std::ostringstream text;
  text << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return parse(text.str(), path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace herding_config
