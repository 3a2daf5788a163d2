# rigflow_framework: block API, diagram loading/building/compiling, solvers, control math.
file(GLOB FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cc    # control mathematics (trim, linearise, LQR)
     ${CMAKE_CURRENT_SOURCE_DIR}/realtime/*.cc   # fixed-rate executor core
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cc      # parameter and initial-condition sweeps
     ${CMAKE_CURRENT_SOURCE_DIR}/fit/*.cc)       # rigflow fit: parameter estimation from logs
list(FILTER FRAMEWORK_SOURCES EXCLUDE REGEX ".*/cli_main\\.cc$")
add_library(rigflow_framework SHARED ${FRAMEWORK_SOURCES})
target_include_directories(rigflow_framework PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rigflow_framework PRIVATE ${RIGFLOW_WARNINGS})
target_link_libraries(rigflow_framework PUBLIC
  Eigen3::Eigen yaml-cpp muparser::muparser
  SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared
  SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolspgmr_shared
  SUNDIALS::sunmatrixsparse_shared
  PkgConfig::MATIO)
# SUNDIALS' KLU sparse direct solver (SuiteSparse's KLU, Debian's libsuitesparse-dev), for
# `linear_solver: sparse` (docs/sparse.md). Without it that setting is a placed error.
option(RIGFLOW_WITH_KLU "link SUNDIALS' KLU sparse linear solver" ON)
if(RIGFLOW_WITH_KLU)
  if(NOT TARGET SUNDIALS::sunlinsolklu_shared)
    message(FATAL_ERROR "RIGFLOW_WITH_KLU is ON but this SUNDIALS has no sunlinsolklu; install libsuitesparse-dev "
                        "and SUNDIALS built with KLU, or configure with -DRIGFLOW_WITH_KLU=OFF")
  endif()
  target_link_libraries(rigflow_framework PUBLIC SUNDIALS::sunlinsolklu_shared)
  target_compile_definitions(rigflow_framework PRIVATE RIGFLOW_HAVE_KLU)
endif()

add_subdirectory(plot)  # Qt-drawn plots: a library of its own, so the rest needs no Qt
add_subdirectory(draw)  # diagram pictures laid out by Graphviz: only the rigflow command links it
add_subdirectory(monitor)  # the live monitor of rigflow rt (Qt WebSockets, Qt HTTP server)
add_subdirectory(cli)

# Eigen's decompositions, compiled once (eigen_instances.h), are Eigen's code, not ours: in a
# sanitized build they are compiled without the sanitizers, which had made them the slowest files
# of that build (115 s of CPU for one, against 48 s unsanitized; docs/build.md). Calls into them
# from rigflow's own code are still checked on rigflow's side. The precompiled header, sanitized,
# cannot serve them (clang refuses it).
# They are compiled on their own, outside the unity batches: each is one of the longest compiles.
set_source_files_properties(eigen_spectral_instances.cc eigen_factorization_instances.cc
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(RIGFLOW_SANITIZE)
  set_source_files_properties(eigen_spectral_instances.cc eigen_factorization_instances.cc
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all" SKIP_PRECOMPILE_HEADERS ON)
endif()
