// pegnav_ros_node: pegnav::Navigator as a ROS 1 node. Everything here converts messages to and
// from the bridge's plain structs (pegnav/ros_bridge/bridge.hpp), which holds the rules; a ROS 2
// port replaces this file only (docs/ros.md). C++17: ROS 1's message headers are not C++20.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "pegnav/ros_bridge/bridge.hpp"

namespace {

using namespace pegnav::ros_bridge;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double yaw_of(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

template <class Q>
double yaw_of(const Q& q) {
  return yaw_of(q.x, q.y, q.z, q.w);
}

/// A list parameter (YAML list in a launch file) or a string of whitespace-separated items (from
/// the command line, `_overrides:="a=1 b=2"`).
std::optional<std::vector<std::string>> string_list(ros::NodeHandle& pnh, const std::string& key) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(key, v)) return std::vector<std::string>{};
  std::vector<std::string> out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) return std::nullopt;
      out.push_back(static_cast<std::string>(v[i]));
    }
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::istringstream in(static_cast<std::string>(v));
    for (std::string s; in >> s;) out.push_back(s);
  } else {
    return std::nullopt;
  }
  return out;
}

/// `~extent`: [min_x, min_y, max_x, max_y] as a list or a string of four numbers.
std::optional<std::vector<double>> number_list(ros::NodeHandle& pnh, const std::string& key) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(key, v)) return std::vector<double>{};
  std::vector<double> out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) out.push_back(static_cast<double>(v[i]));
      else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) out.push_back(static_cast<int>(v[i]));
      else return std::nullopt;
    }
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::istringstream in(static_cast<std::string>(v));
    std::string s;
    while (in >> s) {
      for (char& c : s) c = (c == ',' || c == '[' || c == ']') ? ' ' : c;
      std::istringstream part(s);
      for (double d; part >> d;) out.push_back(d);
    }
    if (!in.eof()) return std::nullopt;
  } else {
    return std::nullopt;
  }
  return out;
}

