// The C API's cost per step against calling pegnav::Navigator::step directly: two navigators of
// the same config drive the same episodes in lockstep (generated complex maps, 720-beam scans,
// kinematic fidelity), one through `pegnav_navigator_step`, one through the C++ class. Each
// iteration times one step of each (the order alternates, the scan is cast outside the timing)
// and checks that both returned the same command. Counters: mean microseconds per step of each
// and the C API's overhead in percent. Results: benchmarks/RESULTS.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/nav/simulated_scan.hpp"
#include "pegnav/pegnav.h"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"

using namespace pegnav;

namespace {

using Clock = std::chrono::steady_clock;

std::filesystem::path write_config(const std::string& policy) {
  const auto file = std::filesystem::temp_directory_path() / ("pegnav_c_api_bench_" + policy + ".yaml");
  std::ofstream(file) << "navigator:\n  fidelity: kinematic\n"
                         "  graph_extractor: {plugin: path_extended}\n"
                         "  frontier_policy: {plugin: " << policy << "}\n"
                         "  motion_controller: {plugin: carrot_dwa, replan_steps: 10}\n";
  return file;
}

void BM_c_api_step_overhead(benchmark::State& st, const std::string& policy) {
  const auto config = write_config(policy);
  Registry registry;
  registry.scan(Registry::default_search_path());
  auto direct = Navigator::create(config, {}, registry);
  pegnav_navigator* c = nullptr;
  if (!direct || pegnav_navigator_create(config.c_str(), nullptr, 0, &c) != PEGNAV_OK) {
    st.SkipWithError(direct ? pegnav_last_error() : direct.error().message.c_str());
    return;
  }
  const NavigatorParams& n = direct->params();
  const RobotParams robot{n.robot_radius, n.max_speed, n.max_turn_rate, n.control_period};
  Lidar lidar(LidarParams{n.lidar_range, n.lidar_resolution_deg, 0.0});
  std::mt19937_64 rng{1};
  Scan scan;
  std::vector<float> ranges;
  std::uint64_t map_seed = 0;
  Scenario s;
  Pose2 pose{};
  double t = 0.0;
  bool bumped = false;
  auto start = [&] {  // the next map, both navigators reset alike
    s = generate_dungeon(Difficulty::complex, ++map_seed).value();
    pose = s.start;
    t = 0.0;
    bumped = false;
    const GridExtent e = extent_of(s.ground_truth);
    const pegnav_pose cs{pose.x, pose.y, pose.theta};
    const pegnav_point cg{s.goals[0].x, s.goals[0].y};
    const pegnav_extent ce{e.min_x, e.min_y, e.max_x, e.max_y, e.resolution};
    return direct->reset(pose, s.goals, e, 0) &&
           pegnav_navigator_reset(c, &cs, &cg, 1, &ce) == PEGNAV_OK;
  };
  if (!start()) {
    st.SkipWithError("reset failed");
    pegnav_navigator_destroy(c);
    return;
  }
  double cpp_ns = 0.0, c_ns = 0.0;
  std::uint64_t episodes = 0, i = 0;
  for (auto _ : st) {
    lidar.scan_into(s.ground_truth, pose, {}, rng, scan);
    Observation obs;
    obs.pose = pose;
    obs.stamp = t;
    obs.scan = simulated_laser_scan(scan, n.lidar_range, ranges);
    obs.bumped = bumped;
    const pegnav_step_input input{bumped ? 1 : 0, 0, 0.0, 0.0};
    const pegnav_pose cp{pose.x, pose.y, pose.theta};
    const pegnav_scan cs{ranges.data(), ranges.size(), obs.scan.angle_min,
                         obs.scan.angle_increment, 0.0, n.lidar_range};
    pegnav_command cc{};
    pegnav_status status = PEGNAV_OK;
    Result<Command> cmd = make_error(Errc::internal, "not run");
    auto time_cpp = [&] {
      const auto t0 = Clock::now();
      cmd = direct->step(obs);
      cpp_ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    };
    auto time_c = [&] {
      const auto t0 = Clock::now();
      status = bumped ? pegnav_navigator_step_ex(c, &cp, &cs, t, &input, &cc, nullptr)
                      : pegnav_navigator_step(c, &cp, &cs, t, &cc);
      c_ns += std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    };
    if (++i % 2) {
      time_cpp();
      time_c();
    } else {
      time_c();
      time_cpp();
    }
    if (!cmd || status != PEGNAV_OK || cc.v != cmd->twist.v || cc.w != cmd->twist.omega) {
      st.SkipWithError("the two navigators disagree");
      break;
    }
    if (cmd->state != NavigationState::driving) {
      ++episodes;
      if (!start()) {
        st.SkipWithError("reset failed");
        break;
      }
      continue;
    }
    const Pose2 next = integrate_motion(robot, pose, cmd->twist);
    bumped = sweep_collides(s.ground_truth, pose.position(), next.position(), n.robot_radius);
    if (bumped)
      pose.theta = next.theta;  // stays put; the next step reports the bump
    else
      pose = next;
    t += cmd->duration;
  }
  pegnav_navigator_destroy(c);
  const auto steps = static_cast<double>(st.iterations());
  st.counters["cpp_us"] = cpp_ns / steps / 1e3;
  st.counters["c_us"] = c_ns / steps / 1e3;
  st.counters["overhead_pct"] = 100.0 * (c_ns - cpp_ns) / cpp_ns;
  st.counters["episodes_done"] = static_cast<double>(episodes);
}

/// An upper bound on what the C layer itself adds to a step: every argument check and the scan
/// of all 720 ranges for NaN and negatives, on a scan whose last range is NaN, so that the call
/// returns before the Navigator runs (the time includes formatting the error message).
void BM_c_api_checks_only(benchmark::State& st) {
  const auto config = write_config("nearest_to_goal");
  pegnav_navigator* c = nullptr;
  if (pegnav_navigator_create(config.c_str(), nullptr, 0, &c) != PEGNAV_OK) {
    st.SkipWithError(pegnav_last_error());
    return;
  }
  const pegnav_pose start{1, 1, 0};
  const pegnav_point goal{9, 9};
  const pegnav_extent extent{0, 0, 10, 10, 0.1};
  if (pegnav_navigator_reset(c, &start, &goal, 1, &extent) != PEGNAV_OK) {
    st.SkipWithError(pegnav_last_error());
    return;
  }
  std::vector<float> ranges(720, 5.0f);
  ranges.back() = std::numeric_limits<float>::quiet_NaN();
  const pegnav_scan scan{ranges.data(), ranges.size(), -M_PI, 2 * M_PI / 720, 0.0, 16.0};
  pegnav_command cmd{};
  for (auto _ : st) {
    if (pegnav_navigator_step(c, &start, &scan, 0.0, &cmd) != PEGNAV_INVALID_ARGUMENT) {
      st.SkipWithError("the NaN was not refused");
      break;
    }
  }
  pegnav_navigator_destroy(c);
}

}  // namespace

BENCHMARK(BM_c_api_checks_only)->Unit(benchmark::kNanosecond);
// 20 000 steps: several whole episodes and the starts of more (a few minutes on 2 cores).
BENCHMARK_CAPTURE(BM_c_api_step_overhead, nearest_to_goal, std::string("nearest_to_goal"))
    ->Iterations(20000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_c_api_step_overhead, utility, std::string("utility"))
    ->Iterations(20000)
    ->Unit(benchmark::kMicrosecond);
