// rigflow draw FILE -o PICTURE: the diagram as a block diagram (blocks with their ports, wires
// with their widths, subsystems framed), laid out by the Graphviz library. See docs/draw.md.
#include <fstream>
#include <iostream>
#include <memory>

#include "blocks/standard_blocks.h"
#include "framework/cli/command_registry.h"
#include "framework/cli/commands.h"
#include "framework/draw/picture.h"
#include "framework/draw/render.h"
#include "framework/error.h"
#include "framework/loader.h"

namespace rigflow::cli {

namespace {

struct DrawOptions {
  std::string file;
  std::string out;
  double dpi = 144;
};

}  // namespace

Action add_draw_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("draw", "Draw a diagram (blocks, ports, wires with widths, subsystems) as SVG or PNG");
  auto o = std::make_shared<DrawOptions>();
  cmd->add_option("FILE", o->file, "diagram file")->required();
  cmd->add_option("-o,--out", o->out, "picture to write: .svg, .png, or .dot (Graphviz's laid-out graph)")
      ->required();
  cmd->add_option("--dpi", o->dpi, "resolution of a PNG (default 144)")->check(CLI::Range(18.0, 1200.0));
  cmd->footer(
      "Blocks show their name, type and port names; a wire is labelled with its width when it\n"
      "carries more than one value, or with the elements it selects ([1], [0:2]). Subsystems are\n"
      "framed, with their own ports as arrow tags. Wires that close a loop run back, right to left.");
  return [o]() {
    draw::RenderOptions options;
    options.format = draw::picture_format_for_path(o->out);  // before the work: a typo fails fast
    options.dpi = o->dpi;
    const DiagramSpec spec = load_diagram_file(o->file);
    const Diagram diagram = build_diagram(spec, command_registry());
    const draw::RenderedPicture picture = draw::render_picture(draw::describe_picture(spec, diagram), options);
    if (!picture.warnings.empty()) std::cerr << "rigflow draw: Graphviz: " << picture.warnings;
    std::ofstream out(o->out, std::ios::binary);
    out.write(picture.bytes.data(), static_cast<std::streamsize>(picture.bytes.size()));
    out.close();
    if (!out) throw UserError("-o " + o->out + ": cannot write the picture there");
    std::cout << "wrote " << o->out << "\n";  // as run, plot and the other writers say
    return 0;
  };
}

}  // namespace rigflow::cli
