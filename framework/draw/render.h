// Lays a DiagramPicture out with the Graphviz library (the dot engine: layered, left to right)
// and renders it with Graphviz's own renderers: SVG (core) and PNG (cairo). No `dot` process.
#pragma once

#include <string>

#include "framework/draw/picture.h"

namespace rigflow::draw {

enum class PictureFormat { kSvg, kPng, kDot };

// The format a file name asks for (.svg, .png, .dot/.gv); throws UserError naming the file.
PictureFormat picture_format_for_path(const std::string& path);

struct RenderOptions {
  PictureFormat format = PictureFormat::kSvg;
  double dpi = 144;  // PNG only: pixels per inch (Graphviz sizes are in points, 72 per inch)
};

struct RenderedPicture {
  std::string bytes;     // the file's contents
  std::string warnings;  // what Graphviz warned about, one per line ("" normally)
};

// Throws std::runtime_error if Graphviz fails (a missing plugin, for instance).
RenderedPicture render_picture(const DiagramPicture& picture, const RenderOptions& options);

}  // namespace rigflow::draw
