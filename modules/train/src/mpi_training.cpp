#include "mpi_training.hpp"

#ifdef PEGNAV_TRAIN_MPI

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "pegnav/core/log.hpp"
#include "pegnav/mpi/comm.hpp"
#include "pegnav/train/replay.hpp"

namespace pegnav::train::detail {

namespace {

enum Tag : int {
  ready_tag = 11,
  failed_tag = 12,
  order_tag = 13,
  rollouts_tag = 14,
  stop_tag = 15
};

/// A rank failed, or sent what rank 0 cannot read: its message, then the job ends.
[[noreturn]] void end_job(int rank, const std::string& message) {
  log::error(fmt::format("train: rank {}: {}", rank, message));
  std::fflush(stderr);
  mpi::abort_job(2);
}

struct Order {
  bool greedy = false;
  std::string weights;  ///< empty: the weights of the previous order
  std::vector<Task> tasks;
};

std::string encode(const Order& o) {
  mpi::Writer w;
  w.put(static_cast<std::uint8_t>(o.greedy ? 1 : 0)).put_string(o.weights);
  w.put(static_cast<std::uint64_t>(o.tasks.size()));
  for (const auto& t : o.tasks) w.put_string(t.map).put_string(t.map_path).put(t.seed);
  return std::move(w.bytes);
}

Result<Order> decode_order(const std::string& bytes) {
  mpi::Reader r(bytes);
  Order o;
  std::uint8_t greedy = 0;
  std::uint64_t n = 0;
  bool good = r.get(greedy) && r.get_string(o.weights) && r.get(n);
  for (std::uint64_t i = 0; good && i < n; ++i) {
    Task t;
    good = r.get_string(t.map) && r.get_string(t.map_path) && r.get(t.seed);
    o.tasks.push_back(std::move(t));
  }
  if (!good || !r.at_end()) return make_error(Errc::invalid_input, "a malformed order from rank 0");
  o.greedy = greedy == 1;
  return o;
}

/// What the learner reads of an episode (trainer.cpp: curves.csv, eval.csv) and its transitions.
std::string encode(const std::vector<Rollout>& rollouts) {
  mpi::Writer w;
  w.put(static_cast<std::uint64_t>(rollouts.size()));
  for (const auto& r : rollouts) {
    const auto& e = r.result;
    w.put_string(e.map).put(e.seed).put(e.steps).put(e.decisions);
    w.put(static_cast<std::uint8_t>(e.success ? 1 : 0)).put(e.path_length_m).put(e.spl);
    w.put(r.reward);
    std::vector<const Transition*> ts;
    for (const auto& t : r.transitions) ts.push_back(&t);
    w.put_string(encode_transitions(ts));
  }
  return std::move(w.bytes);
}

Result<std::vector<Rollout>> decode_rollouts(const std::string& bytes) {
  mpi::Reader r(bytes);
  std::uint64_t n = 0;
  if (!r.get(n)) return make_error(Errc::invalid_input, "malformed rollouts (no count)");
  std::vector<Rollout> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    Rollout ro;
    auto& e = ro.result;
    std::uint8_t success = 0;
    std::string transitions;
    if (!r.get_string(e.map) || !r.get(e.seed) || !r.get(e.steps) || !r.get(e.decisions) ||
        !r.get(success) || !r.get(e.path_length_m) || !r.get(e.spl) || !r.get(ro.reward) ||
        !r.get_string(transitions))
      return make_error(Errc::invalid_input, fmt::format("malformed rollout {} of {}", i, n));
    e.success = success == 1;
    auto ts = decode_transitions(transitions);
    if (!ts)
      return make_error(Errc::invalid_input, fmt::format("rollout {}: {}", i, ts.error().message));
    ro.transitions = std::move(*ts);
    out.push_back(std::move(ro));
  }
  if (!r.at_end()) return make_error(Errc::invalid_input, "malformed rollouts (trailing bytes)");
  return out;
}

/// Bytes over the wire, as rank 0 sees them.
struct Traffic {
  std::atomic<std::uint64_t> orders{0}, order_bytes{0}, weight_sends{0}, weight_bytes{0};
  std::atomic<std::uint64_t> episodes{0}, rollout_bytes{0};

