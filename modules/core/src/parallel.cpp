#include "pegnav/core/parallel.hpp"

#include <algorithm>

namespace pegnav {

ThreadPool::ThreadPool(std::size_t threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads_.reserve(threads - 1);
  for (std::size_t k = 1; k < threads; ++k) threads_.emplace_back([this, k] { work(k); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(m_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

void ThreadPool::work(std::size_t worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(m_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    drain(worker);
  }
}

void ThreadPool::drain(std::size_t worker) {
  std::unique_lock lock(m_);
  while (next_ < n_) {
    const std::size_t item = next_++;
    lock.unlock();
    std::optional<Error> error;
    std::exception_ptr exception;
    try {
      if (auto r = (*body_)(worker, item); !r) error = std::move(r).error();
    } catch (...) {
      exception = std::current_exception();
    }
    lock.lock();
    if (error || exception) {
      next_ = n_;  // the others stop after their current item
      if (!error_ && !exception_) {
        error_ = std::move(error);
        exception_ = exception;
      }
    }
  }
  if (--busy_ == 0) done_.notify_all();
}

Result<void> ThreadPool::for_each(std::size_t n, const Body& body) {
  if (n == 0) return ok();
  {
    std::lock_guard lock(m_);
    body_ = &body;
    n_ = n;
    next_ = 0;
    busy_ = size();
    error_.reset();
    exception_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  drain(0);
  std::unique_lock lock(m_);
  done_.wait(lock, [&] { return busy_ == 0; });
  body_ = nullptr;
  if (exception_) std::rethrow_exception(std::exchange(exception_, nullptr));
  if (error_) return *std::exchange(error_, std::nullopt);
  return ok();
}

}  // namespace pegnav
