// SPDX-License-Identifier: MIT
#include "quadcert/certify/mpi_exchange.h"

#include <cstdlib>
#include <limits>

#include "quadcert/core/error.h"

#ifdef QUADCERT_WITH_MPI
// MPI is called through its profiling names (PMPI_*, the same functions by the MPI standard):
// the sequential MUMPS that Ipopt links (libmumps_common_seq) defines stub MPI_Init,
// MPI_Comm_rank and MPI_Finalize in C, which would otherwise be bound instead of OpenMPI's
// (every rank then reports rank 0).
#include <mpi.h>
#endif

namespace qc {

namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return (end != nullptr && *end == '\0' && n > 0 && n < std::numeric_limits<int>::max())
             ? int(n)
             : fallback;
}

}  // namespace

bool mpi_compiled_in() {
#ifdef QUADCERT_WITH_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

std::unique_ptr<MpiExchange> MpiExchange::start_if_launched() {
  if (!launched_by_mpi()) return nullptr;
#ifdef QUADCERT_WITH_MPI
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::unique_ptr<MpiExchange> m(new MpiExchange());
  PMPI_Comm_rank(MPI_COMM_WORLD, &m->rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &m->size_);
  m->local_size_ = env_int("OMPI_COMM_WORLD_LOCAL_SIZE", 1);
  return m;
#else
  if (env_int("OMPI_COMM_WORLD_SIZE", 1) == 1 && env_int("PMI_SIZE", 1) == 1) return nullptr;
  throw InvalidInput(
      "started by mpirun, but this quadcert was built without MPI (install libopenmpi-dev and "
      "openmpi-bin and rebuild with -DQUADCERT_WITH_MPI=ON), so each process would run the whole "
      "job and write the same files; run it without mpirun");
#endif
}

MpiExchange::~MpiExchange() {
#ifdef QUADCERT_WITH_MPI
  int finalized = 0;
  PMPI_Finalized(&finalized);
  if (finalized == 0) PMPI_Finalize();
#endif
}

std::vector<std::string> MpiExchange::all_gather(const std::string& mine) const {
#ifdef QUADCERT_WITH_MPI
  if (mine.size() > std::size_t(std::numeric_limits<int>::max())) {
    throw NumericalFailure("MPI exchange: a message of " + std::to_string(mine.size()) +
                           " bytes exceeds MPI's int count");
  }
  const int count = int(mine.size());
  std::vector<int> counts(std::size_t(size_), 0);
  if (PMPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD) !=
      MPI_SUCCESS) {
    throw NumericalFailure("MPI_Allgather failed");
  }
  std::vector<int> displacements(std::size_t(size_), 0);
  long long total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    if (total > std::numeric_limits<int>::max()) {
      throw NumericalFailure("MPI exchange: the gathered messages exceed MPI's int count");
    }
    displacements[r] = int(total);
    total += counts[r];
  }
  std::string all(std::size_t(total), '\0');
  if (PMPI_Allgatherv(mine.data(), count, MPI_CHAR, all.data(), counts.data(), displacements.data(),
                      MPI_CHAR, MPI_COMM_WORLD) != MPI_SUCCESS) {
    throw NumericalFailure("MPI_Allgatherv failed");
  }
  std::vector<std::string> out;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    out.push_back(all.substr(std::size_t(displacements[r]), std::size_t(counts[r])));
  }
  return out;
#else
  return {mine};
#endif
}

void MpiExchange::abort(int exit_status) const {
#ifdef QUADCERT_WITH_MPI
  PMPI_Abort(MPI_COMM_WORLD, exit_status);
#endif
  std::_Exit(exit_status);
}

}  // namespace qc
