#include "blocks/sinks/scope.h"

#include <stdexcept>

namespace rigflow {

ScopeBlock::ScopeBlock(int inputs, ScopeSettings settings) : settings_(std::move(settings)) {
  if (inputs < 1 || inputs > 64) throw std::invalid_argument("'inputs' must be between 1 and 64");
  for (int i = 0; i < inputs; ++i) declare_input("in" + std::to_string(i), kInheritedWidth);
}

namespace {

void read_size(const BlockParameters& p, ScopeSettings& s) {
  if (!p.has("size")) return;
  const std::string text = p.text("size");
  const size_t x = text.find('x');
  try {
    size_t a = 0, b = 0;
    if (x == std::string::npos) throw std::invalid_argument("");
    s.width = std::stoi(text.substr(0, x), &a);
    s.height = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    p.fail("size", "'size' must be WIDTHxHEIGHT in pixels, e.g. 1000x600 (got '" + text + "')");
  }
  if (s.width < 50 || s.height < 50 || s.width > 20000 || s.height > 20000)
    p.fail("size", "'size' must be between 50 and 20000 pixels each way (got '" + text + "')");
}

}  // namespace

void register_scope(BlockRegistry& registry) {
  registry.add({"scope", "sinks",
                "Draws its inputs against time into a PNG or SVG picture at the end of `rigflow run`.",
                {{"in0..in{n-1}", "inherited", "signals to draw; each input is one signal (one subplot with subplots)"}},
                {},
                {{"file", "string", "", "picture to write (.png or .svg), relative to the folder of the results file; "
                                        "absolute paths and '..' are refused", "none"},
                 {"inputs", "integer", "1", "number of inputs", "1"},
                 {"title", "string", "\"\"", "title above the plot", "none"},
                 {"subplots", "boolean", "false", "one subplot per input, sharing the time axis", "none"},
                 {"size", "string", "1000x600", "picture size WIDTHxHEIGHT in pixels (taller by default with subplots)", "none"}},
                "none: the inputs are logged at the output times and drawn after the run"},
               [](const BlockParameters& p) {
                 ScopeSettings s;
                 s.file = p.text("file");
                 if (const std::string problem = picture_path_problem(s.file); !problem.empty()) p.fail("file", problem);
                 s.title = p.text("title", "");
                 s.subplots = p.boolean("subplots", false);
                 read_size(p, s);
                 return std::make_unique<ScopeBlock>(p.integer("inputs", 1), std::move(s));
               });
}

}  // namespace rigflow
