// pegnav_ros_sim_robot: a small simulated robot for the ROS node's test. It generates a dungeon
// map (pegnav's generator), casts the simulator's LiDAR on it, integrates /cmd_vel with the
// differential-drive model (a move that would hit a wall is counted and not carried out), and
// publishes /scan, /odom and the TF map -> base_link. It sends the map's goal on
// /move_base_simple/goal and exits when /pegnav/status says the navigation ended:
//   0  reached, within the goal tolerance, without a collision, and (`~check_outputs`) at least
//      one plan on /pegnav/plan and one roadmap on /pegnav/graph received;  1  anything else.
// Each tick advances `~dt` simulated seconds and ticks run at `~rate` per wall second, so the
// robot may run faster than real time. `~state_file` keeps the robot's state, so that a
// restarted robot (`~resume`) goes on where the killed one stopped.
// `~publish_map` also publishes the ground truth on /map (latched), as prior knowledge.
// Other modes: `~print_task` prints the map's extent, start and goal and exits; `~probe` (s)
// listens to /cmd_vel and /pegnav/status for that long and exits 0 when every command was zero
// and the status was `stale`. C++17 (ROS 1's message headers are not C++20); the simulator is
// behind sim_world.hpp.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "sim_world.hpp"

namespace {

using namespace pegnav::ros_test;

double wall() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct State {
  Pose pose{};
  double t = 0.0;
  int collisions = 0;
  double travelled = 0.0;
};

bool load(const std::string& file, State& s) {
  std::ifstream in(file);
  return static_cast<bool>(in >> s.pose.x >> s.pose.y >> s.pose.theta >> s.t >> s.collisions >>
                           s.travelled);
}

void save(const std::string& file, const State& s) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(17);
    out << s.pose.x << ' ' << s.pose.y << ' ' << s.pose.theta << ' ' << s.t << ' '
        << s.collisions << ' ' << s.travelled << '\n';
  }
  std::rename(tmp.c_str(), file.c_str());
}

void set_yaw(geometry_msgs::Quaternion& q, double yaw) {
  q.x = q.y = 0.0;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
}

