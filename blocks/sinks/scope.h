// scope: draws its inputs against time at the end of an offline run.
//   inputs: in0 .. in{n-1} (inherited widths)
//   parameters: file (picture, .png or .svg, relative to the results' folder), inputs, title,
//               subplots, size
// The block itself computes nothing: `rigflow run` logs what feeds its inputs and draws the
// picture after the run (framework/cli/scope_pictures.cc, through Block::picture_request), so
// the blocks library needs no Qt
// and a scope never changes the solver's steps.
#pragma once

#include <string>

#include "framework/picture_request.h"
#include "framework/registry.h"

namespace rigflow {

using ScopeSettings = PictureRequest;  // its file is checked when the diagram is built

class ScopeBlock : public Block {
 public:
  ScopeBlock(int inputs, ScopeSettings settings);
  std::string type_name() const override { return "scope"; }
  void calc_outputs(const Context&) const override {}
  const PictureRequest* picture_request() const override { return &settings_; }

 private:
  ScopeSettings settings_;
};

void register_scope(BlockRegistry& registry);

}  // namespace rigflow
