#pragma once
/// The few MPI calls pegnav's distributed runs need (`pegnav eval --mpi`, `pegnav train
/// --mpi`), over Open MPI's C API, with byte strings as messages. This header does not include
/// mpi.h. Only one thread of a process calls these at a time (MPI_THREAD_SERIALIZED).

#include <cstdint>
#include <optional>
#include <string>

#include "pegnav/core/result.hpp"

namespace pegnav::mpi {

/// True when an MPI launcher started this process (Open MPI's mpirun, or a PMI/PMIx launcher
/// such as srun), from the environment it sets.
bool launched();

/// MPI initialised (MPI_THREAD_SERIALIZED) for the lifetime of the object; finalised after.
class Session {
 public:
  /// Errc::internal when MPI cannot be initialised or lacks MPI_THREAD_SERIALIZED (every rank
  /// sees the same level, so all of them stop).
  static Result<Session> start();
  Session(Session&& other) noexcept : rank_(other.rank_), ranks_(other.ranks_), live_(other.live_) {
    other.live_ = false;
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  Session& operator=(Session&&) = delete;
  ~Session();

  int rank() const noexcept { return rank_; }
  int ranks() const noexcept { return ranks_; }

 private:
  Session(int rank, int ranks) : rank_(rank), ranks_(ranks), live_(true) {}
  int rank_ = 0, ranks_ = 1;
  bool live_ = false;
};

/// Rank 0's `bytes` on every rank (the others' are replaced).
void broadcast(std::string& bytes);

/// Sends `bytes` to rank `to` with `tag` (blocking until MPI may reuse the buffer).
void send(int to, int tag, const std::string& bytes);

struct Message {
  int source = 0, tag = 0;
  std::string bytes;
};
/// The next message from `from` (any rank: -1) with `tag` (any: -1), waiting for it.
Message receive(int from = -1, int tag = -1);
/// The next message if one has arrived, else none.
std::optional<Message> try_receive(int from = -1, int tag = -1);

/// Ends every rank of the job with `code` (after the caller said why).
[[noreturn]] void abort_job(int code);

/// Appends and reads the fields of a message: little-endian as the machine stores them (the
/// ranks of one job run the same build), strings length-prefixed. A Reader never reads past
/// its bytes: a short message reads as `false`.
class Writer {
 public:
  template <class T>
  Writer& put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
    return *this;
  }
  Writer& put_string(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes += s;
    return *this;
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& v) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    bytes_.copy(reinterpret_cast<char*>(&v), sizeof(T), pos_);
    pos_ += sizeof(T);
    return true;
  }
  bool get_string(std::string& s) {
    std::uint64_t n = 0;
    if (!get(n) || n > bytes_.size() - pos_) return false;
    s = bytes_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  bool at_end() const noexcept { return pos_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace pegnav::mpi
