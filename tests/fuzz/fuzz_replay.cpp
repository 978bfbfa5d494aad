// The trainer's replay buffer file (train/replay.hpp: ReplayBuffer::load, replay.bin of a
// training run): any bytes. A buffer that loads must save and load again to the same size.
#include <cstdint>

#include "fuzz_util.hpp"
#include "pegnav/train/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  const auto file = fuzz::scratch() / "replay.bin";
  fuzz::write_file(file, {reinterpret_cast<const char*>(data), size});
  constexpr std::size_t capacity = 64;
  auto buffer = train::ReplayBuffer::load(file, capacity);
  if (!buffer) {
    fuzz::check_names(buffer.error().message, file);
    return 0;
  }
  fuzz::check(buffer->size() <= capacity, "a loaded buffer keeps its capacity");
  for (const train::Transition* t : buffer->in_order())
    fuzz::check(t->state && t->action < t->state->action_count() && (t->done || t->next),
                "a loaded transition is usable");
  const auto copy = fuzz::scratch() / "replay-copy.bin";
  fuzz::check(bool(buffer->save(copy)), "a loaded buffer saves");
  auto again = train::ReplayBuffer::load(copy, capacity);
  fuzz::check(again && again->size() == buffer->size(), "a saved buffer loads the same");
  return 0;
}
