#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "pegnav/sim/lidar.hpp"
#include "test_maps.hpp"

using namespace pegnav;
using pegnav::test::fill;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Beam index of a relative angle for the default 720-beam sensor.
std::size_t beam(double a) {
  return static_cast<std::size_t>(std::lround((a + pi) / (pi / 360.0)));
}

Scan shoot(const OccupancyGrid& g, Pose2 pose, std::span<const DynamicObstacle> obs = {},
           LidarParams p = {}) {
  std::mt19937_64 rng(1);
  return Lidar(p).scan(g, pose, obs, rng);
}

}  // namespace

TEST_CASE("beam layout: 360 / step beams, ascending, 0 straight ahead", "[sim][lidar]") {
  Lidar l;
  REQUIRE(l.beam_count() == 720);
  const auto a = l.angles();
  CHECK(a.front() == Approx(-pi));
  CHECK(a[360] == 0.0f);
  CHECK(a[540] == Approx(pi / 2));
  for (std::size_t i = 1; i < a.size(); ++i) CHECK(a[i] > a[i - 1]);
  CHECK(a.back() < pi);
  CHECK(Lidar(LidarParams{16.0, 1.0, 0.0}).beam_count() == 360);
  CHECK(Lidar(LidarParams{16.0, 0.7, 0.0}).beam_count() == 514);  // 360 / 0.7 rounded
}

TEST_CASE("invalid lidar params are refused with the field's name", "[sim][lidar]") {
  auto bad_range = Lidar::create(LidarParams{-1.0, 0.5, 0.0});
  REQUIRE_FALSE(bad_range);
  CHECK(bad_range.error().code == Errc::invalid_input);
  CHECK_THAT(bad_range.error().message, Catch::Contains("lidar.range"));
  auto bad_step = Lidar::create(LidarParams{16.0, 0.0, 0.0});
  REQUIRE_FALSE(bad_step);
  CHECK_THAT(bad_step.error().message, Catch::Contains("lidar.resolution_deg"));
  auto bad_noise = Lidar::create(LidarParams{16.0, 0.5, std::nan("")});
  REQUIRE_FALSE(bad_noise);
  CHECK_THAT(bad_noise.error().message, Catch::Contains("lidar.noise_std"));
  CHECK_THROWS_AS(Lidar(LidarParams{16.0, 400.0, 0.0}), std::invalid_argument);
  CHECK(Lidar::create(LidarParams{}).ok());
}

TEST_CASE("walls at known distances along the axes", "[sim][lidar]") {
  auto g = test::open_grid(100, 100);  // 20 m x 20 m
  fill(g, 60, 0, 60, 99);              // a wall x in [12.0, 12.2]
  const Scan s = shoot(g, {5.1, 10.1, 0.0});
  REQUIRE(s.ranges.size() == 720);
  CHECK(s.hit[beam(0)] == 1);
  CHECK(s.ranges[beam(0)] == Approx(6.9).margin(1e-5));
  CHECK(s.hit[beam(pi / 2)] == 1);  // the map border at y = 20
  CHECK(s.ranges[beam(pi / 2)] == Approx(9.9).margin(1e-5));
  CHECK(s.ranges[beam(-pi / 2)] == Approx(10.1).margin(1e-5));
  CHECK(s.ranges[beam(-pi)] == Approx(5.1).margin(1e-5));
  CHECK(s.dynamic[beam(0)] == 0);

  // Turning the sensor turns the beams: straight ahead is now +y.
  const Scan up = shoot(g, {5.1, 10.1, pi / 2});
  CHECK(up.ranges[beam(0)] == Approx(9.9).margin(1e-5));
  CHECK(up.ranges[beam(-pi / 2)] == Approx(6.9).margin(1e-5));
  CHECK(up.pose == Pose2{5.1, 10.1, pi / 2});

  // Out of range: the beam reports the range and no hit.
  const Scan shortr = shoot(g, {5.1, 10.1, 0.0}, {}, LidarParams{4.0, 0.5, 0.0});
  CHECK(shortr.hit[beam(0)] == 0);
  CHECK(shortr.ranges[beam(0)] == 4.0f);
}

