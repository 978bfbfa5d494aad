#pragma once
/// Seeded random numbers that repeat on every standard library. The engine is
/// std::mt19937_64, whose output sequence the standard fixes; the mappings from its 64-bit
/// draws to seeds, reals and integers are ours, because std::uniform_*_distribution,
/// std::normal_distribution and std::discrete_distribution are implementation-defined and
/// would make maps, roadmaps and episodes depend on the toolchain.

#include <cstdint>
#include <limits>
#include <random>
#include <span>

namespace pegnav {

/// The splitmix64 finaliser (Steele, Lea & Flood 2014): a bijection of 64-bit words that
/// spreads nearby inputs (seeds S, S + 1, ...) over all bits.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// The seed of stream `stream` of a run seeded `seed`:
///   mix64(seed + 0x9e3779b97f4a7c15 * (stream + 1)),
/// i.e. output number stream + 1 of a splitmix64 generator started at `seed`, so different
/// streams of one run, and the same stream of consecutive runs, get unrelated seeds.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream = 0) {
  return mix64(seed + 0x9e3779b97f4a7c15ull * (stream + 1));
}

/// A generator of uniform 64-bit words (std::mt19937_64), which the helpers below map.
template <class G>
concept Engine64 = std::uniform_random_bit_generator<G> &&(G::min() == 0) &&
                   (G::max() == std::numeric_limits<std::uint64_t>::max());

/// Uniform double in [0, 1): the top 53 bits of one draw times 2^-53, (rng() >> 11) * 2^-53.
template <Engine64 G>
double uniform01(G& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform double in [lo, hi): lo + (hi - lo) * uniform01(rng).
template <Engine64 G>
double uniform_real(G& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

/// Uniform integer in [0, n) by rejection, without modulo bias: draws v until
/// v < L = 2^64 - 1 - ((2^64 - 1) mod n), a multiple of n, and returns v mod n (one draw but
/// with probability < n / 2^64). 0 when n == 0.
template <Engine64 G>
std::uint64_t uniform_index(G& rng, std::uint64_t n) {
  if (n == 0) return 0;
  constexpr std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;
  std::uint64_t v = rng();
  while (v >= limit) v = rng();
  return v % n;
}

/// Uniform integer in [lo, hi] (lo when hi <= lo): lo + uniform_index(rng, hi - lo + 1).
template <Engine64 G>
int uniform_int(G& rng, int lo, int hi) {
  if (hi <= lo) return lo;
  const auto n = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return lo + static_cast<int>(uniform_index(rng, n));
}

/// true with probability p: uniform01(rng) < p.
template <Engine64 G>
bool bernoulli(G& rng, double p) {
  return uniform01(rng) < p;
}

/// Index i with probability w[i] / sum(w) (weights >= 0): the first i whose running sum
/// exceeds uniform01(rng) * sum(w); the last positive weight when rounding leaves none.
/// 0 when no weight is positive.
template <Engine64 G>
std::size_t weighted_index(G& rng, std::span<const double> w) {
  double total = 0.0;
  for (const double x : w) total += x > 0.0 ? x : 0.0;
  if (!(total > 0.0)) return 0;
  const double u = uniform01(rng) * total;
  double sum = 0.0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!(w[i] > 0.0)) continue;
    sum += w[i];
    last = i;
    if (u < sum) return i;
  }
  return last;
}

}  // namespace pegnav
