// Matrices between tests and their references: a row of a reference CSV as a matrix, a
// tolerance check that prints both, and the YAML flow form of a matrix with every digit (17
// significant) for writing a reference's matrices into a diagram.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>
#include <string>

#include "tests/support/test_support.h"

namespace rigflow::testing {

// Row `index` of the reference CSV at `relative` (to the source tree), as reference_matrix reads it.
inline Eigen::MatrixXd reference_row(const std::string& relative, size_t index) {
  const auto rows = read_reference_csv(relative);
  if (index >= rows.size()) {
    ADD_FAILURE() << relative << " has no row " << index;
    return {};
  }
  return reference_matrix(rows[index]);
}

// Row `index` of a reference CSV the design tools' scripts wrote in tests/framework/control/reference/.
inline Eigen::MatrixXd control_reference(const std::string& file, size_t index) {
  return reference_row("tests/framework/control/reference/" + file, index);
}

inline void expect_matrix_near(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want, double tolerance) {
  ASSERT_EQ(got.rows(), want.rows());
  ASSERT_EQ(got.cols(), want.cols());
  EXPECT_LE((got - want).lpNorm<Eigen::Infinity>(), tolerance) << "got\n" << got << "\nwant\n" << want;
}

inline std::string yaml_matrix(const Eigen::MatrixXd& m) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s << (r ? ", [" : "[");
    for (Eigen::Index c = 0; c < m.cols(); ++c) s << (c ? ", " : "") << m(r, c);
    s << "]";
  }
  return s.str() + "]";
}

}  // namespace rigflow::testing