TEST_CASE("a wall on the diagonal, hit at a cell corner", "[sim][lidar]") {
  auto g = test::open_grid(100, 100);
  g.set({35, 35}, Cell::occupied);
  // From the centre of cell (25, 25) the 45 degree beam runs through cell corners only.
  const Scan s = shoot(g, {5.1, 5.1, 0.0});
  CHECK(s.hit[beam(pi / 4)] == 1);
  CHECK(s.ranges[beam(pi / 4)] == Approx(1.9 * std::sqrt(2.0)).margin(1e-5));
}

TEST_CASE("a beam through a cell corner", "[sim][lidar]") {
  const Pose2 pose{5.1, 5.1, 0.0};  // centre of cell (25, 25)
  SECTION("both cells beside the corner block: stopped at the corner") {
    auto g = test::open_grid(100, 100);
    g.set({30, 29}, Cell::occupied);
    g.set({29, 30}, Cell::occupied);
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(pi / 4)] == 1);
    CHECK(s.ranges[beam(pi / 4)] == Approx(0.9 * std::sqrt(2.0)).margin(1e-5));
  }
  SECTION("one cell beside the corner: grazed, not a hit") {
    auto g = test::open_grid(100, 100);
    g.set({30, 29}, Cell::occupied);
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(pi / 4)] == 0);
    CHECK(s.ranges[beam(pi / 4)] == 16.0f);
  }
  SECTION("a staircase (8-connected) diagonal wall has no gap") {
    auto g = test::open_grid(100, 100);
    for (int k = 0; k <= 61; ++k) g.set({k, 61 - k}, Cell::occupied);
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(pi / 4)] == 1);
    CHECK(s.ranges[beam(pi / 4)] == Approx(1.1 * std::sqrt(2.0)).margin(1e-5));
  }
}

TEST_CASE("grazing beams along a wall face", "[sim][lidar]") {
  // The sensor sits exactly on the grid line y = 6.0 (between rows 29 and 30).
  const Pose2 pose{5.1, 6.0, 0.0};
  auto g = test::open_grid(100, 100);
  fill(g, 0, 29, 99, 29);  // a wall just below the line
  SECTION("a wall on one side only is grazed up to the border") {
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(0)] == 1);
    CHECK(s.ranges[beam(0)] == Approx(14.9).margin(1e-5));
    CHECK(s.ranges[beam(-pi)] == Approx(5.1).margin(1e-5));
    // A short block above the line alone is grazed too.
    fill(g, 0, 29, 99, 29, Cell::free);
    fill(g, 40, 30, 45, 30);
    const Scan t = shoot(g, pose);
    CHECK(t.ranges[beam(0)] == Approx(14.9).margin(1e-5));
  }
  SECTION("walls on both sides stop the beam") {
    fill(g, 40, 30, 45, 30);
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(0)] == 1);
    CHECK(s.ranges[beam(0)] == Approx(2.9).margin(1e-5));
  }
  SECTION("a diagonal pair meeting on the line stops the beam") {
    fill(g, 0, 29, 99, 29, Cell::free);
    g.set({39, 30}, Cell::occupied);
    g.set({40, 29}, Cell::occupied);
    const Scan s = shoot(g, pose);
    CHECK(s.hit[beam(0)] == 1);
    CHECK(s.ranges[beam(0)] == Approx(2.9).margin(1e-5));
  }
}

