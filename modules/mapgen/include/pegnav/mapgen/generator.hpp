#pragma once
/// Seeded procedural dungeon maps in the style of the paper's dataset (Chen et al.'s
/// "dungeon" maps, docs/mapgen.md): rectangular rooms and 2-tile-wide corridors on a 16-pixel
/// tile lattice, with loops and blind corridors, a start block and a goal placed by the 60 %
/// geodesic rule.
///
/// Determinism: one std::mt19937_64 per map with the mappings of pegnav/core/random.hpp, so the
/// same (difficulty, seed, params) gives the same bytes with every standard library.

#include <cstdint>
#include <string_view>

#include "pegnav/core/result.hpp"
#include "pegnav/core/scenario.hpp"

namespace pegnav {

enum class Difficulty { easy, medium, complex };

constexpr std::string_view to_string(Difficulty d) {
  switch (d) {
    case Difficulty::easy:
      return "easy";
    case Difficulty::medium:
      return "medium";
    case Difficulty::complex:
      return "complex";
  }
  return "?";
}

/// "easy" | "medium" | "complex"; anything else is `Errc::invalid_input` naming the value.
Result<Difficulty> parse_difficulty(std::string_view text);

/// The knobs of one difficulty level; sizes in tiles. The level presets in GeneratorParams
/// were fitted to the dataset's statistics (docs/mapgen.md).
///
/// Growth: a first room at random, then rooms are added until the free fraction reaches its
/// target. Each new room is either scattered (anywhere clear of free space, joined to the
/// previous room by an L-shaped corridor) or attached (hung on an existing room by a straight
/// corridor, or merged into it). Then loops are closed and dead-end rooms linked.
struct LevelParams {
  /// Rooms are added until the free fraction reaches a target drawn uniformly from
  /// [free_target - free_spread, free_target + free_spread]; loops and links added afterwards
  /// raise it a little further. The free fraction is the statistic that separates the
  /// dataset's levels most clearly, so the generator aims at it directly.
  double free_target = 0.16;
  double free_spread = 0.025;
  int room_min = 4;  ///< room side, tiles
  int room_max = 7;

  /// Probability that a new room is scattered rather than attached. Scattered rooms' corridors
  /// cross the map and each other, making long rings and rooms that neighbour each other
  /// through a wall but connect only by a detour: the long tail of the dataset's
  /// geodesic / Euclidean ratio in its medium and complex maps.
  double scatter_probability = 0.0;
  /// Probability that the last room gets a corridor back to the first one; with scattered
  /// rooms this closes one large ring through the whole dungeon.
  double ring_probability = 0.0;

  /// Attached rooms: length of the straight corridor to the room they hang on. The dataset's
  /// easy dungeons are compact clusters with short, straight links.
  int link_min = 3;
  int link_max = 6;
  /// Probability that an attached room overlaps its room instead (by 0 to room_min / 2 tiles),
  /// merging both into one irregular hall, as the dataset's blobs of rectangles.
  double merge_probability = 0.4;
  /// Probability that an attached room hangs on the newest room (growing a chain) rather than
  /// on a random one (a bushy tree): chains have few dead ends and nearly straight start-goal
  /// paths, like the dataset's easy maps.
  double chain_probability = 0.3;
  /// When chaining, probability of leaving through the same side as the newest room's own
  /// corridor, so that chains run across the map instead of coiling.
  double straight_probability = 0.5;

  /// Probability that a new room also gets an L-shaped corridor to one of the `loop_choices`
  /// nearest rooms it is not linked with yet (a loop).
  double loop_probability = 0.0;
  int loop_choices = 1;
  /// Probability that a room with a single opening, once all rooms are placed, gets a corridor
  /// to the nearest room it is not linked with: turns dead-end rooms into loops (about half of
  /// the dataset's medium and complex maps have no dead end at all).
  double leaf_link_probability = 0.0;

  /// Probability that a new room gets a blind corridor (a dead end that is not a room); the
  /// fitted presets do not need any, the knob stays for other map families.
  double stub_probability = 0.0;
  int stub_min = 3;  ///< blind corridor length, tiles
  int stub_max = 8;
};

struct GeneratorParams {
  int width = 640;          ///< cells (image pixels)
  int height = 480;         ///< cells
  double resolution = 0.2;  ///< metres per cell
  int tile = 16;   ///< cells per layout tile: the dataset's walls and rooms lie on a 16-px lattice
  int margin = 2;  ///< tiles of solid rock along the border (as in the dataset)
  int corridor = 2;            ///< corridor width, tiles (32 px in the dataset)
  int room_gap = 2;            ///< minimum rock between a new room and existing free space, tiles
  int block = 16;              ///< side of the start / target blocks, cells (kept free)
  double goal_fraction = 0.6;  ///< goal at >= this share of the largest geodesic distance
  /// Level presets, fitted by a seeded hill-climb on 100 maps per level against the dataset
  /// means and checked on 100 other seeds (docs/mapgen.md).
  LevelParams easy{.free_target = 0.143,
                   .room_min = 5,
                   .room_max = 8,
                   .scatter_probability = 0.027,
                   .link_min = 3,
                   .link_max = 10,
                   .merge_probability = 0.675,
                   .chain_probability = 0.489,
                   .straight_probability = 0.475,
                   .loop_probability = 0.195,
                   .leaf_link_probability = 0.31};
  LevelParams medium{.free_target = 0.16,
                     .scatter_probability = 1.0,
                     .ring_probability = 1.0,
                     .leaf_link_probability = 0.7};
  LevelParams complex{.free_target = 0.21,
                      .scatter_probability = 1.0,
                      .ring_probability = 1.0,
                      .leaf_link_probability = 0.6};

  const LevelParams& level(Difficulty d) const noexcept {
    return d == Difficulty::easy ? easy : d == Difficulty::medium ? medium : complex;
  }
  /// Checks ranges and that the map holds at least a few rooms; messages name the field.
  Result<void> validate() const;
};

/// A dungeon map: ground truth, start (free, with its block free) and one goal chosen by
/// world's `sample_goal` with `goal_fraction`, its block free too. `map_id` is
/// `generated:<difficulty>:<seed>`.
Result<Scenario> generate_dungeon(Difficulty difficulty, std::uint64_t seed,
                                  const GeneratorParams& params = {});

/// A tunnel network for the multi-target task (the paper's Table V): corridors `corridor`
/// tiles wide on a lattice of nodes 2 * corridor tiles apart, joined by a random spanning tree
/// (randomised depth-first search), of which only the main tunnel (the tree paths between the
/// targets) and side galleries off it (branches kept 1-5 nodes deep, dead ends) are carved: a
/// robot can take a wrong turn at every junction. `goal_count` targets (2-16), each 7-23
/// lattice edges (about 90-300 m at the default sizes) along the tunnel from the previous one
/// when the lattice allows; the robot starts at target 1 and the goals are targets 2, ..., N
/// and then 1 again (legs 1 -> 2, ..., N -> 1). `map_id` is `generated:tunnel:<seed>`.
Result<Scenario> generate_tunnel(std::uint64_t seed, const GeneratorParams& params = {},
                                 int goal_count = 3);

}  // namespace pegnav
