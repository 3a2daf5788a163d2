// A picture a block asks for at the end of an offline run (a scope): `rigflow run` logs what
// feeds the block's inputs and draws them (framework/cli/scope_pictures.cc). The request is
// plain data, so neither the block library nor the framework core needs Qt.
#pragma once

#include <string>

namespace rigflow {

struct PictureRequest {
  std::string file;  // relative to the results' folder, no "..": see picture_path_problem
  std::string title;
  bool subplots = false;
  int width = 0, height = 0;  // 0: the plot's default size
};

// "" if `path` may be written by a diagram (relative, inside the output folder, .png or .svg);
// otherwise why not.
std::string picture_path_problem(const std::string& path);

}  // namespace rigflow