TEST_CASE("every beam stops at the map border", "[sim][lidar]") {
  const auto g = test::open_grid(50, 40);  // 10 m x 8 m, nothing inside
  const Pose2 pose{3.37, 2.71, 0.4};
  const Scan s = shoot(g, pose);
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    const double a = pose.theta + s.angles[i];
    const double dx = std::cos(a), dy = std::sin(a);
    double t = 1e9;
    if (dx > 1e-12) t = std::min(t, (10.0 - pose.x) / dx);
    if (dx < -1e-12) t = std::min(t, -pose.x / dx);
    if (dy > 1e-12) t = std::min(t, (8.0 - pose.y) / dy);
    if (dy < -1e-12) t = std::min(t, -pose.y / dy);
    INFO("beam " << i);
    CHECK(s.hit[i] == 1);
    CHECK(s.ranges[i] == Approx(t).margin(1e-4));
  }
  // An odd beam count (the traversal runs beams in pairs) covers every beam too.
  std::mt19937_64 rng(1);
  const Lidar seven(LidarParams{16.0, 360.0 / 7.0, 0.0});
  REQUIRE(seven.beam_count() == 7);
  const Scan s7 = seven.scan(g, pose, {}, rng);
  for (std::size_t i = 0; i < 7; ++i) {
    std::size_t j = 0;  // the same direction in the 720-beam scan, if there is one
    while (j < s.angles.size() && std::abs(s.angles[j] - s7.angles[i]) > 1e-6f) ++j;
    if (j < s.angles.size()) CHECK(s7.ranges[i] == s.ranges[j]);
    CHECK(s7.hit[i] == 1);
    CHECK(s7.ranges[i] < 10.0f);
  }
  // A sensor outside the map (or on a wall) is blind.
  const Scan out = shoot(g, {-1.0, 2.0, 0.0});
  CHECK(std::all_of(out.ranges.begin(), out.ranges.end(), [](float r) { return r == 0.0f; }));
  const Scan nan = shoot(g, {std::nan(""), 2.0, 0.0});
  CHECK(std::all_of(nan.hit.begin(), nan.hit.end(), [](auto h) { return h == 1; }));
  CHECK(std::all_of(nan.ranges.begin(), nan.ranges.end(), [](float r) { return r == 0.0f; }));
}

