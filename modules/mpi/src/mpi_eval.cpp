// `pegnav eval --mpi` over MPI's C API. Rank 0 prepares the run's folder, broadcasts the
// episodes already finished (a resumed run), runs its share and, on a thread of its own,
// receives the others' episodes (`eval_record`s) and writes them; each other rank runs its
// share and sends every episode as it finishes, then "done" — or "failed" with its message.
// Only one thread of a process calls MPI at a time (MPI_THREAD_SERIALIZED): on rank 0 the
// receiving thread while the workers run, on the others the worker that holds run_eval's
// result lock.
#include "pegnav/mpi/mpi_eval.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <fmt/core.h>

#include "pegnav/core/log.hpp"

namespace pegnav::mpi {

namespace {

enum Tag : int { record_tag = 1, done_tag = 2, failed_tag = 3 };

/// rank 0's broadcast of the finished episodes (episodes.csv text), or this when it failed.
constexpr const char* failed_marker = "\x15pegnav: rank 0 failed";

void broadcast(std::string& text) {
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(n);
  if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
}

void send(const std::string& text, Tag tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

/// Another rank failed (or sent what rank 0 cannot write): its message, then the job ends at
/// once, rather than after rank 0's own share.
[[noreturn]] void end_job(int rank, const std::string& message) {
  log::error(fmt::format("rank {}: {}", rank, message));
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 2);
  std::abort();  // MPI_Abort does not return
}

/// Rank 0's receiving side, beside its own share: until every other rank is done.
Result<void> receive(std::stop_token stop, int ranks, const std::vector<EpisodeResult>& finished,
                     const EvalRunOptions::Append& append) {
  std::string text = std::string(episodes_csv_header) + "," + episodes_csv_status_columns + "\n";
  for (const auto& r : finished) text += episodes_csv_row(r);
  broadcast(text);
  int done = 0;
  std::string buffer;
  while (done < ranks - 1) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      if (stop.stop_requested()) return make_error(Errc::internal, "rank 0 stopped receiving");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    buffer.resize(static_cast<std::size_t>(count));
    MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    switch (status.MPI_TAG) {
      case record_tag:
        if (auto w = append(buffer); !w) end_job(status.MPI_SOURCE, w.error().message);
        break;
      case done_tag:
        ++done;
        break;
      default:
        end_job(status.MPI_SOURCE, buffer);
    }
  }
  return ok();
}

/// Another rank: its share, every episode sent to rank 0 as it finishes.
void work(int rank, int ranks, EvalOptions o, const Registry& registry, bool trajectories) {
  std::string text;
  broadcast(text);
  if (text == failed_marker) return;  // rank 0 says why
  auto parsed = parse_episodes_csv(text);
  if (!parsed) {
    send("the finished episodes from rank 0: " + parsed.error().message, failed_tag);
    return;
  }
  o.done = std::move(parsed->rows);
  o.shard = static_cast<std::size_t>(rank);
  o.shards = static_cast<std::size_t>(ranks);
  o.progress = false;
  o.keep_trajectories = false;
  o.on_result = [&](const EpisodeResult& r) -> Result<void> {
    send(eval_record(r, trajectories), record_tag);  // one at a time: run_eval's lock
    return ok();
  };
  auto results = pegnav::run_eval(o, registry);
  if (results)
    send({}, done_tag);
  else
    send(results.error().message, failed_tag);
}

}  // namespace

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

Result<EvalOutcome> run_eval(const EvalOptions& options, const Registry& registry,
                             const std::filesystem::path& dir, const EvalRunOptions& run) {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    return make_error(Errc::internal, "--mpi: MPI_Init_thread failed");
  struct Finalize {
    ~Finalize() { MPI_Finalize(); }
  } finalize;
  EvalOutcome out;
  MPI_Comm_rank(MPI_COMM_WORLD, &out.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &out.ranks);
  out.writes = out.rank == 0;
  if (provided < MPI_THREAD_SERIALIZED) {
    // Every rank sees the same level: all of them stop here.
    return make_error(Errc::internal,
                      "--mpi: this MPI library does not support MPI_THREAD_SERIALIZED");
  }
  if (out.rank != 0) {
    work(out.rank, out.ranks, options, registry, run.trajectories);
    return out;
  }
  EvalOptions o = options;
  o.shard = 0;
  o.shards = static_cast<std::size_t>(out.ranks);
  EvalRunOptions r = run;
  bool broadcast_done = false;
  if (out.ranks > 1)
    r.elsewhere = [&](std::stop_token stop, const std::vector<EpisodeResult>& finished,
                      const EvalRunOptions::Append& append) {
      broadcast_done = true;
      return receive(stop, out.ranks, finished, append);
    };
  auto results = run_eval_in(o, registry, dir, r);
  if (!results) {
    if (out.ranks > 1) {
      if (!broadcast_done) {
        // The others wait for the finished episodes: tell them there is nothing to run.
        std::string marker = failed_marker;
        broadcast(marker);
      } else {
        // They may still be running or sending: rank 0's message, then the job ends.
        log::error(results.error().message);
        std::fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
    }
    return std::move(results).error();
  }
  out.results = std::move(*results);
  return out;
}

}  // namespace pegnav::mpi
