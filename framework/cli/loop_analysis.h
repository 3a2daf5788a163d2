// rigflow analyze's loop margins: the loop opened at a signal of a diagram, linearised at an
// operating point, and its gain, phase and delay margins, Ms, Mt and bandwidth
// (framework/control/loop_margins.h; docs/control.md, "Loop margins").
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "framework/cli/loop_pictures.h"
#include "framework/compiled_diagram.h"

namespace rigflow::cli {

// Every signal of `open_at` ("block", "block.port" or "block.port[i]"), or without any, the
// output u of every continuous pid, linearised at the state the run reaches at t_end (at_end) or
// at the initial state. A signal of several elements is opened one element at a time, the others
// closed (loop-at-a-time margins). Appends the report to `text` and the JSON keys loops.<signal>.*
// to `keys`, and returns the loops analysed (for their pictures). UserError for an unknown
// signal, a linearisation that fails or is not finite, or a named signal whose loop gain is zero
// at the operating point; a pid's loop that is open there gets a note.
std::vector<AnalysedLoop> analyze_loops(const CompiledDiagram& compiled, const std::vector<std::string>& open_at, bool at_end,
                   std::ostream& text, std::vector<std::pair<std::string, std::string>>& keys);

}  // namespace rigflow::cli