TEST_CASE("the traversal agrees with fine ray marching on random maps", "[sim][lidar]") {
  const auto g = test::random_grid(80, 80, 0.08, 42);
  std::mt19937_64 rng(7);
  auto u01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const Lidar lidar;
  const double step = 1e-3;
  int checked = 0;
  for (int k = 0; k < 30; ++k) {
    Pose2 pose{0.5 + 15.0 * u01(), 0.5 + 15.0 * u01(), 2.0 * pi * u01() - pi};
    if (g.at(pose.position()) != Cell::free) continue;
    std::mt19937_64 r2(0);
    const Scan s = lidar.scan(g, pose, {}, r2);
    for (std::size_t i = 0; i < s.ranges.size(); i += 23) {
      const double a = pose.theta + s.angles[i];
      const double dx = std::cos(a), dy = std::sin(a);
      const double r = s.ranges[i];
      INFO("pose " << pose.x << "," << pose.y << "," << pose.theta << " beam " << i);
      // Nothing blocking before the reported range ...
      bool clear = true;
      for (double t = 0.0; t < r - 1e-5; t += step)
        clear = clear && g.at(Point2{pose.x + t * dx, pose.y + t * dy}) == Cell::free;
      CHECK(clear);
      // ... and, for a return, a blocking cell right after it.
      if (s.hit[i]) {
        const double t = r + 1e-5;
        CHECK(g.at(Point2{pose.x + t * dx, pose.y + t * dy}) != Cell::free);
      } else {
        CHECK(r == 16.0f);
      }
      ++checked;
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("beams stop at dynamic discs", "[sim][lidar]") {
  auto g = test::open_grid(100, 100);
  fill(g, 60, 0, 60, 99);
  const std::vector<DynamicObstacle> obs{{{8.1, 10.1}, {0.0, 0.0}, 0.5},
                                         {{15.0, 10.1}, {0.0, 0.0}, 0.5}};  // behind the wall
  const Scan s = shoot(g, {5.1, 10.1, 0.0}, obs);
  CHECK(s.hit[beam(0)] == 1);
  CHECK(s.dynamic[beam(0)] == 1);
  CHECK(s.ranges[beam(0)] == Approx(2.5).margin(1e-5));
  // A beam that passes beside the disc sees the wall.
  CHECK(s.dynamic[beam(0.3)] == 0);
  CHECK(s.ranges[beam(0.3)] ==
        Approx(6.9 / std::cos(static_cast<double>(s.angles[beam(0.3)]))).margin(1e-4));
  // Tangent geometry: the disc spans +-asin(0.5 / 3) around the axis.
  const double edge = std::asin(0.5 / 3.0);
  for (std::size_t i = beam(-0.6); i <= beam(0.6); ++i) {
    const double a = s.angles[i];
    if (std::abs(a) < edge - 0.01) CHECK(s.dynamic[i] == 1);
    if (std::abs(a) > edge + 0.01) CHECK(s.dynamic[i] == 0);
  }
  // The disc behind the wall is never seen.
  const Scan t = shoot(g, {5.1, 10.1, 0.0}, std::span(obs).subspan(1));
  CHECK(std::none_of(t.dynamic.begin(), t.dynamic.end(), [](auto d) { return d != 0; }));
  // Inside a disc: blind.
  const std::vector<DynamicObstacle> on_me{{{5.2, 10.1}, {0.0, 0.0}, 0.3}};
  const Scan u = shoot(g, {5.1, 10.1, 0.0}, on_me);
  CHECK(std::all_of(u.ranges.begin(), u.ranges.end(), [](float r) { return r == 0.0f; }));
}

TEST_CASE("range noise is seeded and unbiased", "[sim][lidar]") {
  const auto g = test::open_grid(100, 100);
  const Pose2 pose{10.05, 9.93, 0.1};
  const Lidar exact;
  const Lidar noisy(LidarParams{16.0, 0.5, 0.05});
  std::mt19937_64 r0(5);
  const Scan truth = exact.scan(g, pose, {}, r0);
  CHECK(r0 == std::mt19937_64(5));  // no noise: the generator is untouched

  std::mt19937_64 a(11), b(11), c(12);
  const Scan sa = noisy.scan(g, pose, {}, a);
  const Scan sb = noisy.scan(g, pose, {}, b);
  const Scan sc = noisy.scan(g, pose, {}, c);
  CHECK(sa.ranges == sb.ranges);
  CHECK(sa.ranges != sc.ranges);
  std::mt19937_64 expect(11);
  expect.discard(720);  // 2 * ceil(720 / 2) draws per scan, whatever was hit
  CHECK(a == expect);

  // Over many beams the error has zero mean and the configured spread.
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  std::mt19937_64 rng(99);
  Scan s;
  for (int k = 0; k < 20; ++k) {
    noisy.scan_into(g, pose, {}, rng, s);
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      if (!truth.hit[i]) continue;
      const double e = static_cast<double>(s.ranges[i]) - static_cast<double>(truth.ranges[i]);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  REQUIRE(n > 10000);
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  CHECK(std::abs(mean) < 4.0 * 0.05 / std::sqrt(static_cast<double>(n)));
  CHECK(sd == Approx(0.05).epsilon(0.05));
}

TEST_CASE("beams that hit nothing are not noised", "[sim][lidar]") {
  const auto g = test::open_grid(400, 400);  // 80 m: nothing within 16 m
  std::mt19937_64 rng(3);
  const Scan s = Lidar(LidarParams{16.0, 0.5, 0.1}).scan(g, {40.0, 40.0, 0.0}, {}, rng);
  for (std::size_t i = 0; i < s.ranges.size(); ++i) {
    CHECK(s.hit[i] == 0);
    CHECK(s.ranges[i] == 16.0f);
  }
}

TEST_CASE("scan_into reuses the caller's scan", "[sim][lidar]") {
  const auto g = test::random_grid(60, 60, 0.05, 3);
  const Lidar lidar;
  std::mt19937_64 r1(1), r2(1);
  Scan reused;
  lidar.scan_into(g, {6.1, 6.1, 0.2}, {}, r1, reused);
  const float* data = reused.ranges.data();
  lidar.scan_into(g, {5.1, 6.3, -0.2}, {}, r1, reused);
  CHECK(reused.ranges.data() == data);
  const Scan fresh = lidar.scan(g, {5.1, 6.3, -0.2}, {}, r2);
  CHECK(fresh.ranges == reused.ranges);
  CHECK(fresh.hit == reused.hit);
}

TEST_CASE("laser_ranges: the range where a beam hit, +inf where it did not", "[sim][lidar]") {
  Scan s;
  s.ranges = {1.5f, 16.0f, 0.0f, 3.25f};
  s.hit = {1, 0, 1, 0};
  std::vector<float> out = {7.0f};  // overwritten and resized
  laser_ranges(s, out);
  REQUIRE(out.size() == 4);
  CHECK(out[0] == 1.5f);
  CHECK(std::isinf(out[1]));
  CHECK(out[1] > 0.0f);
  CHECK(out[2] == 0.0f);
  CHECK(std::isinf(out[3]));
  CHECK(laser_ranges(s) == out);
  CHECK(laser_ranges(Scan{}).empty());
}
