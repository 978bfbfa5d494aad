// The C API's step inputs (<pegnav/pegnav.h>: pegnav_navigator_step, _step_ex): what a C
// program or an FFI hands pegnav each control period. One navigator is created once through
// the C API (a generated-map config in waypoint fidelity, written to the scratch folder); every
// input resets it to the same task and then drives up to four steps whose scan (count, ranges,
// angles, range limits), pose, stamp and measured velocity come from the input's bytes, as raw
// doubles (NaN, inf, huge) or as plausible values. Checked: a refused step returns a status
// and a message naming the call and the argument; an accepted one returns a finite command
// and a known state; nothing crashes, leaks or hangs.
#include <dlfcn.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "pegnav/pegnav.h"

namespace {

constexpr const char* config =
    "navigator:\n"
    "  fidelity: waypoint\n"
    "  map_source:        {plugin: dungeon_generator, difficulty: easy}\n"
    "  graph_extractor:   {plugin: path_extended}\n"
    "  frontier_policy:   {plugin: nearest_to_goal}\n"
    "  motion_controller: {plugin: waypoint}\n";

/// The input's bytes, read front to back; zeros once they run out.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t u8() { return n ? (--n, *p++) : 0; }
  std::uint16_t u16() {
    const std::uint8_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  double raw() {
    std::uint64_t b = 0;
    for (int i = 0; i < 8; ++i) b |= std::uint64_t{u8()} << (8 * i);
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
  }
  /// A raw double, or a plausible one: `scale` times a signed 16-bit value over 32768.
  double number(bool raw_mode, double scale) {
    if (raw_mode) return raw();
    return scale * static_cast<std::int16_t>(u16()) / 32768.0;
  }
};

/// libFuzzer keeps the coverage counters of every instrumented shared object it has seen and
/// clears them before each input: a plugin the registry's scan opens and closes again would
/// leave them pointing at unmapped memory (a SEGV inside libFuzzer). Holding every plugin of
/// this build open first (RTLD_NODELETE) keeps them mapped; pegnav's loading is unchanged.
void pin_plugins() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::read_symlink("/proc/self/exe").parent_path() / "../lib/pegnav/plugins";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".so")
      (void)dlopen(entry.path().c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
}

pegnav_navigator* navigator() {
  static pegnav_navigator* nav = [] {
    pin_plugins();
    const auto file = pegnav::fuzz::scratch() / "navigator.yaml";
    pegnav::fuzz::write_file(file, config);
    pegnav_navigator* n = nullptr;
    if (pegnav_navigator_create(file.c_str(), nullptr, 0, &n) != PEGNAV_OK) {
      std::fprintf(stderr, "fuzz_c_api_step: %s\n", pegnav_last_error());
      std::abort();
    }
    return n;
  }();
  return nav;
}

