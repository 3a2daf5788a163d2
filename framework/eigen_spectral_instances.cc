// The eigenvalue solvers declared in eigen_instances.h, compiled once for the whole build.
#include "framework/eigen_instances.h"

RIGFLOW_EIGEN_SPECTRAL_INSTANCES(template)
