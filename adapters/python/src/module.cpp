// pegnav's Python module (pybind11): Navigator, Env, VectorEnv and the simulator's parts
// (pegnav.sim). Every error of the library is raised as pegnav.Error (a RuntimeError) with the
// library's message; bad arguments as TypeError, ValueError or IndexError naming the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <string>

#include "env.hpp"
#include "pegnav/core/log.hpp"
#include "pegnav/mapgen/generator.hpp"
#include "pegnav/nav/navigator.hpp"
#include "pegnav/sim/lidar.hpp"
#include "pegnav/sim/robot.hpp"
#include "pegnav/world/geodesic.hpp"
#include "pegnav/world/map_io.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace pegnav::python {
namespace {

void set_log_handler(py::object handler, const std::string& level) {
  const std::array<std::string, 4> names = {"error", "warning", "note", "debug"};
  const auto it = std::find(names.begin(), names.end(), level);
  if (it == names.end())
    throw py::value_error("level: '" + level + "' is not one of error, warning, note, debug");
  if (handler.is_none()) {
    log::set_sink({});
    return;
  }
  if (!PyCallable_Check(handler.ptr())) throw py::type_error("handler: must be callable or None");
  // The sink owns a reference; it is dropped with the GIL held (set_sink from Python or atexit).
  auto shared = std::shared_ptr<py::object>(new py::object(std::move(handler)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  log::set_sink([shared](log::Level l, std::string_view message) {
    static std::mutex one_at_a_time;
    std::lock_guard lock(one_at_a_time);
    py::gil_scoped_acquire gil;
    try {
      (*shared)(std::string(log::to_string(l)), std::string(message));
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("pegnav log handler");
    }
  });
  log::set_level(static_cast<log::Level>(it - names.begin()));
}

py::object error_type;  // pegnav.Error

[[noreturn]] void raise(const Error& e) {
  PyErr_SetString(error_type.ptr(), e.message.c_str());
  throw py::error_already_set();
}
template <class T>
T unwrap(Result<T> r) {
  if (!r) raise(r.error());
  return std::move(*r);
}
void unwrap(Result<void> r) {
  if (!r) raise(r.error());
}

/// The plugins of this installation (found next to libpegnav_plugin, then PEGNAV_PLUGIN_PATH),
/// scanned once.
const Registry& registry() {
  static const Registry r = [] {
    Registry reg;
    reg.scan(Registry::default_search_path());
    return reg;
  }();
  return r;
}

double finite_number(py::handle h, const std::string& what) {
  double d;
  try {
    d = h.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error(what + ": expected a number, got " +
                         std::string(py::str(py::type::of(h).attr("__name__"))));
  }
  if (!std::isfinite(d)) throw py::value_error(what + ": not finite (" + std::to_string(d) + ")");
  return d;
}

/// A sequence of exactly `n` finite numbers.
std::vector<double> numbers(py::handle h, std::size_t n, const std::string& what) {
  if (!py::isinstance<py::sequence>(h) && !py::isinstance<py::array>(h))
    throw py::type_error(what + ": expected a sequence of " + std::to_string(n) + " numbers");
  py::object held = py::isinstance<py::array>(h) ? py::object(h.attr("tolist")())
                                                 : py::reinterpret_borrow<py::object>(h);
  if (!py::isinstance<py::sequence>(held) || py::isinstance<py::str>(held))
    throw py::type_error(what + ": expected a sequence of " + std::to_string(n) + " numbers");
  auto s = py::reinterpret_borrow<py::sequence>(held);
  if (s.size() != n)
    throw py::value_error(what + ": expected " + std::to_string(n) + " numbers, got " +
                          std::to_string(s.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(finite_number(s[i], what + "[" + std::to_string(i) + "]"));
  return out;
}
Pose2 pose_of(py::handle h, const std::string& what) {
  const auto v = numbers(h, 3, what);
  return {v[0], v[1], v[2]};
}
Point2 point_of(py::handle h, const std::string& what) {
  const auto v = numbers(h, 2, what);
  return {v[0], v[1]};
}
std::vector<Point2> points_of(py::handle h0, const std::string& what) {
  py::object h = py::isinstance<py::array>(h0) ? py::object(h0.attr("tolist")())
                                               : py::reinterpret_borrow<py::object>(h0);
  if (!py::isinstance<py::sequence>(h) || py::isinstance<py::str>(h))
    throw py::type_error(what + ": expected a sequence of (x, y) points");
  auto s = py::reinterpret_borrow<py::sequence>(h);
  // One point given as (x, y) is accepted too.
  if (s.size() == 2 && !py::isinstance<py::sequence>(s[0]))
    return {point_of(h, what)};
  std::vector<Point2> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    out.push_back(point_of(s[i], what + "[" + std::to_string(i) + "]"));
  return out;
}

/// A 1-D float array (float32 as is, float64 converted); other dtypes are refused.
py::array_t<float, py::array::c_style> float_ranges(py::handle h, const std::string& what) {
  py::array a = py::array::ensure(h);
  if (!a) throw py::type_error(what + ": expected a 1-D array of float32 or float64");
  if (a.dtype().kind() != 'f' || (a.itemsize() != 4 && a.itemsize() != 8))
    throw py::type_error(what + ": expected float32 or float64, got " +
                         std::string(py::str(a.dtype())));
  if (a.ndim() != 1)
    throw py::value_error(what + ": expected a 1-D array, got " + std::to_string(a.ndim()) +
                          " dimensions");
  return py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
}

py::tuple pose_tuple(Pose2 p) { return py::make_tuple(p.x, p.y, p.theta); }
py::object point_or_none(const std::optional<Point2>& p) {
  if (!p) return py::none();
  return py::make_tuple(p->x, p->y);
}

py::array_t<double> points_array(std::span<const Point2> pts) {
  py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m(static_cast<py::ssize_t>(i), 0) = pts[i].x;
    m(static_cast<py::ssize_t>(i), 1) = pts[i].y;
  }
  return a;
}

/// The policy graph as arrays (what graph-RL code consumes).
py::dict graph_dict(const PolicyInput& in) {
  const auto n = static_cast<py::ssize_t>(in.node_count());
  const auto f = static_cast<py::ssize_t>(in.features.cols());
  py::array_t<float> features({n, f});
  if (n * f > 0) std::memcpy(features.mutable_data(), in.features.data(), sizeof(float) * n * f);
  const auto e = static_cast<py::ssize_t>(in.edges.size());
  py::array_t<std::int64_t> edge_index({py::ssize_t{2}, 2 * e});
  auto em = edge_index.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < e; ++k) {  // both directions, as PyTorch Geometric expects
    const auto& [a, b] = in.edges[static_cast<std::size_t>(k)];
    em(0, 2 * k) = a;
    em(1, 2 * k) = b;
    em(0, 2 * k + 1) = b;
    em(1, 2 * k + 1) = a;
  }
  const auto na = static_cast<py::ssize_t>(in.action_count());
  py::array_t<std::int64_t> frontier_indices(na);
  py::array_t<bool> mask(n);
  std::fill(mask.mutable_data(), mask.mutable_data() + n, false);
  for (py::ssize_t k = 0; k < na; ++k) {
    const auto idx = in.action_indices[static_cast<std::size_t>(k)];
    frontier_indices.mutable_data()[k] = idx;
    if (idx >= 0 && idx < n) mask.mutable_data()[idx] = true;
  }
  py::dict d;
  d["node_features"] = features;
  d["edge_index"] = edge_index;
  py::array_t<std::int64_t> robot_index(std::vector<py::ssize_t>{});  // a 0-d array
  *robot_index.mutable_data() = in.robot_index;
  d["robot_index"] = robot_index;
  d["frontier_indices"] = frontier_indices;
  d["frontier_mask"] = mask;
  d["node_positions"] = points_array(in.positions);
  return d;
}

py::dict env_obs(const EnvState& s) {
  py::dict d = graph_dict(s.input);
  py::array_t<double> goal(2);
  goal.mutable_data()[0] = s.goal.x;
  goal.mutable_data()[1] = s.goal.y;
  d["goal"] = goal;
  py::array_t<double> robot(3);
  robot.mutable_data()[0] = s.robot.x;
  robot.mutable_data()[1] = s.robot.y;
  robot.mutable_data()[2] = s.robot.theta;
  d["robot_pose"] = robot;
  return d;
}

const char* status_name(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::reached: return "reached";
    case EpisodeStatus::timeout: return "timeout";
    case EpisodeStatus::unreachable: return "unreachable";
    case EpisodeStatus::stuck: return "stuck";
    case EpisodeStatus::error: return "error";
    default: return "running";
  }
}

py::dict env_info(const EnvState& s) {
  py::dict d;
  d["map"] = s.map;
  d["seed"] = s.seed;
  d["decision"] = s.decision;
  d["travelled"] = s.travelled;
  d["frontier_count"] = s.input.action_count();
  if (s.skipped) d["skipped_episodes"] = s.skipped;
  if (const auto& r = s.result) {
    d["path_length"] = r->path_length_m;
    d["shortest_length"] = r->shortest_length_m;
    d["spl"] = r->spl;
    d["success"] = r->success;
    d["status"] = status_name(r->status);
    d["reason"] = r->reason;
    d["steps"] = r->steps;
    d["decisions"] = r->decisions;
    d["collisions"] = r->collisions;
  }
  return d;
}

std::vector<std::filesystem::path> maps_of(py::object maps) {
  std::vector<std::filesystem::path> out;
  if (maps.is_none()) return out;
  if (py::isinstance<py::str>(maps) || py::hasattr(maps, "__fspath__")) {
    out.push_back(maps.cast<std::filesystem::path>());
    return out;
  }
  if (!py::isinstance<py::sequence>(maps))
    throw py::type_error("maps: expected a path or a list of paths");
  for (auto m : maps) {
    try {
      out.push_back(m.cast<std::filesystem::path>());
    } catch (const py::cast_error&) {
      throw py::type_error("maps: expected a path or a list of paths");
    }
  }
  if (out.empty()) throw py::value_error("maps: the list is empty");
  return out;
}

EnvOptions env_options(const std::filesystem::path& config, py::object maps,
                       std::optional<std::string> difficulty, std::int64_t seed,
                       std::optional<std::vector<std::string>> overrides) {
  if (seed < 0) throw py::value_error("seed: must be >= 0, got " + std::to_string(seed));
  EnvOptions o;
  o.config = config;
  o.maps = maps_of(maps);
  o.difficulty = difficulty.value_or("");
  o.seed = static_cast<std::uint64_t>(seed);
  o.overrides = overrides.value_or(std::vector<std::string>{});
  return o;
}

std::size_t action_of(py::handle a, std::size_t count, const std::string& what) {
  if (py::isinstance<py::bool_>(a) || !(py::isinstance<py::int_>(a) || py::hasattr(a, "__index__")))
    throw py::type_error(what + ": expected an integer index into the frontier list, got " +
                         std::string(py::str(py::type::of(a).attr("__name__"))));
  const auto i = py::reinterpret_steal<py::object>(PyNumber_Index(a.ptr()));
  if (!i) throw py::error_already_set();
  const long long v = i.cast<long long>();
  if (v < 0 || static_cast<std::size_t>(v) >= count)
    throw py::index_error(what + " " + std::to_string(v) + " out of range: " +
                          std::to_string(count) + " frontier(s) to choose from");
  return static_cast<std::size_t>(v);
}

std::optional<std::uint64_t> seed_of(std::optional<std::int64_t> s) {
  if (!s) return std::nullopt;
  if (*s < 0) throw py::value_error("seed: must be >= 0, got " + std::to_string(*s));
  return static_cast<std::uint64_t>(*s);
}

/// pegnav.Navigator: owns the C++ Navigator.
struct PyNavigator {
  std::unique_ptr<Navigator> nav;
};

struct StepResult {
  double v = 0.0, w = 0.0;
  std::string state, reason, fail_reason;
  py::object waypoint, next_pose;
  py::array_t<double> path;
  py::dict graph;
  double duration = 0.0;
  bool decided = false;
  std::size_t leg = 0;
};

const char* state_name(NavigationState s) {
  switch (s) {
    case NavigationState::reached: return "reached";
    case NavigationState::failed: return "failed";
    default: return "driving";
  }
}
const char* fail_name(FailReason r) {
  switch (r) {
    case FailReason::stuck: return "stuck";
    case FailReason::step_limit: return "step_limit";
    case FailReason::time_limit: return "time_limit";
    case FailReason::plugin_error: return "plugin_error";
    default: return "none";
  }
}

/// pegnav.sim.World: a task on a ground-truth map.
struct World {
  Scenario s;
};

py::array_t<std::uint8_t> grid_array(const OccupancyGrid& g) {
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(g.height()), static_cast<py::ssize_t>(g.width())});
  static_assert(sizeof(Cell) == 1);
  if (!g.cells().empty())
    std::memcpy(a.mutable_data(), g.cells().data(), g.cells().size());
  return a;
}

