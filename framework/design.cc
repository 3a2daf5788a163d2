#include "framework/design.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "framework/diagram.h"
#include "framework/error.h"

namespace rigflow {

const Block& DesignContext::dependency(int index) const { return diagram_.block(dependencies_.at(index)); }

const DesignResult* DesignContext::dependency_design(int index) const {
  return diagram_.design(dependencies_.at(index));
}

void DesignContext::fail_kind(int index, const std::string& what) const {
  const Block& block = dependency(index);
  const auto declared = diagram_.block(block_).design_dependencies();
  throw std::invalid_argument("'" + declared.at(index).key + "': block '" + block.name() + "' is not " + what);
}

namespace {

std::vector<std::string> all_names(const Diagram& d) {
  std::vector<std::string> names;
  for (int b = 0; b < d.num_blocks(); ++b) names.push_back(d.block(b).name());
  return names;
}

// Each block's dependencies as block indices; throws UserError for a name that is not there.
std::vector<std::vector<int>> resolve_dependencies(const Diagram& d) {
  std::vector<std::vector<int>> dependencies(d.num_blocks());
  for (int b = 0; b < d.num_blocks(); ++b) {
    for (const DesignDependency& dependency : d.block(b).design_dependencies()) {
      const int found = d.find_block(b, dependency.name);
      if (found < 0)
        throw UserError(d.block_location(b), "block '" + d.block(b).name() + "': '" + dependency.key +
                                                 "': no block named '" + dependency.name + "' in the diagram" +
                                                 did_you_mean(dependency.name, all_names(d)));
      dependencies[b].push_back(found);
    }
  }
  return dependencies;
}

bool designs(const Block& block) { return block.has_design() || !block.design_dependencies().empty(); }

// Designing blocks, each after the designing blocks it depends on. A cycle is reported at its
// first block, naming every block on it.
std::vector<int> design_order(const Diagram& d, const std::vector<std::vector<int>>& dependencies) {
  enum Colour { kNew, kOnPath, kDone };
  std::vector<Colour> colour(d.num_blocks(), kNew);
  std::vector<int> order, path;
  std::function<void(int)> visit = [&](int b) {
    colour[b] = kOnPath;
    path.push_back(b);
    for (int next : dependencies[b]) {
      if (!designs(d.block(next))) continue;  // read as built: no order needed
      if (colour[next] == kOnPath) {
        std::string cycle;
        for (auto it = std::find(path.begin(), path.end(), next); it != path.end(); ++it)
          cycle += d.block(*it).name() + " -> ";
        throw UserError(d.block_location(next), "design dependency cycle: " + cycle + d.block(next).name() +
                                                    " (each designs from the next; break the cycle)");
      }
      if (colour[next] == kNew) visit(next);
    }
    path.pop_back();
    colour[b] = kDone;
    order.push_back(b);
  };
  for (int b = 0; b < d.num_blocks(); ++b)
    if (colour[b] == kNew && designs(d.block(b))) visit(b);
  return order;
}

// What changed in block `name`: the entry under "" (changes that reach every block, such as a
// diagram parameter) and the block's own.
std::string own_fingerprint(const std::map<std::string, std::string>& fingerprints, const std::string& name) {
  std::string text;
  for (const std::string& key : {std::string(), name}) {
    auto it = fingerprints.find(key);
    if (it != fingerprints.end()) text += it->second + ";";
  }
  return text;
}

}  // namespace

void run_design_stage(Diagram& d, DesignCache* cache, const std::map<std::string, std::string>& fingerprints) {
  if (d.designed()) throw std::logic_error("the design stage has already run on this diagram");
  const std::vector<std::vector<int>> dependencies = resolve_dependencies(d);
  std::vector<std::string> closure(d.num_blocks());  // fingerprint of everything a design read
  for (int b : design_order(d, dependencies)) {
    const Block& block = d.block(b);
    std::string fingerprint = own_fingerprint(fingerprints, block.name());
    for (int dependency : dependencies[b])
      fingerprint += "|" + (designs(d.block(dependency)) ? closure[dependency]
                                                          : own_fingerprint(fingerprints, d.block(dependency).name()));
    closure[b] = fingerprint;
    if (cache) {
      auto it = cache->entries.find(block.name());
      if (it != cache->entries.end() && it->second.fingerprint == fingerprint &&
          it->second.parameters.size() == d.parameter_values(b).size()) {
        d.mutable_parameter_values(b) = it->second.parameters;
        d.set_design(b, it->second.result);
        ++cache->reused;
        continue;
      }
    }
    DesignContext context(d, b, dependencies[b], d.mutable_parameter_values(b));
    try {
      d.set_design(b, block.design(context));
    } catch (const std::invalid_argument& e) {
      throw UserError(d.block_location(b), "block '" + block.name() + "': " + e.what());
    }
    if (cache) {
      cache->entries[block.name()] = {fingerprint, d.shared_design(b), d.parameter_values(b)};
      ++cache->designed;
    }
  }
  d.mark_designed();
}

}  // namespace rigflow
