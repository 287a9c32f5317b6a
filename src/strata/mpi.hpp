#pragma once
// The MPI transport of Strata's compositor and of a Renderer across ranks (link strata::mpi):
// MpiSession (MPI_Init to MPI_Finalize) and MpiCommunicator (MPI_COMM_WORLD as a Communicator).
#include "strata/mpi/mpi_communicator.hpp"
