// Writes a ResultTable as a MATLAB/Octave .mat file (through matio): variables `t` (N x 1),
// `signals` (N x M), `labels` (1 x M cell of strings), and one N x 1 variable per column with
// a name made MATLAB-safe ("plant.x[1]" -> "plant_x_1").
#pragma once

#include <string>

#include "framework/simulator.h"

namespace rigflow {

void write_mat_file(const std::string& path, const ResultTable& table);

// "plant.x[1]" -> "plant_x_1": letters, digits and '_', starting with a letter.
std::string matlab_name(const std::string& label);

}  // namespace rigflow
