#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "pegnav/nav/files.hpp"
#include "pegnav/nav/episode.hpp"

namespace pegnav {

Result<void> write_episode_json(const EpisodeResult& r, const std::filesystem::path& file) {
  nlohmann::ordered_json j;
  j["map"] = r.map;
  j["seed"] = r.seed;
  j["policy"] = r.policy;
  j["resolution_m"] = r.resolution_m;
  j["start"] = {{"x", r.start.x}, {"y", r.start.y}, {"theta", r.start.theta}};
  j["goals"] = nlohmann::ordered_json::array();
  for (const auto& g : r.goals) j["goals"].push_back({{"x", g.x}, {"y", g.y}});
  j["status"] = std::string(to_string(r.status));
  j["reason"] = r.reason;
  j["success"] = r.success;
  j["steps"] = r.steps;
  j["decisions"] = r.decisions;
  j["path_length_m"] = r.path_length_m;
  j["shortest_length_m"] = r.shortest_length_m;
  j["spl"] = r.spl;
  j["avg_map_nodes"] = r.avg_map_nodes;
  j["explored_area_m2"] = r.explored_area_m2;
  j["wall_ms"] = r.wall_ms;
  j["decision_ms_mean"] = r.decision_ms_mean;
  j["collisions"] = r.collisions;
  j["crowd_contacts"] = r.crowd_contacts;
  j["legs"] = nlohmann::ordered_json::array();
  for (const auto& l : r.legs)
    j["legs"].push_back({{"goal", {{"x", l.goal.x}, {"y", l.goal.y}}},
                         {"reached", l.reached},
                         {"path_length_m", l.path_length_m},
                         {"shortest_length_m", l.shortest_length_m},
                         {"time_s", l.time_s},
                         {"steps", l.steps},
                         {"explored_area_m2", l.explored_area_m2}});
  return files::write_atomically(file, j.dump(2) + "\n");
}

std::string trajectory_csv(const EpisodeResult& r) {
  std::string text = "t,x,y,theta\n";
  for (const auto& s : r.trajectory)
    text += fmt::format("{:.3f},{:.4f},{:.4f},{:.5f}\n", s.t, s.pose.x, s.pose.y, s.pose.theta);
  return text;
}

Result<void> write_trajectory_csv(const EpisodeResult& r, const std::filesystem::path& file) {
  return files::write_atomically(file, trajectory_csv(r));
}

}  // namespace pegnav
