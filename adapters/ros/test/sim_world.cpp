#include "sim_world.hpp"

#include <cmath>
#include <random>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

namespace pegnav::ros_test {

struct SimWorld::Impl {
  Scenario scenario;
  Task task;
  Lidar lidar;
  std::mt19937_64 rng{1};
  Scan out;
};

std::unique_ptr<SimWorld> SimWorld::create(const std::string& difficulty, std::uint64_t seed,
                                           int width, int height, double lidar_range,
                                           double lidar_resolution_deg, std::string& error) {
  auto level = parse_difficulty(difficulty);
  if (!level) return error = "difficulty: " + level.error().message, nullptr;
  GeneratorParams gp;
  gp.width = width;
  gp.height = height;
  gp.tile = 8;  // rooms of 8 to 13 m: a small map still has several (16-cell tiles need 192 cells)
  auto s = generate_dungeon(*level, seed, gp);
  if (!s) return error = s.error().message, nullptr;
  auto lidar = Lidar::create(LidarParams{lidar_range, lidar_resolution_deg, 0.0});
  if (!lidar) return error = lidar.error().message, nullptr;
  const OccupancyGrid& g = s->ground_truth;
  Task t{{g.origin().x, g.origin().y, g.origin().x + g.extent_x(), g.origin().y + g.extent_y()},
         {s->start.x, s->start.y, s->start.theta},
         {s->goals.front().x, s->goals.front().y}};
  return std::unique_ptr<SimWorld>(
      new SimWorld(std::make_unique<Impl>(Impl{std::move(*s), t, std::move(*lidar), {}, {}})));
}

SimWorld::SimWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimWorld::~SimWorld() = default;

const Task& SimWorld::task() const { return impl_->task; }

bool SimWorld::move(Pose& pose, Velocity u, double dt) const {
  RobotParams rp;
  rp.dt = dt;
  const Pose2 from{pose.x, pose.y, pose.theta};
  const Pose2 to = integrate_motion(rp, from, Twist{u.v, u.omega});
  if (sweep_collides(impl_->scenario.ground_truth, from.position(), to.position(), rp.radius))
    return false;
  pose = {to.x, to.y, to.theta};
  return true;
}

void SimWorld::scan(const Pose& pose, std::vector<float>& ranges, double& angle_min,
                    double& angle_increment) {
  Scan& s = impl_->out;
  impl_->lidar.scan_into(impl_->scenario.ground_truth, Pose2{pose.x, pose.y, pose.theta}, {},
                         impl_->rng, s);
  laser_ranges(s, ranges);
  angle_min = s.angles.front();
  angle_increment = 2 * M_PI / static_cast<double>(s.angles.size());
}

void SimWorld::occupancy(std::vector<std::int8_t>& data, int& width, int& height,
                         double& resolution, Vec2& origin) const {
  const OccupancyGrid& g = impl_->scenario.ground_truth;
  width = g.width(), height = g.height(), resolution = g.resolution();
  origin = {g.origin().x, g.origin().y};
  data.clear();
  for (Cell c : g.cells())
    data.push_back(c == Cell::occupied ? 100 : c == Cell::free ? 0 : static_cast<std::int8_t>(-1));
}

double SimWorld::distance_to_goal(const Pose& p) const {
  return std::hypot(p.x - impl_->task.goal.x, p.y - impl_->task.goal.y);
}

}  // namespace pegnav::ros_test
