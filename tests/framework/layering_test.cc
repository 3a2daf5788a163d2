// The layers hold (docs/architecture.md): the framework knows no concrete block or device, and
// the command-line program reaches the block library and hwio only through their entry points.
// Read from the source files themselves, so a new include that breaks a layer fails here.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "tests/support/test_support.h"

namespace rigflow::testing {
namespace {

// Every `#include "blocks/..."` or `#include "hwio/..."` in the files under `folder`.
std::vector<std::pair<std::string, std::string>> library_includes(const std::string& folder) {
  std::vector<std::pair<std::string, std::string>> found;  // file, included header
  const std::regex include(R"(^\s*#\s*include\s*"((blocks|hwio)/[^"]+)\")");
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_path(folder))) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
    std::ifstream in(entry.path());
    std::smatch match;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, match, include)) found.emplace_back(entry.path().string(), match[1]);
  }
  return found;
}

TEST(Layering, TheFrameworkOutsideTheCommandIncludesNoBlockOrHwioHeader) {
  int files_with_includes = 0;
  for (const auto& [file, header] : library_includes("framework")) {
    if (file.find("/framework/cli/") != std::string::npos) {
      ++files_with_includes;
      continue;
    }
    ADD_FAILURE() << file << " includes " << header;
  }
  EXPECT_GT(files_with_includes, 0);  // the scan sees the command's includes, so it reads the files
}

TEST(Layering, TheCommandIncludesOnlyEntryPoints) {
  // Registration entry points and hwio's rig link, rig file, rig binding and rig twin (rt --twin); no block's header.
  const std::set<std::string> allowed = {"blocks/standard_blocks.h", "hwio/register.h", "hwio/rig_link.h",
                                         "hwio/rig_file.h", "hwio/rig_binding.h", "hwio/rig_twin.h"};
  for (const auto& [file, header] : library_includes("framework/cli"))
    EXPECT_TRUE(allowed.count(header)) << file << " includes " << header;
}

}  // namespace
}  // namespace rigflow::testing