/// A refused call's message names the call and one of its arguments.
void check_refusal(pegnav_status s, const char* fn) {
  const std::string m = pegnav_last_error();
  const std::string prefix = std::string(fn) + ": ";
  pegnav::fuzz::check(m.starts_with(prefix), "a refused step's message names the call", m);
  if (s == PEGNAV_ERROR) {
    // Only a navigation that has ended refuses a valid step.
    pegnav::fuzz::check(m.starts_with(prefix + "nav: the navigation has"),
                        "PEGNAV_ERROR only after the navigation ended", m);
    return;
  }
  bool named = false;
  for (const char* arg : {"pose", "scan", "stamp_s", "input", "out", "nav"})
    named = named || m.compare(prefix.size(), std::strlen(arg), arg) == 0;
  pegnav::fuzz::check(named, "a refused step's message names the argument", m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pegnav_navigator* nav = navigator();
  const pegnav_pose start{0.0, 0.0, 0.0};
  const pegnav_point goal{6.0, 4.0};
  const pegnav_extent extent{-12.0, -12.0, 12.0, 12.0, 0.1};
  if (pegnav_navigator_reset_seeded(nav, &start, &goal, 1, &extent, 0) != PEGNAV_OK) {
    std::fprintf(stderr, "fuzz_c_api_step: reset: %s\n", pegnav_last_error());
    std::abort();
  }
  Bytes in{data, size};
  std::vector<float> ranges;
  for (int k = 0; k < 4 && in.n > 0; ++k) {
    // flags: bits 0-1 the count (0, 3: from the input; 1: none; 2: above the limit), bit 2 a
    // NULL ranges pointer, bit 3 a NULL pose, bit 4 a NULL scan, bit 5 step_ex with a
    // measured velocity, bit 6 raw doubles.
    const std::uint8_t flags = in.u8();
    const bool raw = flags & 0x40;
    pegnav_scan scan{};
    scan.angle_min = in.number(raw, 4.0);
    scan.angle_increment = in.number(raw, 0.05);
    scan.range_min = raw ? in.raw() : in.u8() / 100.0;
    scan.range_max = raw ? in.raw() : in.u16() / 1000.0;
    pegnav_pose pose{in.number(raw, 16.0), in.number(raw, 16.0), in.number(raw, 4.0)};
    const double stamp = raw ? in.raw() : 0.1 * k + in.u8() / 1000.0;
    pegnav_step_input extra{};
    extra.bumped = flags & 0x80;
    extra.has_velocity = 1;
    extra.v = in.number(raw, 2.0);
    extra.w = in.number(raw, 4.0);
    // Ranges: 2 bytes a beam; 0xffff +inf (no return), 0xfffe NaN, 0xfffd negative, else mm.
    const std::size_t beams = 1 + in.u16() % 1440;
    ranges.assign(beams, 5.0f);
    for (float& r : ranges) {
      if (in.n < 2) break;
      const std::uint16_t v = in.u16();
      r = v == 0xffff   ? std::numeric_limits<float>::infinity()
          : v == 0xfffe ? std::numeric_limits<float>::quiet_NaN()
          : v == 0xfffd ? -1.0f
                        : static_cast<float>(v) / 1000.0f;
    }
    scan.ranges = (flags & 0x04) ? nullptr : ranges.data();
    switch (flags & 0x03) {
      case 1: scan.count = 0; break;
      case 2: scan.count = in.u8() % 2 ? SIZE_MAX : PEGNAV_MAX_BEAMS + 1u; break;
      default: scan.count = ranges.size(); break;
    }
    pegnav_command out;
    std::memset(&out, 0xff, sizeof out);
    pegnav_command_ex ex;
    std::memset(&ex, 0xff, sizeof ex);
    const pegnav_pose* pose_arg = (flags & 0x08) ? nullptr : &pose;
    const pegnav_scan* scan_arg = (flags & 0x10) ? nullptr : &scan;
    const bool extended = flags & 0x20;
    const char* fn = extended ? "pegnav_navigator_step_ex" : "pegnav_navigator_step";
    const pegnav_status s =
        extended ? pegnav_navigator_step_ex(nav, pose_arg, scan_arg, stamp, &extra, &out, &ex)
                 : pegnav_navigator_step(nav, pose_arg, scan_arg, stamp, &out);
    if (s != PEGNAV_OK) {
      pegnav::fuzz::check(s == PEGNAV_ERROR || s == PEGNAV_INVALID_ARGUMENT, "a known status");
      check_refusal(s, fn);
      if (s == PEGNAV_ERROR) break;
      continue;
    }
    pegnav::fuzz::check(out.state == PEGNAV_DRIVING || out.state == PEGNAV_REACHED ||
                            out.state == PEGNAV_FAILED,
                        "an accepted step returns a known state");
    pegnav::fuzz::check(std::isfinite(out.v) && std::isfinite(out.w),
                        "an accepted step returns a finite (v, w)");
    pegnav::fuzz::check(std::isfinite(out.waypoint.x) == std::isfinite(out.waypoint.y) &&
                            (std::isfinite(out.waypoint.x) || std::isnan(out.waypoint.x)),
                        "the waypoint is finite, or NaN when there is none");
    if (extended) {
      pegnav::fuzz::check(std::isfinite(ex.duration) && ex.duration >= 0.0 && ex.reason,
                          "an accepted step_ex returns a duration and a reason");
      pegnav::fuzz::check(std::isfinite(ex.next_pose.x) && std::isfinite(ex.next_pose.y) &&
                              std::isfinite(ex.next_pose.theta),
                          "waypoint fidelity: an accepted step_ex returns a finite next pose");
    }
  }
  return 0;
}