  std::string summary(int ranks) const {
    const double ep = static_cast<double>(std::max<std::uint64_t>(episodes, 1));
    const double ws = static_cast<double>(std::max<std::uint64_t>(weight_sends, 1));
    return fmt::format(
        "MPI, {} ranks: {:.2f} MB of rollouts received ({:.1f} kB per episode, {} episodes), "
        "{:.2f} MB of orders sent ({} orders, {} with weights, {:.1f} kB each)",
        ranks, static_cast<double>(rollout_bytes) / 1e6,
        static_cast<double>(rollout_bytes) / ep / 1e3, episodes.load(),
        static_cast<double>(order_bytes) / 1e6, orders.load(), weight_sends.load(),
        static_cast<double>(weight_bytes) / ws / 1e3);
  }
};

/// Sends an order to `rank`, with the weights unless that rank already has them.
void send_order(int rank, bool greedy, const std::string& weights, std::string& rank_has,
                std::vector<Task> tasks, Traffic& traffic) {
  Order o{greedy, {}, std::move(tasks)};
  if (rank_has != weights) {
    o.weights = weights;
    rank_has = weights;
    ++traffic.weight_sends;
    traffic.weight_bytes += weights.size();
  }
  const std::string bytes = encode(o);
  ++traffic.orders;
  traffic.order_bytes += bytes.size();
  mpi::send(rank, order_tag, bytes);
}

/// The rollouts a rank sent back: its order's episodes, or the end of the job.
std::vector<Rollout> take_rollouts(const mpi::Message& m, Traffic& traffic) {
  if (m.tag == failed_tag) end_job(m.source, m.bytes);
  if (m.tag != rollouts_tag)
    end_job(m.source, fmt::format("an unexpected message (tag {})", m.tag));
  auto rollouts = decode_rollouts(m.bytes);
  if (!rollouts) end_job(m.source, rollouts.error().message);
  traffic.episodes += rollouts->size();
  traffic.rollout_bytes += m.bytes.size();
  return std::move(*rollouts);
}

/// What both modes hold: rank 0's own navigators, each rank's, the weights each rank has.
class RanksCollector : public Collector {
 public:
  std::string traffic() const override {
    return traffic_.summary(static_cast<int>(threads_.size()));
  }

 protected:
  RanksCollector(std::vector<Worker> own, std::vector<std::int64_t> threads, TaskOf task_of,
                 const TrainParams& tp)
      : own_(std::move(own)),
        pool_(own_.size()),
        threads_(std::move(threads)),
        has_(threads_.size()),
        task_of_(std::move(task_of)),
        tp_(tp) {
    threads_[0] = static_cast<std::int64_t>(own_.size());
  }

  std::vector<Worker> own_;
  ThreadPool pool_;
  std::vector<std::int64_t> threads_;  ///< per rank
  std::vector<std::string> has_;       ///< the weights each rank holds
  TaskOf task_of_;
  TrainParams tp_;
  Traffic traffic_;
};

/// Synchronous: every batch over every rank, the learner waiting for all of it.
class SyncCollector final : public RanksCollector {
 public:
  SyncCollector(std::vector<Worker> own, std::vector<std::int64_t> threads, TaskOf task_of,
                const TrainParams& tp)
      : RanksCollector(std::move(own), std::move(threads), std::move(task_of), tp) {
    for (const auto t : threads_) batch_ += t;
  }

  Result<std::vector<Rollout>> collect(const SacAgent& agent, std::int64_t collected,
                                       std::int64_t total) override {
    std::vector<Task> tasks;
    for (std::int64_t i = 0; i < std::min(batch_, total - collected); ++i)
      tasks.push_back(task_of_(collected + i));
    return run(agent, tasks, false);
  }
  Result<std::vector<Rollout>> evaluate(const SacAgent& agent,
                                        const std::vector<Task>& tasks) override {
    return run(agent, tasks, true);
  }
  void finish() override {
    for (int r = 1; r < static_cast<int>(threads_.size()); ++r) mpi::send(r, stop_tag, {});
  }

 private:
  /// Rank 0 takes the first tasks, rank 1 the next as many as it has threads, and so on (a
  /// longer list goes round again); the rollouts come back in task order.
  Result<std::vector<Rollout>> run(const SacAgent& agent, const std::vector<Task>& tasks,
                                   bool greedy) {
    const auto ranks = threads_.size();
    std::vector<std::vector<std::size_t>> share(ranks);
    for (std::size_t i = 0, r = 0, used = 0; i < tasks.size(); ++i) {
      share[r].push_back(i);
      if (++used == static_cast<std::size_t>(threads_[r])) {
        used = 0;
        r = (r + 1) % ranks;
      }
    }
    const std::string weights = agent.actor_weights();
    for (std::size_t r = 1; r < ranks; ++r) {
      if (share[r].empty()) continue;
      std::vector<Task> mine;
      for (const auto i : share[r]) mine.push_back(tasks[i]);
      send_order(static_cast<int>(r), greedy, weights, has_[r], std::move(mine), traffic_);
    }
    std::vector<Task> mine;
    for (const auto i : share[0]) mine.push_back(tasks[i]);
    auto local = run_parallel(pool_, own_, agent, mine, greedy, tp_);
    if (!local) return std::move(local).error();
    std::vector<Rollout> out(tasks.size());
    for (std::size_t k = 0; k < share[0].size(); ++k) out[share[0][k]] = std::move((*local)[k]);
    for (std::size_t r = 1; r < ranks; ++r) {
      if (share[r].empty()) continue;
      auto got = take_rollouts(mpi::receive(static_cast<int>(r)), traffic_);
      if (got.size() != share[r].size())
        end_job(static_cast<int>(r),
                fmt::format("{} rollouts for an order of {}", got.size(), share[r].size()));
      for (std::size_t k = 0; k < got.size(); ++k) out[share[r][k]] = std::move(got[k]);
    }
    return out;
  }

