# rigflow-mpi: the MPI sweep driver. Built only when MPI is found; plain rigflow never links MPI.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  add_executable(rigflow-mpi rigflow_mpi.cc)
  target_compile_options(rigflow-mpi PRIVATE ${RIGFLOW_WARNINGS})
  target_link_libraries(rigflow-mpi PRIVATE rigflow_blocks rigflow_hwio CLI11::CLI11 MPI::MPI_C)
  set_target_properties(rigflow-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
