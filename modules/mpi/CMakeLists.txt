# `pegnav eval --mpi` and `pegnav train --mpi`: runs over the ranks of an MPI job (used by the
# cli and the trainer only).
if(NOT PEGNAV_MPI_FOUND)
  return()
endif()
pegnav_add_module(mpi
  SOURCES src/comm.cpp src/mpi_eval.cpp
  PUBLIC_DEPS pegnav::nav
  PRIVATE_DEPS MPI::MPI_C fmt::fmt
  INTERNAL)
# The C API only: Open MPI's mpi.h would otherwise pull in its removed C++ bindings.
target_compile_definitions(pegnav_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