  std::int64_t batch_ = 0;
};

/// Asynchronous: a thread of rank 0 (the only one that calls MPI while it runs) hands every
/// worker rank its next order the moment it returns a batch, with the weights the learner
/// published last; the learner takes the batches in the order they arrive. When the learner
/// falls behind (as many batches waiting as there are worker ranks), a returning rank waits
/// for its next order until the learner takes one: memory stays bounded however many ranks
/// roll out.
class AsyncCollector final : public RanksCollector {
 public:
  AsyncCollector(std::vector<Worker> own, std::vector<std::int64_t> threads, TaskOf task_of,
                 const TrainParams& tp)
      : RanksCollector(std::move(own), std::move(threads), std::move(task_of), tp) {}
  ~AsyncCollector() override { finish(); }

  Result<std::vector<Rollout>> collect(const SacAgent& agent, std::int64_t collected,
                                       std::int64_t total) override {
    std::unique_lock lock(m_);
    weights_ = agent.actor_weights();
    if (!comm_.joinable()) {
      dispatched_ = collected;
      total_ = total;
      comm_ = std::jthread([this](std::stop_token stop) { serve(stop); });
    }
    arrived_.wait(lock, [&] { return !batches_.empty(); });
    auto batch = std::move(batches_.front());
    batches_.pop_front();
    return batch;
  }
  /// On rank 0's own threads; the worker ranks go on collecting meanwhile.
  Result<std::vector<Rollout>> evaluate(const SacAgent& agent,
                                        const std::vector<Task>& tasks) override {
    return run_parallel(pool_, own_, agent, tasks, true, tp_);
  }
  void finish() override {
    if (!comm_.joinable()) {
      // Never started: the workers wait for their first order.
      if (!released_)
        for (int r = 1; r < static_cast<int>(threads_.size()); ++r) mpi::send(r, stop_tag, {});
      released_ = true;
      return;
    }
    comm_.request_stop();
    comm_.join();
  }

 private:
  /// The next tasks for `rank` with the latest weights, if the budget has any left.
  void dispatch(int rank, int& outstanding) {
    std::vector<Task> tasks;
    std::string weights;
    {
      std::lock_guard lock(m_);
      const auto n = std::min(threads_[static_cast<std::size_t>(rank)], total_ - dispatched_);
      for (std::int64_t i = 0; i < n; ++i) tasks.push_back(task_of_(dispatched_ + i));
      dispatched_ += n;
      weights = weights_;
    }
    if (tasks.empty()) return;
    send_order(rank, false, weights, has_[static_cast<std::size_t>(rank)], std::move(tasks),
               traffic_);
    ++outstanding;
  }

  void serve(std::stop_token stop) {
    const auto workers = threads_.size() - 1;
    int outstanding = 0;
    std::deque<int> waiting;  // ranks whose next order waits for the learner
    for (int r = 1; r < static_cast<int>(threads_.size()); ++r) dispatch(r, outstanding);
    // The learner stops once it has its whole budget, which is everything dispatched.
    while (!(stop.stop_requested() && outstanding == 0)) {
      while (!waiting.empty() && queued() < workers) {
        dispatch(waiting.front(), outstanding);
        waiting.pop_front();
      }
      auto m = mpi::try_receive();
      if (!m) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      --outstanding;
      auto rollouts = take_rollouts(*m, traffic_);
      {
        std::lock_guard lock(m_);
        batches_.push_back(std::move(rollouts));
      }
      arrived_.notify_one();
      if (queued() <= workers)
        dispatch(m->source, outstanding);
      else
        waiting.push_back(m->source);
    }
    for (int r = 1; r < static_cast<int>(threads_.size()); ++r) mpi::send(r, stop_tag, {});
    released_ = true;
  }

  /// Batches received that the learner has not taken yet.
  std::size_t queued() {
    std::lock_guard lock(m_);
    return batches_.size();
  }

  std::mutex m_;
  std::condition_variable arrived_;
  std::deque<std::vector<Rollout>> batches_;  // guarded by m_
  std::string weights_;                       // guarded by m_
  std::int64_t dispatched_ = 0, total_ = 0;   // guarded by m_
  bool released_ = false;
  std::jthread comm_;
};

}  // namespace

