#pragma once
/// The one thread pool of pegnav: `pegnav eval` runs its episodes on it and `pegnav train` its
/// rollouts. The threads live as long as the pool, so a trainer that runs a batch of rollouts
/// hundreds of times starts its threads once.
///
///   pegnav::ThreadPool pool(jobs);                  // 0: one thread per core
///   std::vector<State> state(pool.size());          // one per worker, never shared
///   auto r = pool.for_each(n, [&](std::size_t worker, std::size_t item) -> pegnav::Result<void> {
///     return run(state[worker], item);
///   });
///
/// The calling thread works too (it is worker 0), so a pool of size 1 starts no thread and
/// runs every item in order on the caller.

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "pegnav/core/result.hpp"

namespace pegnav {

class ThreadPool {
 public:
  using Body = std::function<Result<void>(std::size_t worker, std::size_t item)>;

  /// `threads` workers in all, the caller of `for_each` included; 0 means one per core.
  explicit ThreadPool(std::size_t threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Workers in all (at least 1): the index range of `worker` in a body.
  std::size_t size() const { return threads_.size() + 1; }

  /// Calls `body(worker, item)` for every item of [0, n), items handed out in increasing
  /// order, at most one at a time per worker; returns when every call has returned. The first
  /// error stops the hand-out (the items already running finish) and is returned; so does an
  /// exception, rethrown here on the caller. Not reentrant: a body must not call `for_each` on
  /// the same pool, and one `for_each` runs at a time.
  Result<void> for_each(std::size_t n, const Body& body);

 private:
  void work(std::size_t worker);
  void drain(std::size_t worker);

  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  const Body* body_ = nullptr;  // the current run, guarded by m_
  std::size_t n_ = 0, next_ = 0, busy_ = 0, generation_ = 0;
  std::optional<Error> error_;
  std::exception_ptr exception_;
  bool stopping_ = false;
};

}  // namespace pegnav
