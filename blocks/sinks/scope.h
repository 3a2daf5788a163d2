// scope: draws its inputs against time at the end of an offline run.
//   inputs: in0 .. in{n-1} (inherited widths)
//   parameters: file (picture, .png or .svg, relative to the results' folder), inputs, title,
//               subplots, size
// The block itself computes nothing: `rigflow run` logs what feeds its inputs and draws the
// picture after the run (framework/cli/scope_pictures.cc), so the blocks library needs no Qt
// and a scope never changes the solver's steps.
#pragma once

#include <string>

#include "framework/registry.h"

namespace rigflow {

struct ScopeSettings {
  std::string file;  // relative, no "..": checked when the diagram is built
  std::string title;
  bool subplots = false;
  int width = 0, height = 0;  // 0: the plot's default size
};

class ScopeBlock : public Block {
 public:
  ScopeBlock(int inputs, ScopeSettings settings);
  std::string type_name() const override { return "scope"; }
  void calc_outputs(const Context&) const override {}
  const ScopeSettings& settings() const { return settings_; }

 private:
  ScopeSettings settings_;
};

// "" if `path` may be written by a diagram (relative, inside the output folder, .png or
// .svg); otherwise why not.
std::string scope_path_problem(const std::string& path);

void register_scope(BlockRegistry& registry);

}  // namespace rigflow