class Node {
 public:
  Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, std::unique_ptr<Bridge> bridge)
      : nh_(nh), pnh_(pnh), bridge_(std::move(bridge)) {
    pnh_.param<std::string>("map_frame", map_frame_, "map");
    pnh_.param<std::string>("base_frame", base_frame_, "base_link");
    pnh_.param("use_tf", use_tf_, false);
    const auto topic = [&](const char* key, const char* fallback) {
      return pnh_.param<std::string>(key, fallback);
    };
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>(topic("cmd_vel_topic", "/cmd_vel"), 10);
    plan_pub_ = nh_.advertise<nav_msgs::Path>(topic("plan_topic", "/pegnav/plan"), 1, true);
    graph_pub_ =
        nh_.advertise<visualization_msgs::MarkerArray>(topic("graph_topic", "/pegnav/graph"), 1);
    status_pub_ = nh_.advertise<std_msgs::String>(topic("status_topic", "/pegnav/status"), 10, true);
    scan_sub_ = nh_.subscribe(topic("scan_topic", "/scan"), 5, &Node::on_scan, this);
    odom_sub_ = nh_.subscribe(topic("odom_topic", "/odom"), 20, &Node::on_odom, this);
    goal_sub_ = nh_.subscribe(topic("goal_topic", "/move_base_simple/goal"), 2, &Node::on_goal, this);
    if (pnh_.param("use_map", true))
      map_sub_ = nh_.subscribe(topic("map_topic", "/map"), 1, &Node::on_map, this);
    if (use_tf_) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    }
    const double watchdog = pnh_.param("watchdog_rate", 20.0);
    const double graph = pnh_.param("graph_rate", 2.0);
    watchdog_ = nh_.createWallTimer(ros::WallDuration(1.0 / std::max(watchdog, 1.0)),
                                    [this](const ros::WallTimerEvent&) { publish(bridge_->update(now_s())); });
    graph_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / std::max(graph, 0.1)),
                                       [this](const ros::WallTimerEvent&) { publish_graph(); });
    publish_status(bridge_->status(), true);
  }

 private:
  void on_scan(const sensor_msgs::LaserScan::ConstPtr& m) {
    const double now = now_s();
    if (use_tf_) pose_from_tf(now);
    ScanIn s;
    s.stamp = m->header.stamp.toSec();
    s.ranges = m->ranges;
    s.angle_min = m->angle_min;
    s.angle_increment = m->angle_increment;
    s.range_min = m->range_min;
    s.range_max = m->range_max;
    bridge_->on_scan(std::move(s), now);
    publish(bridge_->update(now));
  }

  void on_odom(const nav_msgs::Odometry::ConstPtr& m) {
    twist_ = Velocity{m->twist.twist.linear.x, m->twist.twist.angular.z};
    if (use_tf_) return;  // the pose comes from TF, the odometry gives the velocity only
    OdomIn o;
    o.stamp = m->header.stamp.toSec();
    o.pose = {m->pose.pose.position.x, m->pose.pose.position.y, yaw_of(m->pose.pose.orientation)};
    o.twist = twist_;
    bridge_->on_odom(o, now_s());
  }

  /// With `~use_tf`, the pose is the latest transform map -> base; a transform that does not
  /// advance counts as no new odometry (so a stopped localisation goes stale).
  void pose_from_tf(double now) {
    try {
      const auto t = tf_buffer_->lookupTransform(map_frame_, base_frame_, ros::Time(0));
      if (t.header.stamp.toSec() <= last_tf_stamp_ && t.header.stamp.toSec() != 0.0) return;
      last_tf_stamp_ = t.header.stamp.toSec();
      OdomIn o;
      o.stamp = t.header.stamp.toSec();
      o.pose = {t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)};
      o.twist = twist_;
      bridge_->on_odom(o, now);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(2.0, "pegnav: no transform %s -> %s: %s", map_frame_.c_str(),
                        base_frame_.c_str(), e.what());
    }
  }

  void on_goal(const geometry_msgs::PoseStamped::ConstPtr& m) {
    const double now = now_s();
    GoalIn g;
    g.stamp = m->header.stamp.toSec();
    g.position = {m->pose.position.x, m->pose.position.y};
    const std::string& frame = m->header.frame_id;
    if (!frame.empty() && frame != map_frame_) {
      if (!use_tf_) {
        bridge_->reject_goal("goal in frame '" + frame + "', expected ~map_frame '" + map_frame_ +
                            "' (or set ~use_tf to transform it)");
        publish(bridge_->update(now));
        return;
      }
      try {
        const auto t = tf_buffer_->lookupTransform(map_frame_, frame, ros::Time(0));
        const double yaw = yaw_of(t.transform.rotation), c = std::cos(yaw), s = std::sin(yaw);
        g.position = {t.transform.translation.x + c * g.position.x - s * g.position.y,
                      t.transform.translation.y + s * g.position.x + c * g.position.y};
      } catch (const std::exception& e) {
        bridge_->reject_goal("no transform from '" + frame + "' to '" + map_frame_ + "': " + e.what());
        publish(bridge_->update(now));
        return;
      }
    }
    ROS_INFO("pegnav: goal (%.2f, %.2f)", g.position.x, g.position.y);
    bridge_->on_goal(g, now);
    publish(bridge_->update(now));
    publish_plan();
  }

  void on_map(const nav_msgs::OccupancyGrid::ConstPtr& m) {
    MapIn p;
    p.resolution = m->info.resolution;
    p.origin = {m->info.origin.position.x, m->info.origin.position.y,
                yaw_of(m->info.origin.orientation)};
    p.width = static_cast<int>(m->info.width);
    p.height = static_cast<int>(m->info.height);
    p.data = m->data;
    ROS_INFO("pegnav: map %d x %d cells of %.3f m, origin (%.2f, %.2f)", p.width, p.height,
             p.resolution, p.origin.x, p.origin.y);
    bridge_->on_map(std::move(p));
  }

  void publish(const Output& out) {
    const bool changed = !(out.status == last_status_);
    if (out.stepped || out.status.state == State::stale || changed) {
      geometry_msgs::Twist t;
      t.linear.x = out.cmd.v;
      t.angular.z = out.cmd.omega;
      cmd_pub_.publish(t);
    }
    if (out.decided || (changed && out.status.state != State::driving)) publish_plan();
    publish_status(out.status, changed);
  }

  void publish_status(const Status& s, bool changed) {
    const double now = now_s();
    if (!changed && now - status_sent_ < 1.0) return;  // a heartbeat every second otherwise
    status_sent_ = now;
    last_status_ = s;
    std_msgs::String m;
    m.data = s.text();
    status_pub_.publish(m);
    if (changed) ROS_INFO("pegnav: status %s", m.data.c_str());
  }

  void publish_plan() {
    nav_msgs::Path path;
    path.header.frame_id = map_frame_;
    path.header.stamp = ros::Time::now();
    const auto pts = bridge_->plan();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      geometry_msgs::PoseStamped p;
      p.header = path.header;
      p.pose.position.x = pts[i].x;
      p.pose.position.y = pts[i].y;
      const std::size_t j = i + 1 < pts.size() ? i + 1 : i;
      const double yaw = i + 1 < pts.size() ? std::atan2(pts[j].y - pts[i].y, pts[j].x - pts[i].x)
                                            : 0.0;
      p.pose.orientation.z = std::sin(yaw / 2);
      p.pose.orientation.w = std::cos(yaw / 2);
      path.poses.push_back(p);
    }
    plan_pub_.publish(path);
  }

  void publish_graph() {
    if (graph_pub_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray array;
    const ros::Time stamp = ros::Time::now();
    for (const Marker& m : bridge_->markers()) {
      visualization_msgs::Marker v;
      v.header.frame_id = map_frame_;
      v.header.stamp = stamp;
      v.ns = m.ns;
      v.id = m.id;
      v.type = m.type == Marker::Type::points      ? visualization_msgs::Marker::POINTS
               : m.type == Marker::Type::line_list ? visualization_msgs::Marker::LINE_LIST
                                                   : visualization_msgs::Marker::SPHERE;
      v.action = m.points.empty() ? visualization_msgs::Marker::DELETE
                                  : visualization_msgs::Marker::ADD;
      v.pose.orientation.w = 1.0;
      v.scale.x = v.scale.y = v.scale.z = m.scale;
      v.color.r = m.r, v.color.g = m.g, v.color.b = m.b, v.color.a = m.a;
      if (m.type == Marker::Type::sphere && !m.points.empty()) {
        v.pose.position.x = m.points[0].x;
        v.pose.position.y = m.points[0].y;
      } else {
        for (const Vec2& p : m.points) {
          geometry_msgs::Point q;
          q.x = p.x, q.y = p.y;
          v.points.push_back(q);
        }
      }
      array.markers.push_back(std::move(v));
    }
    graph_pub_.publish(array);
  }

  ros::NodeHandle& nh_;
  ros::NodeHandle& pnh_;
  std::unique_ptr<Bridge> bridge_;
  std::string map_frame_, base_frame_;
  bool use_tf_ = false;
  Velocity twist_{};
  double last_tf_stamp_ = -1.0;
  Status last_status_{State::failed, ""};
  double status_sent_ = 0.0;
  ros::Publisher cmd_pub_, plan_pub_, graph_pub_, status_pub_;
  ros::Subscriber scan_sub_, odom_sub_, goal_sub_, map_sub_;
  ros::WallTimer watchdog_, graph_timer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "pegnav");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines appear as they happen under roslaunch
  ros::NodeHandle nh, pnh("~");

  std::string config;
  if (!pnh.getParam("config", config) || config.empty()) {
    ROS_FATAL("pegnav: ~config: required (a navigator YAML, e.g. examples/configs/utility.yaml)");
    return 2;
  }
  const auto overrides = string_list(pnh, "overrides");
  if (!overrides) {
    ROS_FATAL("pegnav: ~overrides: must be a list of key=value strings or one string of them");
    return 2;
  }
  BridgeParams bp;
  bp.scan_timeout = pnh.param("scan_timeout", bp.scan_timeout);
  bp.odom_timeout = pnh.param("odom_timeout", bp.odom_timeout);
  bp.extent_size = pnh.param("extent_size", bp.extent_size);
  bp.extent_margin = pnh.param("extent_margin", bp.extent_margin);
  bp.resolution = pnh.param("resolution", bp.resolution);
  bp.use_map_prior = pnh.param("use_map_prior", bp.use_map_prior);
  bp.seed = static_cast<std::uint64_t>(std::max(0, pnh.param("seed", 0)));
  const auto extent = number_list(pnh, "extent");
  if (!extent || !(extent->empty() || extent->size() == 4)) {
    ROS_FATAL("pegnav: ~extent: must be four numbers [min_x, min_y, max_x, max_y]");
    return 2;
  }
  if (extent->size() == 4) bp.extent = Extent{(*extent)[0], (*extent)[1], (*extent)[2], (*extent)[3]};

  if (const std::string e = validate(bp); !e.empty()) {
    ROS_FATAL("pegnav: ~%s", e.c_str());
    return 2;
  }
  pegnav::ros_bridge::set_log_handler([](pegnav::ros_bridge::LogLevel level, const std::string& m) {
    using L = pegnav::ros_bridge::LogLevel;
    switch (level) {
      case L::error: ROS_ERROR("pegnav: %s", m.c_str()); break;
      case L::warning: ROS_WARN("pegnav: %s", m.c_str()); break;
      case L::note: ROS_INFO("pegnav: %s", m.c_str()); break;
      case L::debug: ROS_DEBUG("pegnav: %s", m.c_str()); break;
    }
  });
  std::string error;
  auto bridge = Bridge::create(config, *overrides, bp, error);
  if (!bridge) {
    ROS_FATAL("pegnav: %s", error.c_str());
    return 2;
  }
  ROS_INFO("pegnav: navigator from %s (%s fidelity)", config.c_str(), bridge->fidelity().c_str());
  Node node(nh, pnh, std::move(bridge));
  ros::spin();
  return 0;
}
