#pragma once
/// Map source that generates a dungeon map per episode (modules/mapgen, docs/mapgen.md): the
/// episode seed picks the map, so the same request always gives the same scenario, and an
/// evaluation over seeds 0..N-1 sees N different maps of the chosen level. `--start` /
/// `--goal` override the generated start and goal. A map path in the request is not used:
/// the map is the generator's.

#include <string>

#include "pegnav/core/map_source.hpp"
#include "pegnav/core/params.hpp"
#include "pegnav/mapgen/generator.hpp"

namespace pegnav::map_sources {

class DungeonGenerator {
 public:
  using concept_tag = map_source_tag;
  static constexpr std::uint64_t capabilities = capability::deterministic;

  struct Params {
    std::string difficulty = "complex";
    /// `tunnel`: a tunnel network (junctions, side galleries, dead ends) with `tunnel_goals`
    /// targets visited in sequence and back to the first, where the robot starts (the
    /// paper's multi-target tunnel task, Table V); `difficulty` is then not used.
    std::string family = "dungeon";
    int tunnel_goals = 3;
    int width = GeneratorParams{}.width;
    int height = GeneratorParams{}.height;
    double resolution = GeneratorParams{}.resolution;
    static auto fields() {
      return std::tuple{
          param("difficulty", &Params::difficulty, "dataset level the map imitates")
              .one_of({"easy", "medium", "complex"}),
          param("family", &Params::family,
                "dungeon: rooms and corridors of the level; tunnel: a tunnel network with "
                "tunnel_goals targets in sequence")
              .one_of({"dungeon", "tunnel"}),
          param("tunnel_goals", &Params::tunnel_goals,
                "targets of a tunnel task: legs 1 -> 2, ..., N -> 1 (the robot starts at 1)")
              .in(2, 16),
          param("width", &Params::width, "map width, cells").in(64, 8192),
          param("height", &Params::height, "map height, cells").in(64, 8192),
          param("resolution", &Params::resolution, "metres per cell").in(0.001, 10.0)};
    }
    /// Catches a map too small for the generator's rooms when the plugin is configured, not
    /// at the first episode.
    Result<void> validate() const {
      if (auto d = parse_difficulty(difficulty); !d) return std::move(d).error();
      return generator_params().validate();
    }
    GeneratorParams generator_params() const {
      GeneratorParams g;
      g.width = width;
      g.height = height;
      g.resolution = resolution;
      return g;
    }
  };

  explicit DungeonGenerator(const Params& p) : p_(p) {}

  Result<Scenario> load(const EpisodeRequest& request) const {
    auto difficulty = parse_difficulty(p_.difficulty);
    if (!difficulty) return std::move(difficulty).error();
    auto s = p_.family == "tunnel"
                 ? generate_tunnel(request.seed, p_.generator_params(), p_.tunnel_goals)
                 : generate_dungeon(*difficulty, request.seed, p_.generator_params());
    if (!s) return std::move(s).error().with_context("dungeon_generator");
    if (request.start) {
      const Point2 start = *request.start;
      if (s->ground_truth.at(start) != Cell::free)
        return make_error(Errc::start_occupied, "dungeon_generator: " + s->map_id + ": start (" +
                                                    std::to_string(start.x) + ", " +
                                                    std::to_string(start.y) +
                                                    ") is inside an obstacle or outside the map");
      s->start = Pose2{start.x, start.y, 0.0};
    }
    if (!request.goals.empty()) {
      for (const Point2 g : request.goals)
        if (s->ground_truth.at(g) != Cell::free)
          return make_error(Errc::invalid_input, "dungeon_generator: " + s->map_id + ": goal (" +
                                                     std::to_string(g.x) + ", " +
                                                     std::to_string(g.y) +
                                                     ") is inside an obstacle or outside the map");
      s->goals = request.goals;
    }
    return s;
  }

 private:
  Params p_;
};

static_assert(MapSource<DungeonGenerator>);

}  // namespace pegnav::map_sources
