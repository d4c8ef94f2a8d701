// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Running gain-region over several processes: `mpirun -n K quadcert gain-region ...`. Each
/// process decides a slice of every chunk of boxes and the decisions are gathered in rank order
/// (certify/region.h), so every process ends with the same result and rank 0 writes it.
///
/// MPI is an optional feature of the build (CMake finds OpenMPI: Debian's libopenmpi-dev and
/// openmpi-bin; -DQUADCERT_WITH_MPI=OFF leaves it out). Without it, a program started by mpirun
/// refuses to run, since K independent copies would race to write the same files.

#include <memory>
#include <string>
#include <vector>

#include "quadcert/certify/box_exchange.h"

namespace qc {

/// True when this build has MPI compiled in.
bool mpi_compiled_in();

/// True when the environment says this process was started by an MPI launcher (OpenMPI's
/// OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK or Hydra's PMI_SIZE).
bool launched_by_mpi();

/// An initialised MPI (MPI_Init_thread, funneled: only the calling thread talks to MPI) over
/// MPI_COMM_WORLD; finalised by the destructor.
class MpiExchange final : public BoxExchange {
 public:
  /// Starts MPI when launched_by_mpi(); nullptr otherwise. Throws InvalidInput when launched
  /// by mpirun in a build without MPI.
  static std::unique_ptr<MpiExchange> start_if_launched();
  ~MpiExchange() override;
  MpiExchange(const MpiExchange&) = delete;
  MpiExchange& operator=(const MpiExchange&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  /// MPI_Allgather of the byte counts, then MPI_Allgatherv of the bytes. Throws
  /// NumericalFailure when MPI reports an error or a message exceeds 2^31 - 1 bytes.
  std::vector<std::string> all_gather(const std::string& mine) const override;
  /// Processes of the run on this machine (OMPI_COMM_WORLD_LOCAL_SIZE; 1 when unknown), to
  /// share the cores.
  int local_size() const { return local_size_; }
  /// MPI_Abort: ends every process of the run with `exit_status` (a failure on one rank that
  /// the others cannot learn of at a collective).
  [[noreturn]] void abort(int exit_status) const;

 private:
  MpiExchange() = default;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace qc
