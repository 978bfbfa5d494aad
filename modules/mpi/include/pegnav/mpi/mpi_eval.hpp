#pragma once
/// `pegnav eval --mpi`: one evaluation spread over the ranks of an MPI job (mpirun, Slurm's
/// srun). Every rank runs a fixed share of the episodes (`EvalOptions::shard`: episode i on
/// rank i % ranks) with its own threads; rank 0 also writes the run's files, as
/// `run_eval_in` does, receiving the others' finished episodes as they come. The outputs are
/// those of a single-process run of the same arguments (timing columns aside) for any number
/// of ranks, and a run whose rank died is completed by `--resume`, with or without MPI.

#include <filesystem>
#include <vector>

#include "pegnav/core/result.hpp"
#include "pegnav/mpi/comm.hpp"
#include "pegnav/nav/eval.hpp"

namespace pegnav::mpi {

/// What a rank did: rank 0 (`writes`) returns the run's results; the others none.
struct EvalOutcome {
  int rank = 0, ranks = 1;
  bool writes = true;
  std::vector<EpisodeResult> results;
};

/// Initialises MPI, runs the evaluation and finalises MPI. A failure on any rank (its maps do
/// not load, a config is refused, a write fails) ends the run on every rank with that rank's
/// message, prefixed "rank N: ", as rank 0's error; the others are stopped (MPI_Abort when
/// they cannot be reached otherwise), so no rank waits for ever.
Result<EvalOutcome> run_eval(const EvalOptions& options, const Registry& registry,
                             const std::filesystem::path& dir, const EvalRunOptions& run);

}  // namespace pegnav::mpi
