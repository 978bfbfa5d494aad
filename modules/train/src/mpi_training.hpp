#pragma once
// Inside the trainer (not installed): `pegnav train --mpi`. Rank 0 is the learner and writes
// the run; every other rank is a rollout worker with `training.threads` navigators of its own.
//
// Synchronous mode (training.mpi_mode: sync): each batch is the next ranks x threads episodes,
// episode j of it on rank j % ranks (rank 0 rolls out too), all with the learner's current
// weights; the learner waits for the whole batch. The episodes, the order in which they enter
// the replay buffer and the updates are those of the threaded trainer with ranks x threads
// threads and the same seed, so curves.csv and eval.csv are the same but for wall_s.
// Asynchronous mode (training.mpi_mode: async): a worker rank that returns a batch gets the
// next one at once, with the latest weights; the learner consumes batches as they arrive and
// only evaluates on its own threads. Rollouts and learning overlap; the results depend on
// timing.
//
// Messages: an order (greedy or not, the weights when they changed, the tasks) to a worker; a
// batch of rollouts (each episode's outcome and its transitions, in the replay buffer's
// encoding) back. A rank that fails says why to rank 0, which ends the job with "rank N: ...".

#include <memory>
#include <string>

#include "rollouts.hpp"

namespace pegnav::train::detail {

/// Whether this build has MPI (Open MPI found at configure time).
bool mpi_built();
/// Whether an MPI launcher (mpirun, srun) started this process.
bool mpi_launched();

/// Ends every rank of the job (after the caller said why).
[[noreturn]] void abort_mpi_job(int code);

class MpiJob {
 public:
  /// Initialises MPI (finalised when the job is destroyed).
  static Result<MpiJob> start();
  MpiJob(MpiJob&&) noexcept;
  MpiJob& operator=(MpiJob&&) noexcept;
  ~MpiJob();

  int rank() const;
  int ranks() const;

  /// Rank 0: `own` is its own set-up; waits for every other rank's. The first failure, its own
  /// or "rank N: ..." of another, is returned after the others were let go.
  Result<void> gather_ready(const Result<void>& own);
  /// Another rank: reports its set-up (`setup`, and its navigators' count) to rank 0, then
  /// runs the orders it gets with `agent` (null only when the set-up failed) until rank 0 lets
  /// it go. A failure is sent to rank 0 (which ends the job) and returned.
  Result<void> serve(const Result<void>& setup, std::vector<Worker> workers, SacAgent* agent,
                     const TrainParams& tp);
  /// Rank 0's collector over every rank (after `gather_ready`), for `tp.mpi_mode`. Counts the
  /// bytes it sends and receives for the summary.
  std::unique_ptr<Collector> collector(std::vector<Worker> own, TaskOf task_of,
                                       const TrainParams& tp);

 private:
  struct Impl;
  explicit MpiJob(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pegnav::train::detail
