// `pegnav eval --mpi` over MPI (pegnav/mpi/comm.hpp). Rank 0 prepares the run's folder, broadcasts the
// episodes already finished (a resumed run), runs its share and, on a thread of its own,
// receives the others' episodes (`eval_record`s) and writes them; each other rank runs its
// share and sends every episode as it finishes, then "done" — or "failed" with its message.
// Only one thread of a process calls MPI at a time (MPI_THREAD_SERIALIZED): on rank 0 the
// receiving thread while the workers run, on the others the worker that holds run_eval's
// result lock.
#include "pegnav/mpi/mpi_eval.hpp"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <fmt/core.h>

#include "pegnav/core/log.hpp"
#include "pegnav/mpi/comm.hpp"

namespace pegnav::mpi {

namespace {

enum Tag : int { record_tag = 1, done_tag = 2, failed_tag = 3 };

/// rank 0's broadcast of the finished episodes (episodes.csv text), or this when it failed.
constexpr const char* failed_marker = "\x15pegnav: rank 0 failed";

void send(const std::string& text, Tag tag) { mpi::send(0, tag, text); }

/// Another rank failed (or sent what rank 0 cannot write): its message, then the job ends at
/// once, rather than after rank 0's own share.
[[noreturn]] void end_job(int rank, const std::string& message) {
  log::error(fmt::format("rank {}: {}", rank, message));
  std::fflush(stderr);
  abort_job(2);
}

/// Rank 0's receiving side, beside its own share: until every other rank is done.
Result<void> receive(std::stop_token stop, int ranks, const std::vector<EpisodeResult>& finished,
                     const EvalRunOptions::Append& append) {
  std::string text = std::string(episodes_csv_header) + "," + episodes_csv_status_columns + "\n";
  for (const auto& r : finished) text += episodes_csv_row(r);
  broadcast(text);
  int done = 0;
  while (done < ranks - 1) {
    auto m = try_receive();
    if (!m) {
      if (stop.stop_requested()) return make_error(Errc::internal, "rank 0 stopped receiving");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    switch (m->tag) {
      case record_tag:
        if (auto w = append(m->bytes); !w) end_job(m->source, w.error().message);
        break;
      case done_tag:
        ++done;
        break;
      default:
        end_job(m->source, m->bytes);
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

Result<EvalOutcome> run_eval(const EvalOptions& options, const Registry& registry,
                             const std::filesystem::path& dir, const EvalRunOptions& run) {
  auto session = Session::start();
  if (!session) return std::move(session).error();
  EvalOutcome out;
  out.rank = session->rank();
  out.ranks = session->ranks();
  out.writes = out.rank == 0;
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
        abort_job(2);
      }
    }
    return std::move(results).error();
  }
  out.results = std::move(*results);
  return out;
}

}  // namespace pegnav::mpi
