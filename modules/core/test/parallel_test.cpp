#include <catch2/catch.hpp>

#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pegnav/core/parallel.hpp"

using pegnav::Errc;
using pegnav::Result;
using pegnav::ThreadPool;

TEST_CASE("a thread pool runs every item once, each worker on one thread", "[parallel]") {
  for (std::size_t threads : {1u, 2u, 3u, 8u}) {
    ThreadPool pool(threads);
    REQUIRE(pool.size() == threads);
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> runs(n);
      std::mutex m;
      std::map<std::size_t, std::thread::id> owner;
      bool consistent = true, in_range = true;
      auto r = pool.for_each(n, [&](std::size_t worker, std::size_t item) -> Result<void> {
        ++runs[item];
        std::lock_guard lock(m);
        in_range = in_range && worker < threads;
        auto [it, fresh] = owner.try_emplace(worker, std::this_thread::get_id());
        consistent = consistent && (fresh || it->second == std::this_thread::get_id());
        return pegnav::ok();
      });
      REQUIRE(r.ok());
      CHECK(in_range);
      CHECK(consistent);
      for (std::size_t i = 0; i < n; ++i) CHECK(runs[i] == 1);
    }
  }
}

TEST_CASE("a pool of one runs the items in order on the caller", "[parallel]") {
  ThreadPool pool(1);
  std::vector<std::size_t> order;
  const auto caller = std::this_thread::get_id();
  bool on_caller = true;
  REQUIRE(pool.for_each(5, [&](std::size_t worker, std::size_t item) -> Result<void> {
    order.push_back(item);
    on_caller = on_caller && worker == 0 && std::this_thread::get_id() == caller;
    return pegnav::ok();
  }).ok());
  CHECK(order == std::vector<std::size_t>{0, 1, 2, 3, 4});
  CHECK(on_caller);
  CHECK(ThreadPool(0).size() >= 1);  // one per core
}

TEST_CASE("the first error stops the hand-out and is returned", "[parallel]") {
  ThreadPool one(1);
  std::vector<std::size_t> ran;
  auto r = one.for_each(10, [&](std::size_t, std::size_t item) -> Result<void> {
    ran.push_back(item);
    if (item == 3) return pegnav::make_error(Errc::failed, "item 3");
    return pegnav::ok();
  });
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message == "item 3");
  CHECK(ran == std::vector<std::size_t>{0, 1, 2, 3});

  ThreadPool pool(3);
  std::atomic<int> started{0};
  r = pool.for_each(1000, [&](std::size_t, std::size_t item) -> Result<void> {
    ++started;
    if (item == 10) return pegnav::make_error(Errc::io, "item 10");
    return pegnav::ok();
  });
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == Errc::io);
  CHECK(started < 1000);
  // The pool is usable again, with no error left over.
  std::atomic<int> count{0};
  REQUIRE(pool.for_each(50, [&](std::size_t, std::size_t) -> Result<void> {
    ++count;
    return pegnav::ok();
  }).ok());
  CHECK(count == 50);
}

TEST_CASE("an exception in a body is rethrown on the caller", "[parallel]") {
  ThreadPool pool(2);
  auto body = [](std::size_t, std::size_t item) -> Result<void> {
    if (item == 5) throw std::runtime_error("boom at 5");
    return pegnav::ok();
  };
  CHECK_THROWS_WITH(pool.for_each(20, body), "boom at 5");
  std::atomic<int> count{0};
  for (int round = 0; round < 200; ++round)
    REQUIRE(pool.for_each(3, [&](std::size_t, std::size_t) -> Result<void> {
      ++count;
      return pegnav::ok();
    }).ok());
  CHECK(count == 600);
}
