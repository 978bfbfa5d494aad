#pragma once
/// A fixed-capacity ring buffer of transitions with uniform sampling, saved with each
/// checkpoint so that `pegnav train --resume` continues with the same experience.

#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "pegnav/core/random.hpp"
#include "pegnav/core/result.hpp"
#include "pegnav/train/sac.hpp"

namespace pegnav::train {

class ReplayBuffer {
 public:
  explicit ReplayBuffer(std::size_t capacity) : capacity_(capacity) { data_.reserve(capacity); }

  void push(Transition t) {
    if (data_.size() < capacity_) {
      data_.push_back(std::move(t));
    } else {
      data_[next_] = std::move(t);
      next_ = (next_ + 1) % capacity_;
    }
  }
  std::size_t size() const noexcept { return data_.size(); }
  std::size_t capacity() const noexcept { return capacity_; }

  /// `n` transitions drawn uniformly with replacement (the buffer must not be empty).
  std::vector<const Transition*> sample(std::size_t n, std::mt19937_64& rng) const {
    std::vector<const Transition*> out(n);
    for (auto& t : out) t = &data_[uniform_index(rng, data_.size())];
    return out;
  }

  /// The transitions, oldest first.
  std::vector<const Transition*> in_order() const;

  /// Writes the transitions (oldest first; a policy graph shared by two transitions is stored
  /// once) to `file`, through a temporary file and a rename, so a crash never leaves half a
  /// buffer behind. Errc::io naming the file on failure.
  Result<void> save(const std::filesystem::path& file) const;

  /// A buffer of `capacity` holding the transitions of a file written by `save` (the newest
  /// `capacity` ones when the file holds more). A truncated or corrupt file, or one whose
  /// graphs do not pass `validate`, is Errc::invalid_input naming the file and the reason.
  static Result<ReplayBuffer> load(const std::filesystem::path& file, std::size_t capacity);

 private:
  std::size_t capacity_;
  std::size_t next_ = 0;
  std::vector<Transition> data_;
};

/// The bytes `ReplayBuffer::save` writes for `transitions` (in this order): also how `pegnav
/// train --mpi` sends a rank's experience to the learner.
std::string encode_transitions(std::span<const Transition* const> transitions);
/// The transitions of such bytes; a truncated or corrupt message, or one whose graphs do not
/// pass `validate`, is Errc::invalid_input with the reason.
Result<std::vector<Transition>> decode_transitions(const std::string& bytes);

}  // namespace pegnav::train
