// Tiny blocks for the diagram and compiled-diagram tests, each declaring only what a test needs:
// a source of a fixed width, a pass-through of inherited width (direct feedthrough), a hold
// whose output is its state (no feedthrough), and a comparator whose one mode picks its output.
#pragma once

#include <memory>
#include <string>

#include "framework/block.h"
#include "framework/diagram.h"

namespace rigflow::testing {

// out = (1, 2, ..., width).
class CountingSource : public Block {
 public:
  explicit CountingSource(int width) { declare_output("out", width, Feedthrough::kNone); }
  std::string type_name() const override { return "counting_source"; }
  void calc_outputs(const Context& context) const override {
    for (int i = 0; i < outputs()[0].width; ++i) context.output(0)[i] = i + 1;
  }
};

// out = in, of the input's width.
class PassThrough : public Block {
 public:
  PassThrough() {
    declare_input("in");
    declare_output("out", kInheritedWidth, Feedthrough::kAll);
  }
  std::string type_name() const override { return "pass_through"; }
  void calc_outputs(const Context& context) const override {
    for (int i = 0; i < outputs()[0].width; ++i) context.output(0)[i] = context.input(0)[i];
  }
};

// out = its continuous state (width 1), which follows nothing: the input is read by no output.
class Hold : public Block {
 public:
  Hold() {
    declare_input("in", 1);
    declare_output("out", 1, Feedthrough::kNone);
    declare_continuous_state(Eigen::VectorXd::Zero(1));
  }
  std::string type_name() const override { return "hold"; }
  void calc_outputs(const Context& context) const override { context.output(0)[0] = context.state()[0]; }
};

// One mode: 1 when the input is above 0, else 0. out = `high` in mode 1, `low` in mode 0 (read
// from the mode, so a new mode shows only after the next output pass). `feedthrough` says
// whether the schedule must compute the input first.
class Comparator : public Block {
 public:
  Comparator(double low, double high, bool feedthrough) : low_(low), high_(high) {
    declare_input("in", 1);
    declare_output("out", 1, feedthrough ? Feedthrough::kAll : Feedthrough::kNone);
    declare_modes(1);
  }
  std::string type_name() const override { return "comparator"; }
  void calc_outputs(const Context& context) const override {
    context.output(0)[0] = context.modes()[0] == 1 ? high_ : low_;
  }
  void update_modes(const Context& context) const override { context.modes()[0] = context.input(0)[0] > 0 ? 1 : 0; }

 private:
  double low_, high_;
};

// Adds `block` to `diagram` under `name`; returns its index.
inline int add(Diagram& diagram, const std::string& name, std::unique_ptr<Block> block) {
  block->set_name(name);
  return diagram.add_block(std::move(block));
}

}  // namespace rigflow::testing