int probe(ros::NodeHandle& nh, double seconds) {
  int count = 0;
  double max_v = 0.0, max_w = 0.0;
  std::string status;
  auto cmd = nh.subscribe<geometry_msgs::Twist>("/cmd_vel", 50, [&](const geometry_msgs::Twist::ConstPtr& m) {
    ++count;
    max_v = std::max(max_v, std::abs(m->linear.x));
    max_w = std::max(max_w, std::abs(m->angular.z));
  });
  auto st = nh.subscribe<std_msgs::String>("/pegnav/status", 10,
                                           [&](const std_msgs::String::ConstPtr& m) { status = m->data; });
  const double end = wall() + seconds;
  ros::WallRate rate(100);
  while (ros::ok() && wall() < end) {
    ros::spinOnce();
    rate.sleep();
  }
  std::printf("probe: %d cmd_vel messages, max |v| %g, max |w| %g, status '%s'\n", count, max_v,
              max_w, status.c_str());
  return count > 0 && max_v == 0.0 && max_w == 0.0 && status.rfind("stale", 0) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_robot");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines appear as they happen under roslaunch
  ros::NodeHandle nh, pnh("~");
  if (const double p = pnh.param("probe", 0.0); p > 0.0) return probe(nh, p);

  std::string error;
  auto world = SimWorld::create(pnh.param<std::string>("difficulty", "easy"),
                                static_cast<std::uint64_t>(pnh.param("seed", 1)),
                                pnh.param("width", 160), pnh.param("height", 128),
                                pnh.param("lidar_range", 16.0),
                                pnh.param("lidar_resolution_deg", 1.0), error);
  if (!world) return std::fprintf(stderr, "sim: %s\n", error.c_str()), 2;
  const Task& task = world->task();
  const Vec2 goal = task.goal;
  if (pnh.param("print_task", false)) {
    std::printf("extent %g %g %g %g start %g %g goal %g %g\n", task.extent.min_x,
                task.extent.min_y, task.extent.max_x, task.extent.max_y, task.start.x,
                task.start.y, goal.x, goal.y);
    return 0;
  }

  const std::string state_file = pnh.param<std::string>("state_file", "");
  State s;
  s.pose = task.start;
  if (pnh.param("resume", false) && !(state_file.size() && load(state_file, s)))
    return std::fprintf(stderr, "sim: ~resume: cannot read ~state_file '%s'\n", state_file.c_str()), 2;
  const double dt = pnh.param("dt", 0.1), hz = pnh.param("rate", 50.0);
  const double tolerance = pnh.param("goal_tolerance", 1.0);
  const double timeout = pnh.param("timeout", 60.0);
  const double lidar_range = pnh.param("lidar_range", 16.0);

  auto scan_pub = nh.advertise<sensor_msgs::LaserScan>("/scan", 5);
  auto odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 5);
  ros::Publisher goal_pub;
  tf2_ros::TransformBroadcaster tf;
  Velocity cmd{};
  double cmd_received = -1e9;
  auto cmd_sub = nh.subscribe<geometry_msgs::Twist>("/cmd_vel", 5, [&](const geometry_msgs::Twist::ConstPtr& m) {
    cmd = {m->linear.x, m->angular.z};
    cmd_received = wall();
  });
  // The node's other outputs: plans with a path, marker arrays with a roadmap.
  int plans = 0, graphs = 0;
  auto plan_sub = nh.subscribe<nav_msgs::Path>("/pegnav/plan", 5, [&](const nav_msgs::Path::ConstPtr& m) {
    plans += m->poses.size() >= 2 && m->header.frame_id == "map";
  });
  auto graph_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/pegnav/graph", 2, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        for (const auto& k : m->markers)
          if (k.ns == "roadmap" && k.type == visualization_msgs::Marker::LINE_LIST &&
              !k.points.empty()) {
            ++graphs;
            break;
          }
      });
  const bool check_outputs = pnh.param("check_outputs", true);
  int exit_code = -1;
  auto status_sub = nh.subscribe<std_msgs::String>("/pegnav/status", 10, [&](const std_msgs::String::ConstPtr& m) {
    const bool reached = m->data.rfind("reached", 0) == 0, failed = m->data.rfind("failed", 0) == 0;
    if (!reached && !failed) return;
    const double d = world->distance_to_goal(s.pose);
    std::printf("sim: '%s' at t = %.1f s (simulated), %.1f m driven, %.2f m from the goal, %d "
                "collisions; received %d plans and %d roadmap marker arrays\n",
                m->data.c_str(), s.t, s.travelled, d, s.collisions, plans, graphs);
    const bool outputs = !check_outputs || (plans > 0 && graphs > 0);
    exit_code = reached && d <= tolerance + 0.05 && s.collisions == 0 && outputs ? 0 : 1;
  });
  ros::Publisher map_pub;
  if (pnh.param("publish_map", false)) {  // the ground truth as the node's prior knowledge
    map_pub = nh.advertise<nav_msgs::OccupancyGrid>("/map", 1, true);
    nav_msgs::OccupancyGrid m;
    m.header.frame_id = "map";
    m.header.stamp = ros::Time::now();
    int w = 0, h = 0;
    double res = 0.0;
    Vec2 origin;
    world->occupancy(m.data, w, h, res, origin);
    m.info.width = static_cast<unsigned>(w);
    m.info.height = static_cast<unsigned>(h);
    m.info.resolution = static_cast<float>(res);
    m.info.origin.position.x = origin.x;
    m.info.origin.position.y = origin.y;
    m.info.origin.orientation.w = 1.0;
    map_pub.publish(m);
    // The map before the goal, so that the node takes its extent from it.
    ros::WallDuration(0.5).sleep();
  }
  if (pnh.param("send_goal", true)) {
    goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
    geometry_msgs::PoseStamped g;
    g.header.frame_id = "map";
    g.header.stamp = ros::Time::now();
    g.pose.position.x = goal.x;
    g.pose.position.y = goal.y;
    g.pose.orientation.w = 1.0;
    goal_pub.publish(g);
    std::printf("sim: goal (%.2f, %.2f) from start (%.2f, %.2f)\n", goal.x, goal.y, s.pose.x, s.pose.y);
  } else {
    std::printf("sim: resuming at (%.2f, %.2f), t = %.1f s\n", s.pose.x, s.pose.y, s.t);
  }
  std::fflush(stdout);

  std::vector<float> ranges;
  double angle_min = 0.0, angle_increment = 0.0;
  const double start = wall();
  ros::WallRate rate(hz);
  while (ros::ok() && exit_code < 0) {
    if (wall() - start > timeout) {
      std::printf("sim: timeout after %.0f s at (%.2f, %.2f), %d collisions\n", timeout, s.pose.x,
                  s.pose.y, s.collisions);
      return 3;
    }
    ros::spinOnce();
    if (exit_code >= 0) break;
    // A robot's own watchdog: no command for half a second stops it.
    const Velocity u = wall() - cmd_received > 0.5 ? Velocity{} : cmd;
    const Pose before = s.pose;
    if (world->move(s.pose, u, dt)) s.travelled += std::hypot(s.pose.x - before.x, s.pose.y - before.y);
    else ++s.collisions;
    s.t += dt;
    if (!state_file.empty()) save(state_file, s);

    const ros::Time now = ros::Time::now();
    nav_msgs::Odometry o;
    o.header.stamp = now;
    o.header.frame_id = "map";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = s.pose.x;
    o.pose.pose.position.y = s.pose.y;
    set_yaw(o.pose.pose.orientation, s.pose.theta);
    o.twist.twist.linear.x = u.v;
    o.twist.twist.angular.z = u.omega;
    odom_pub.publish(o);
    geometry_msgs::TransformStamped t;
    t.header = o.header;
    t.child_frame_id = "base_link";
    t.transform.translation.x = s.pose.x;
    t.transform.translation.y = s.pose.y;
    set_yaw(t.transform.rotation, s.pose.theta);
    tf.sendTransform(t);

    world->scan(s.pose, ranges, angle_min, angle_increment);
    sensor_msgs::LaserScan l;
    l.header.stamp = now;
    l.header.frame_id = "base_link";
    l.angle_min = static_cast<float>(angle_min);
    l.angle_increment = static_cast<float>(angle_increment);
    l.angle_max = static_cast<float>(angle_min + angle_increment * (ranges.size() - 1.0));
    l.range_min = 0.0f;
    l.range_max = static_cast<float>(lidar_range);
    l.ranges = ranges;
    scan_pub.publish(l);
    rate.sleep();
  }
  return exit_code < 0 ? 1 : exit_code;
}
