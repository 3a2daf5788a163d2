#include "framework/picture_request.h"

#include <filesystem>

namespace rigflow {

std::string picture_path_problem(const std::string& path) {
  if (path.empty()) return "'file' must name a picture";
  const std::filesystem::path p(path);
  // a diagram may only write inside the output folder the user chose
  if (p.is_absolute() || path[0] == '/' || path[0] == '~') return "'file' must be a relative path (got '" + path + "')";
  for (const auto& part : p)
    if (part == "..") return "'file' must not leave the output folder with '..' (got '" + path + "')";
  if (path.find('\\') != std::string::npos || path.find(':') != std::string::npos)
    return "'file' may not contain '\\' or ':' (got '" + path + "')";
  const std::string ext = p.extension().string();
  if (ext != ".png" && ext != ".svg") return "'file' must end in .png or .svg (got '" + path + "')";
  return "";
}

}  // namespace rigflow