struct PyLidar {
  Lidar lidar;
  std::mt19937_64 rng;
  Scan scan;
  std::vector<float> ranges;  // the scan's ranges in LaserScan shape
};

}  // namespace
}  // namespace pegnav::python

PYBIND11_MODULE(_pegnav, m) {
  using namespace pegnav;
  using namespace pegnav::python;
  m.doc() = "pegnav: goal-reaching navigation in unknown environments (C++ core)";
  error_type = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("pegnav.Error", "An error reported by the pegnav library.",
                                PyExc_RuntimeError, nullptr));
  m.attr("Error") = error_type;

  m.def("plugins", [](std::optional<std::string> kind) {
    py::list out;
    for (const auto& p : registry().plugins()) {
      if (kind && *kind != to_string(p.kind)) continue;
      out.append(py::dict("name"_a = p.name, "kind"_a = std::string(to_string(p.kind)),
                          "version"_a = p.version, "file"_a = p.file.string()));
    }
    return out;
  }, "kind"_a = py::none(), "The plugins found (next to libpegnav_plugin, then PEGNAV_PLUGIN_PATH).");
  m.def("plugin_search_path", [] { return Registry::default_search_path(); });
  m.def("set_log_handler", &set_log_handler, "handler"_a, "level"_a = "note",
        "Hands pegnav's messages -- the notes of composing a config (which controller a\n"
        "fidelity got), at 'debug' the plugins composed -- to handler(level, message), both\n"
        "str, on the thread that runs the pegnav code, one message at a time. level: 'error',\n"
        "'warning', 'note' or 'debug' (the most verbose kept). None drops them (the default).\n"
        "An exception in the handler is reported as unraisable and the message dropped.");
  // Python objects must not be touched after the interpreter is gone.
  py::module_::import("atexit").attr("register")(
      py::cpp_function([] { pegnav::log::set_sink({}); }));

  // ---- Navigator ------------------------------------------------------------------------
  py::class_<StepResult>(m, "StepResult", "What Navigator.step returns.")
      .def_readonly("v", &StepResult::v, "linear velocity command (m/s)")
      .def_readonly("w", &StepResult::w, "angular velocity command (rad/s)")
      .def_readonly("state", &StepResult::state, "'driving', 'reached' or 'failed'")
      .def_readonly("reason", &StepResult::reason)
      .def_readonly("fail_reason", &StepResult::fail_reason,
                    "'none', 'stuck', 'step_limit', 'time_limit' or 'plugin_error'")
      .def_readonly("waypoint", &StepResult::waypoint, "(x, y) being driven to, or None")
      .def_readonly("next_pose", &StepResult::next_pose,
                    "waypoint fidelity: the pose to move to next, or None")
      .def_readonly("path", &StepResult::path, "the path followed, N x 2 float64")
      .def_readonly("graph", &StepResult::graph, "the last policy graph as arrays")
      .def_readonly("duration", &StepResult::duration, "seconds the command lasts")
      .def_readonly("decided", &StepResult::decided, "a new waypoint was chosen in this step")
      .def_readonly("leg", &StepResult::leg, "index of the goal being driven to")
      .def("__repr__", [](const StepResult& r) {
        return "StepResult(v=" + std::to_string(r.v) + ", w=" + std::to_string(r.w) +
               ", state='" + r.state + "')";
      });

  py::class_<PyNavigator>(m, "Navigator",
                          "The navigator (Algorithm 1) driven by your own scans and poses.")
      .def(py::init([](const std::filesystem::path& config,
                       std::optional<std::vector<std::string>> overrides) {
             auto nav = unwrap(Navigator::create(config, overrides.value_or(std::vector<std::string>{}),
                                                 registry()));
             return PyNavigator{std::make_unique<Navigator>(std::move(nav))};
           }),
           "config"_a, "overrides"_a = py::none())
      .def("reset",
           [](PyNavigator& self, py::object start, py::object goals, py::object extent,
              py::object resolution, std::int64_t seed) {
             const Pose2 s = pose_of(start, "start");
             const auto g = points_of(goals, "goals");
             if (g.empty()) throw py::value_error("goals: at least one goal is needed");
             const auto e = numbers(extent, 4, "extent (min_x, min_y, max_x, max_y)");
             const double res = finite_number(resolution, "resolution");
             if (res <= 0) throw py::value_error("resolution: must be > 0");
             if (!(e[2] > e[0] && e[3] > e[1]))
               throw py::value_error("extent: expected min_x < max_x and min_y < max_y");
             if (seed < 0) throw py::value_error("seed: must be >= 0");
             unwrap(self.nav->reset(s, g, GridExtent{e[0], e[1], e[2], e[3], res},
                                    static_cast<std::uint64_t>(seed)));
           },
           "start"_a, "goals"_a, "extent"_a, "resolution"_a, "seed"_a = 0,
           "Starts a navigation from start (x, y, theta) to goals [(x, y), ...] in a belief "
           "grid covering extent (min_x, min_y, max_x, max_y) at resolution metres per cell.")
      .def("step",
           [](PyNavigator& self, py::object pose, py::object ranges, double angle_min,
              double angle_increment, double range_min, double range_max, double stamp) {
             Observation obs;
             obs.pose = pose_of(pose, "pose");
             auto r = float_ranges(ranges, "ranges");
             obs.stamp = stamp;
             obs.scan.ranges = std::span<const float>(r.data(), static_cast<std::size_t>(r.size()));
             obs.scan.angle_min = angle_min;
             obs.scan.angle_increment = angle_increment;
             obs.scan.range_min = range_min;
             obs.scan.range_max = range_max;
             Result<Command> cmd = make_error(Errc::internal, "");
             {
               py::gil_scoped_release unlocked;
               cmd = self.nav->step(obs);
             }
             const Command c = unwrap(std::move(cmd));
             StepResult out;
             out.v = c.twist.v;
             out.w = c.twist.omega;
             out.state = state_name(c.state);
             out.fail_reason = fail_name(c.fail_reason);
             out.reason = c.reason;
             out.waypoint = point_or_none(c.waypoint);
             out.next_pose = c.next_pose ? py::object(pose_tuple(*c.next_pose)) : py::none();
             out.path = points_array(self.nav->path());
             out.graph = graph_dict(self.nav->policy_graph());
             out.duration = c.duration;
             out.decided = c.decided;
             out.leg = c.leg;
             return out;
           },
           "pose"_a, "ranges"_a, "angle_min"_a, "angle_increment"_a, "range_min"_a,
           "range_max"_a, "stamp"_a,
           "One control period: the pose (x, y, theta) in the map frame and a scan in the shape "
           "of sensor_msgs/LaserScan (ranges: 1-D float32/float64; inf or NaN: no return).")
      .def_property_readonly("state", [](const PyNavigator& s) { return state_name(s.nav->state()); })
      .def_property_readonly("reason", [](const PyNavigator& s) { return s.nav->reason(); })
      .def_property_readonly("waypoint", [](const PyNavigator& s) { return point_or_none(s.nav->waypoint()); })
      .def_property_readonly("path", [](const PyNavigator& s) { return points_array(s.nav->path()); })
      .def_property_readonly("graph", [](const PyNavigator& s) { return graph_dict(s.nav->policy_graph()); })
      .def_property_readonly("travelled", [](const PyNavigator& s) { return s.nav->stats().travelled; })
      .def_property_readonly("decisions", [](const PyNavigator& s) { return s.nav->stats().decisions; })
      .def_property_readonly("fidelity", [](const PyNavigator& s) { return s.nav->params().fidelity; })
      .def_property_readonly("params", [](const PyNavigator& s) {
        const NavigatorParams& p = s.nav->params();
        return py::dict("fidelity"_a = p.fidelity, "lidar_range"_a = p.lidar_range,
                        "lidar_resolution_deg"_a = p.lidar_resolution_deg,
                        "lidar_noise"_a = p.lidar_noise, "robot_radius"_a = p.robot_radius,
                        "max_speed"_a = p.max_speed, "max_turn_rate"_a = p.max_turn_rate,
                        "control_period"_a = p.control_period,
                        "goal_tolerance"_a = p.goal_tolerance);
      });

  // ---- Env --------------------------------------------------------------------------------
  py::class_<Env>(m, "Env",
                  "The training environment: one step per decision of the frontier policy.")
      .def(py::init([](const std::filesystem::path& config, py::object maps,
                       std::optional<std::string> difficulty, std::int64_t seed,
                       std::optional<std::vector<std::string>> overrides) {
             return unwrap(Env::create(env_options(config, maps, difficulty, seed, overrides),
                                       registry()));
           }),
           "config"_a, "maps"_a = py::none(), "difficulty"_a = py::none(), "seed"_a = 0,
           "overrides"_a = py::none())
      .def("reset",
           [](Env& e, std::optional<std::int64_t> seed) {
             const auto s = seed_of(seed);
             Result<void> r = ok();
             {
               py::gil_scoped_release unlocked;
               r = e.reset(s);
             }
             unwrap(std::move(r));
             return py::make_tuple(env_obs(e.state()), env_info(e.state()));
           },
           "seed"_a = py::none(), "Starts an episode; returns (obs, info).")
      .def("step",
           [](Env& e, py::object action) {
             if (!e.awaiting_action())
               throw py::value_error("step: no decision pending; call reset() first (or again)");
             const std::size_t a = action_of(action, e.state().input.action_count(), "action");
             Result<void> r = ok();
             {
               py::gil_scoped_release unlocked;
               r = e.step(a);
             }
             unwrap(std::move(r));
             const EnvState& s = e.state();
             return py::make_tuple(env_obs(s), s.reward, s.terminated, s.truncated, env_info(s));
           },
           "action"_a,
           "Drives to frontier `action` (an index into obs['frontier_indices']) until the next "
           "decision; returns (obs, reward, terminated, truncated, info).")
      .def("policy_action",
           [](Env& e) {
             Result<std::size_t> r = make_error(Errc::internal, "");
             {
               py::gil_scoped_release unlocked;
               r = e.policy_action();
             }
             return unwrap(std::move(r));
           },
           "The configured frontier policy's choice at the current decision (not executed).")
      .def("run_policy",
           [](Env& e, std::optional<std::int64_t> seed) {
             const auto s = seed_of(seed);
             Result<Env::PolicyRun> r = make_error(Errc::internal, "");
             {
               py::gil_scoped_release unlocked;
               r = e.run_policy(s);
             }
             const auto run = unwrap(std::move(r));
             EnvState st;
             st.result = run.result;
             st.map = run.result.map;
             st.seed = run.result.seed;
             st.decision = run.policy_decisions;
             py::dict info = env_info(st);
             info["travelled"] = run.result.path_length_m;
             return info;
           },
           "seed"_a = py::none(),
           "Runs a whole episode (the next one, or seed's) with the configured policy deciding "
           "in C++ (no Python in the loop): pegnav eval's episode; returns its info.")
      .def("close", [](Env& e) {
        py::gil_scoped_release unlocked;
        e.close();
      })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Env& e, py::args) {
        py::gil_scoped_release unlocked;
        e.close();
      })
      .def_property_readonly("policy", &Env::policy_name, "the configured frontier policy")
      .def_property_readonly("reward_params", [](const Env& e) {
        return py::dict("r_arrival"_a = e.reward_params().r_arrival,
                        "w_path"_a = e.reward_params().w_path);
      })
      .def_property_readonly("fidelity", [](const Env& e) { return e.navigator_params().fidelity; });

  py::class_<VectorEnv>(m, "VectorEnv",
                        "n environments stepped together in C++ threads (the GIL released).")
      .def(py::init([](std::int64_t n, const std::filesystem::path& config, py::object maps,
                       std::optional<std::string> difficulty, std::int64_t seed,
                       std::optional<std::vector<std::string>> overrides) {
             if (n < 1) throw py::value_error("n: must be >= 1, got " + std::to_string(n));
             auto o = env_options(config, maps, difficulty, seed, overrides);
             return unwrap(VectorEnv::create(static_cast<std::size_t>(n), o, registry()));
           }),
           "n"_a, "config"_a, "maps"_a = py::none(), "difficulty"_a = py::none(), "seed"_a = 0,
           "overrides"_a = py::none())
      .def("__len__", &VectorEnv::size)
      .def_property_readonly("num_envs", &VectorEnv::size)
      .def("reset",
           [](VectorEnv& v, std::optional<std::int64_t> seed) {
             const auto s = seed_of(seed);
             Result<void> r = ok();
             {
               py::gil_scoped_release unlocked;
               r = v.reset(s);
             }
             unwrap(std::move(r));
             py::list obs, infos;
             for (std::size_t i = 0; i < v.size(); ++i) {
               obs.append(env_obs(v.env(i).state()));
               infos.append(env_info(v.env(i).state()));
             }
             return py::make_tuple(obs, infos);
           },
           "seed"_a = py::none(), "Resets every environment (env i gets seed + i); returns "
                                  "(list of obs, list of info).")
      .def("step",
           [](VectorEnv& v, py::object actions) {
             if (!py::isinstance<py::sequence>(actions) && !py::isinstance<py::array>(actions))
               throw py::type_error("actions: expected a sequence of integers");
             py::sequence seq = py::isinstance<py::array>(actions)
                                    ? py::sequence(actions.attr("tolist")())
                                    : py::reinterpret_borrow<py::sequence>(actions);
             if (seq.size() != v.size())
               throw py::value_error("actions: expected " + std::to_string(v.size()) +
                                     " actions, got " + std::to_string(seq.size()));
             std::vector<std::size_t> a;
             for (std::size_t i = 0; i < v.size(); ++i) {
               if (!v.env(i).awaiting_action())
                 throw py::value_error("step: no decision pending; call reset() first");
               a.push_back(action_of(seq[i], v.env(i).state().input.action_count(),
                                     "actions[" + std::to_string(i) + "]"));
             }
             Result<void> r = ok();
             {
               py::gil_scoped_release unlocked;
               r = v.step(a);
             }
             unwrap(std::move(r));
             const auto n = static_cast<py::ssize_t>(v.size());
             py::list obs, infos;
             py::array_t<double> rewards(n);
             py::array_t<bool> terminated(n), truncated(n);
             for (std::size_t i = 0; i < v.size(); ++i) {
               const auto& o = v.outcome(i);
               const EnvState& s = v.env(i).state();
               obs.append(env_obs(s));
               py::dict info = env_info(s);
               rewards.mutable_data()[i] = o.reward;
               terminated.mutable_data()[i] = o.terminated;
               truncated.mutable_data()[i] = o.truncated;
               if (o.result) {  // auto-reset: obs is the next episode's first decision
                 EnvState ended;
                 ended.input = o.final_input;
                 ended.result = o.result;
                 ended.map = o.result->map;
                 ended.seed = o.result->seed;
                 info["final_info"] = env_info(ended);
                 info["final_observation"] = env_obs(ended);
               }
               infos.append(info);
             }
             return py::make_tuple(obs, rewards, terminated, truncated, infos);
           },
           "actions"_a,
           "One decision in every environment; an environment whose episode ended is reset "
           "at once (info['final_info'] holds the ended episode's figures). Returns (list of "
           "obs, rewards, terminated, truncated, list of info).")
      .def("policy_actions",
           [](VectorEnv& v) {
             std::vector<std::size_t> out;
             for (std::size_t i = 0; i < v.size(); ++i) out.push_back(unwrap(v.env(i).policy_action()));
             return out;
           })
      .def("close", [](VectorEnv& v) {
        py::gil_scoped_release unlocked;
        v.close();
      });

  // ---- pegnav.sim -------------------------------------------------------------------------
  auto sim = m.def_submodule("sim", "The simulator's parts: maps, LiDAR, robot motion.");
  py::class_<World>(sim, "World", "A goal-reaching task on a ground-truth occupancy grid.")
      .def_property_readonly("map_id", [](const World& w) { return w.s.map_id; })
      .def_property_readonly("start", [](const World& w) { return pose_tuple(w.s.start); })
      .def_property_readonly("goals", [](const World& w) {
        py::list l;
        for (const auto& g : w.s.goals) l.append(py::make_tuple(g.x, g.y));
        return l;
      })
      .def_property_readonly("resolution", [](const World& w) { return w.s.ground_truth.resolution(); })
      .def_property_readonly("origin", [](const World& w) {
        return py::make_tuple(w.s.ground_truth.origin().x, w.s.ground_truth.origin().y);
      })
      .def_property_readonly("extent", [](const World& w) {
        const auto e = extent_of(w.s.ground_truth);
        return py::make_tuple(e.min_x, e.min_y, e.max_x, e.max_y);
      }, "(min_x, min_y, max_x, max_y) of the grid, in metres")
      .def_property_readonly("grid", [](const World& w) { return grid_array(w.s.ground_truth); },
                             "H x W uint8 (row y, column x): 0 free, 1 occupied, 2 unknown")
      .def("save",
           [](const World& w, const std::filesystem::path& file) {
             if (w.s.goals.empty()) throw py::value_error("save: the world has no goal");
             unwrap(write_dungeon_png(file, w.s.ground_truth, w.s.start.position(),
                                      w.s.goals.front()));
           }, "file"_a,
           "Writes the map as a dungeon PNG (the dataset's colours, start and target blocks).")
      .def("collides",
           [](const World& w, py::object p, double radius) {
             return disc_collides(w.s.ground_truth, point_of(p, "point"), radius);
           }, "point"_a, "radius"_a)
      .def("sweep_collides",
           [](const World& w, py::object a, py::object b, double radius) {
             return sweep_collides(w.s.ground_truth, point_of(a, "a"), point_of(b, "b"), radius);
           }, "a"_a, "b"_a, "radius"_a)
      .def("shortest_path_length",
           [](const World& w, py::object a, py::object b, double clearance) -> py::object {
             auto l = shortest_path_length(w.s.ground_truth, point_of(a, "a"), point_of(b, "b"),
                                           clearance);
             if (!l) return py::none();
             return py::float_(*l);
           }, "a"_a, "b"_a, "clearance"_a = 0.0, "geodesic length (m), or None if unreachable");
  sim.def("generate",
          [](const std::string& difficulty, std::int64_t seed) {
            if (seed < 0) throw py::value_error("seed: must be >= 0");
            const auto d = unwrap(parse_difficulty(difficulty));
            return World{unwrap(generate_dungeon(d, static_cast<std::uint64_t>(seed)))};
          },
          "difficulty"_a, "seed"_a = 0,
          "A generated dungeon (easy, medium or complex), as `pegnav eval --difficulty`.");
  sim.def("load",
          [](const std::filesystem::path& file, double resolution) {
            return World{unwrap(load_dungeon_png(file, resolution))};
          },
          "file"_a, "resolution"_a = 0.2, "A dungeon PNG map (start and target blocks).");
  py::class_<PyLidar>(sim, "Lidar", "The simulator's 2-D LiDAR (exact ray casting).")
      .def(py::init([](double range, double resolution_deg, double noise, std::int64_t seed) {
             auto l = unwrap(Lidar::create(LidarParams{range, resolution_deg, noise}));
             return PyLidar{std::move(l), std::mt19937_64(static_cast<std::uint64_t>(seed)), {},
                            {}};
           }),
           "range"_a = 16.0, "resolution_deg"_a = 0.5, "noise"_a = 0.0, "seed"_a = 0)
      .def("scan",
           [](PyLidar& l, const World& w, py::object pose) {
             const Pose2 p = pose_of(pose, "pose");
             l.lidar.scan_into(w.s.ground_truth, p, {}, l.rng, l.scan);
             laser_ranges(l.scan, l.ranges);
             py::array_t<float> out(static_cast<py::ssize_t>(l.ranges.size()));
             std::copy(l.ranges.begin(), l.ranges.end(), out.mutable_data());
             return out;
           },
           "world"_a, "pose"_a, "Ranges (float32; inf: no return) at pose (x, y, theta).")
      .def_property_readonly("angle_min", [](const PyLidar&) { return -M_PI; })
      .def_property_readonly("angle_increment", [](const PyLidar& l) {
        return l.lidar.beam_count() ? 2.0 * M_PI / static_cast<double>(l.lidar.beam_count()) : 0.0;
      })
      .def_property_readonly("range_max", [](const PyLidar& l) { return l.lidar.params().range; })
      .def_property_readonly("beam_count", [](const PyLidar& l) { return l.lidar.beam_count(); });
  sim.def("integrate",
          [](py::object pose, double v, double w, double dt, double max_speed,
             double max_turn_rate, double radius) {
            RobotParams rp{radius, max_speed, max_turn_rate, dt};
            unwrap(validate(rp));
            return pose_tuple(integrate_motion(rp, pose_of(pose, "pose"), Twist{v, w}));
          },
          "pose"_a, "v"_a, "w"_a, "dt"_a = 0.1, "max_speed"_a = 1.0, "max_turn_rate"_a = 1.5,
          "radius"_a = 0.25,
          "The differential-drive robot: (v, w) held for dt from pose, limits applied (exact arc).");
}
