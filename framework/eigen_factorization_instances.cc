// The LU, QR, Cholesky and SVD factorizations declared in eigen_instances.h, compiled once for the
// whole build.
#include "framework/eigen_instances.h"

RIGFLOW_EIGEN_FACTORIZATION_INSTANCES(template)
