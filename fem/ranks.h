// The processes of an MPI job, behind a deal.II- and MPI-free face: the plate's ranks, and the
// ranks over which an ensemble of bags is spread (coupling/job_ranks.h).
#pragma once

#include <string>
#include <vector>

namespace softimpact::fem {

// Initialises MPI (and PETSc) for the rest of the process unless the caller already did: a
// program that builds a plate need not know about MPI. Idempotent.
void ensure_mpi();
// PETSc and SLEPc report an error by printing a trace of their calls to standard error before
// it reaches us as an exception; after this they only return it, and our one-line message is
// all a user sees. Called where MPI (and PETSc) is initialised.
void quiet_petsc_errors();
// This process's rank in MPI_COMM_WORLD (initialising MPI if need be): under mpirun every rank
// runs the same DEM, and only rank 0 writes.
int process_rank();
// The number of processes in MPI_COMM_WORLD (initialising MPI if need be).
int process_count();
// The number of this job's processes on this machine (collective).
int processes_on_this_machine();
// Whether a condition holds on every rank (collective): ranks that must take the same branch
// into collective work agree on it first.
bool on_every_rank(bool condition);
// Rank 0's text, on every rank (collective).
std::string from_rank_zero(const std::string& text);
// Every rank's text, in rank order, on rank 0; empty on the others (collective).
std::vector<std::string> gathered_at_rank_zero(const std::string& text);

} // namespace softimpact::fem
