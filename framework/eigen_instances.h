#pragma once
// The Eigen decompositions rigflow uses on dynamic-size matrices, compiled once.
//
// Eigen is header-only, so every file that calls `M.eigenvalues()` compiled the whole real Schur
// and Hessenberg machinery again: about 11 s of the compiler's time per file at -O2, 60 s for
// care_test.cc (docs/build.md). These explicit instantiation declarations tell the compiler that
// the members are compiled elsewhere (eigen_spectral_instances.cc and
// eigen_factorization_instances.cc, in rigflow_framework), so callers only emit calls. Every
// precompiled header of the build includes this file; a file compiled without it still works,
// it only instantiates the templates itself.
//
// Only functions that are not inline can be declared so: the constructors and the `compute`
// member templates defined inside Eigen's class bodies are still compiled by each caller, but
// they only forward to the members declared here.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

// Two lists, compiled in two files so that a two-core build compiles them side by side.
#define RIGFLOW_EIGEN_SPECTRAL_INSTANCES(PREFIX)                                                               \
  PREFIX class Eigen::EigenSolver<Eigen::MatrixXd>;                                                            \
  PREFIX Eigen::EigenSolver<Eigen::MatrixXd>& Eigen::EigenSolver<Eigen::MatrixXd>::compute<Eigen::MatrixXd>(   \
      const Eigen::EigenBase<Eigen::MatrixXd>&, bool);                                                         \
  PREFIX class Eigen::EigenSolver<Eigen::Matrix4d>;                                                            \
  PREFIX Eigen::EigenSolver<Eigen::Matrix4d>& Eigen::EigenSolver<Eigen::Matrix4d>::compute<Eigen::Matrix4d>(   \
      const Eigen::EigenBase<Eigen::Matrix4d>&, bool);                                                         \
  PREFIX class Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;                                                 \
  PREFIX Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>&                                                       \
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>::compute<Eigen::MatrixXd>(const Eigen::EigenBase<Eigen::MatrixXd>&, \
                                                                           int);                               \
  PREFIX class Eigen::ComplexEigenSolver<Eigen::MatrixXcd>;                                                    \
  PREFIX Eigen::ComplexEigenSolver<Eigen::MatrixXcd>&                                                          \
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd>::compute<Eigen::MatrixXcd>(const Eigen::EigenBase<Eigen::MatrixXcd>&, \
                                                                         bool);

#define RIGFLOW_EIGEN_FACTORIZATION_INSTANCES(PREFIX)                                                          \
  PREFIX class Eigen::PartialPivLU<Eigen::MatrixXd>;                                                           \
  PREFIX class Eigen::FullPivLU<Eigen::MatrixXd>;                                                              \
  PREFIX class Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;                                                    \
  PREFIX class Eigen::LLT<Eigen::MatrixXd>;                                                                    \
  PREFIX Eigen::LLT<Eigen::MatrixXd>& Eigen::LLT<Eigen::MatrixXd>::compute<Eigen::MatrixXd>(                   \
      const Eigen::EigenBase<Eigen::MatrixXd>&);                                                               \
  PREFIX class Eigen::LDLT<Eigen::MatrixXd>;                                                                   \
  PREFIX Eigen::LDLT<Eigen::MatrixXd>& Eigen::LDLT<Eigen::MatrixXd>::compute<Eigen::MatrixXd>(                 \
      const Eigen::EigenBase<Eigen::MatrixXd>&);                                                               \
  PREFIX class Eigen::JacobiSVD<Eigen::MatrixXcd>;

RIGFLOW_EIGEN_SPECTRAL_INSTANCES(extern template)
RIGFLOW_EIGEN_FACTORIZATION_INSTANCES(extern template)