struct MpiJob::Impl {
  mpi::Session session;
  std::vector<std::int64_t> threads;  ///< each rank's navigators (rank 0's filled in later)
};

bool mpi_built() {
  return true;
}
bool mpi_launched() {
  return mpi::launched();
}
void abort_mpi_job(int code) {
  mpi::abort_job(code);
}

MpiJob::MpiJob(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MpiJob::MpiJob(MpiJob&&) noexcept = default;
MpiJob& MpiJob::operator=(MpiJob&&) noexcept = default;
MpiJob::~MpiJob() = default;

Result<MpiJob> MpiJob::start() {
  auto s = mpi::Session::start();
  if (!s) return std::move(s).error();
  const auto ranks = static_cast<std::size_t>(s->ranks());
  return MpiJob(std::make_unique<Impl>(Impl{std::move(*s), std::vector<std::int64_t>(ranks, 0)}));
}

int MpiJob::rank() const {
  return impl_->session.rank();
}
int MpiJob::ranks() const {
  return impl_->session.ranks();
}

Result<void> MpiJob::gather_ready(const Result<void>& own) {
  std::optional<Error> first;
  if (!own) first = own.error();
  for (int r = 1; r < ranks(); ++r) {
    const auto m = mpi::receive(r);
    mpi::Reader in(m.bytes);
    std::int64_t threads = 0;
    if (m.tag == ready_tag && in.get(threads) && threads > 0) {
      impl_->threads[static_cast<std::size_t>(r)] = threads;
    } else if (!first) {
      first = Error{Errc::invalid_input,
                    fmt::format("rank {}: {}", r,
                                m.tag == failed_tag ? m.bytes : "an unexpected first message")};
    }
  }
  if (first) {
    for (int r = 1; r < ranks(); ++r) mpi::send(r, stop_tag, {});
    return *first;
  }
  return ok();
}

Result<void> MpiJob::serve(const Result<void>& setup, std::vector<Worker> workers, SacAgent* agent,
                           const TrainParams& tp) {
  // A failure is rank 0's to report: it ends the job (or, during the set-up, lets us go).
  auto fail = [&](const Error& e) -> Result<void> {
    mpi::send(0, failed_tag, e.message);
    (void)mpi::receive(0, stop_tag);
    return e;
  };
  if (!setup) return fail(setup.error());
  mpi::send(0, ready_tag, mpi::Writer{}.put(static_cast<std::int64_t>(workers.size())).bytes);
  ThreadPool pool(workers.size());
  for (;;) {
    const auto m = mpi::receive(0);
    if (m.tag == stop_tag) return ok();
    auto order = decode_order(m.bytes);
    if (!order) return fail(order.error());
    if (!order->weights.empty())
      if (auto w = agent->set_actor_weights(order->weights); !w) return fail(w.error());
    auto rollouts = run_parallel(pool, workers, *agent, order->tasks, order->greedy, tp);
    if (!rollouts) return fail(rollouts.error());
    mpi::send(0, rollouts_tag, encode(*rollouts));
  }
}

std::unique_ptr<Collector> MpiJob::collector(std::vector<Worker> own, TaskOf task_of,
                                             const TrainParams& tp) {
  if (tp.mpi_mode == "async" && ranks() > 1)
    return std::make_unique<AsyncCollector>(std::move(own), impl_->threads, std::move(task_of), tp);
  return std::make_unique<SyncCollector>(std::move(own), impl_->threads, std::move(task_of), tp);
}

}  // namespace pegnav::train::detail

#else  // a build without MPI: `--mpi` runs as one rank (trainer.cpp says so)

#include <cstdlib>

namespace pegnav::train::detail {

struct MpiJob::Impl {};

bool mpi_built() {
  return false;
}
bool mpi_launched() {
  return false;
}
void abort_mpi_job(int) {
  std::abort();
}

MpiJob::MpiJob(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MpiJob::MpiJob(MpiJob&&) noexcept = default;
MpiJob& MpiJob::operator=(MpiJob&&) noexcept = default;
MpiJob::~MpiJob() = default;
Result<MpiJob> MpiJob::start() {
  return make_error(Errc::internal, "--mpi: this pegnav was built without MPI");
}
int MpiJob::rank() const {
  return 0;
}
int MpiJob::ranks() const {
  return 1;
}
Result<void> MpiJob::gather_ready(const Result<void>& own) {
  return own;
}
Result<void> MpiJob::serve(const Result<void>& setup, std::vector<Worker>, SacAgent*,
                           const TrainParams&) {
  return setup;
}
std::unique_ptr<Collector> MpiJob::collector(std::vector<Worker> own, TaskOf task_of,
                                             const TrainParams& tp) {
  return threaded_collector(std::move(own), std::move(task_of), tp);
}

}  // namespace pegnav::train::detail

#endif
