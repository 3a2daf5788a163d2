// Fuzzes loading, building and compiling a diagram from arbitrary bytes. Every input must end
// in success or a UserError; anything else (a crash, a sanitizer report, another exception,
// a hang caught by libFuzzer's -timeout) is a finding.
#include <cstdint>
#include <string>

#include "blocks/standard_blocks.h"
#include "framework/compiled_diagram.h"
#include "framework/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    rigflow::CompiledDiagram compiled(
        rigflow::build_diagram(rigflow::load_diagram_text(text, "fuzz.yaml"), rigflow::standard_registry()));
  } catch (const rigflow::UserError&) {
    // the expected outcome for malformed input
  }
  return 0;
}
