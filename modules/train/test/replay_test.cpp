// The replay buffer: ring order, and the file `pegnav train` checkpoints it to (round trip,
// shared graphs stored once, corrupt files refused with the file named).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "pegnav/train/replay.hpp"

using namespace pegnav;
using namespace pegnav::train;
namespace fs = std::filesystem;

namespace {

/// Robot node 0 and `frontiers` action nodes joined to it; `tag` marks the graph.
std::shared_ptr<PolicyInput> graph(int frontiers, float tag) {
  auto in = std::make_shared<PolicyInput>();
  const int n = frontiers + 1;
  in->features = FeatureMatrix::Zero(n, feature::count);
  in->features(0, feature::category) = 1.0f;
  in->features(0, feature::goal_distance) = tag;
  for (int i = 1; i < n; ++i) {
    in->features(i, feature::category) = -1.0f / 3.0f;
    in->edges.push_back({0, i});
    in->action_indices.push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    in->positions.push_back({0.5 * i, tag});
    in->vertices.push_back(static_cast<RoadmapVertex>(10 + i));
  }
  in->robot_index = 0;
  return in;
}

/// One episode of `n` decisions: transition i goes from graph i to graph i + 1.
std::vector<Transition> episode(int n, float tag0) {
  std::vector<std::shared_ptr<PolicyInput>> g;
  for (int i = 0; i <= n; ++i) g.push_back(graph(2 + i % 3, tag0 + 0.01f * i));
  std::vector<Transition> out;
  for (int i = 0; i < n; ++i) {
    Transition t;
    t.state = g[static_cast<std::size_t>(i)];
    t.action = static_cast<std::size_t>(i % 2);
    t.reward = -0.05 * i;
    t.done = i + 1 == n;
    if (!t.done) t.next = g[static_cast<std::size_t>(i + 1)];
    if (i % 2 == 1)  // every other one carries oracle costs, one per action
      for (std::size_t a = 0; a < t.state->action_count(); ++a)
        t.oracle_cost.push_back(a == 0 ? std::numeric_limits<float>::infinity() : 3.5f * a + tag0);
    out.push_back(t);
  }
  return out;
}

struct TempFile {
  fs::path path = fs::temp_directory_path() /
                  ("pegnav_replay_" + std::to_string(::getpid()) + ".bin");
  ~TempFile() { fs::remove(path); }
};

bool same(const PolicyInput& a, const PolicyInput& b) {
  return a.features == b.features && a.positions == b.positions && a.vertices == b.vertices &&
         a.edges == b.edges && a.robot_index == b.robot_index &&
         a.action_indices == b.action_indices;
}

}  // namespace

TEST_CASE("replay keeps the newest transitions, oldest first", "[train][replay]") {
  ReplayBuffer r(4);
  for (auto& t : episode(6, 0.0f)) r.push(t);
  REQUIRE(r.size() == 4);
  const auto order = r.in_order();
  for (std::size_t i = 0; i < 4; ++i) CHECK(order[i]->reward == Approx(-0.05 * (i + 2)));
}

TEST_CASE("replay files round-trip, sharing graphs", "[train][replay]") {
  TempFile f;
  ReplayBuffer r(5);
  for (auto& t : episode(4, 0.1f)) r.push(t);
  for (auto& t : episode(3, 0.5f)) r.push(t);  // wraps: 7 pushed into 5
  REQUIRE(r.save(f.path).ok());
  CHECK_FALSE(fs::exists(f.path.string() + ".tmp"));

  auto back = ReplayBuffer::load(f.path, 5);
  REQUIRE(back.ok());
  REQUIRE(back->size() == 5);
  const auto a = r.in_order(), b = back->in_order();
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("transition " << i);
    CHECK(same(*a[i]->state, *b[i]->state));
    CHECK(a[i]->action == b[i]->action);
    CHECK(a[i]->reward == b[i]->reward);
    CHECK(a[i]->done == b[i]->done);
    CHECK(a[i]->oracle_cost == b[i]->oracle_cost);
    REQUIRE(bool(a[i]->next) == bool(b[i]->next));
    if (a[i]->next) CHECK(same(*a[i]->next, *b[i]->next));
  }
  // A graph that is the next state of one transition and the state of the following one is
  // one object again after loading.
  CHECK(b[0]->next.get() == b[1]->state.get());

  // A smaller capacity keeps the newest ones.
  auto small = ReplayBuffer::load(f.path, 2);
  REQUIRE(small.ok());
  REQUIRE(small->size() == 2);
  CHECK(small->in_order()[1]->reward == a[4]->reward);
}

TEST_CASE("transitions encode to the replay file's bytes and back (pegnav train --mpi)",
          "[train][replay]") {
  TempFile f;
  const auto ts = episode(4, 0.3f);
  ReplayBuffer r(8);
  for (const auto& t : ts) r.push(t);
  REQUIRE(r.save(f.path).ok());
  const auto bytes = encode_transitions(r.in_order());
  std::ifstream in(f.path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes == file);

  auto back = decode_transitions(bytes);
  REQUIRE(back.ok());
  REQUIRE(back->size() == ts.size());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    CHECK(same(*ts[i].state, *(*back)[i].state));
    CHECK(ts[i].reward == (*back)[i].reward);
  }
  CHECK((*back)[0].next.get() == (*back)[1].state.get());
  CHECK(decode_transitions(encode_transitions({})).ok());
  auto torn = decode_transitions(bytes.substr(0, bytes.size() - 3));
  REQUIRE_FALSE(torn.ok());
  CHECK_THAT(torn.error().message, Catch::Contains("truncated in transition 3"));
}

TEST_CASE("replay files of version 1 (without oracle costs) still load", "[train][replay]") {
  TempFile f;
  ReplayBuffer r(8);
  for (auto t : episode(3, 0.3f)) {
    t.oracle_cost.clear();
    r.push(t);
  }
  REQUIRE(r.save(f.path).ok());
  std::string v2;
  {
    std::ifstream in(f.path, std::ios::binary);
    v2.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Version 1: the other magic, and each 41-byte transition without its 8-byte cost count.
  const std::size_t tail = v2.size() - 3 * 41;
  std::string v1 = "PGNVRPL1" + v2.substr(8, tail - 8);
  for (std::size_t i = 0; i < 3; ++i) v1 += v2.substr(tail + 41 * i, 33);
  std::ofstream(f.path, std::ios::binary | std::ios::trunc) << v1;
  auto back = ReplayBuffer::load(f.path, 8);
  REQUIRE(back.ok());
  REQUIRE(back->size() == 3);
  const auto a = r.in_order(), b = back->in_order();
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(same(*a[i]->state, *b[i]->state));
    CHECK(a[i]->reward == b[i]->reward);
    CHECK(b[i]->oracle_cost.empty());
  }
}

TEST_CASE("empty arrays in a replay file read without touching a null pointer",
          "[train][replay]") {
  // Found by tests/fuzz/fuzz_replay: reading a zero-length array (no oracle costs, no graphs)
  // passed the empty vector's null data() to memcpy, undefined behaviour UBSan reports.
  TempFile f;
  REQUIRE(ReplayBuffer(4).save(f.path).ok());
  auto empty = ReplayBuffer::load(f.path, 4);
  REQUIRE(empty.ok());
  CHECK(empty->size() == 0);

  ReplayBuffer r(4);
  for (auto& t : episode(1, 0.4f)) r.push(t);  // one transition, no oracle costs
  REQUIRE(r.in_order()[0]->oracle_cost.empty());
  REQUIRE(r.save(f.path).ok());
  auto back = ReplayBuffer::load(f.path, 4);
  REQUIRE(back.ok());
  REQUIRE(back->size() == 1);
  CHECK(back->in_order()[0]->oracle_cost.empty());
}

TEST_CASE("corrupt replay files are refused with the file named", "[train][replay]") {
  TempFile f;
  ReplayBuffer r(8);
  for (auto& t : episode(3, 0.2f)) r.push(t);
  REQUIRE(r.save(f.path).ok());
  std::string bytes;
  {
    std::ifstream in(f.path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto refused = [&](const std::string& content, const std::string& why) {
    std::ofstream(f.path, std::ios::binary | std::ios::trunc) << content;
    auto back = ReplayBuffer::load(f.path, 8);
    REQUIRE_FALSE(back.ok());
    CHECK(back.error().code == Errc::invalid_input);
    CHECK_THAT(back.error().message, Catch::Contains(f.path.string()) && Catch::Contains(why));
  };
  SECTION("wrong magic") { refused("not a replay buffer at all", "wrong magic"); }
  SECTION("truncated") {
    for (std::size_t cut : {bytes.size() / 3, bytes.size() - 1})
      refused(bytes.substr(0, cut), "truncated");
  }
  SECTION("trailing bytes") { refused(bytes + "x", "trailing bytes"); }
  SECTION("a graph count larger than the file") {
    std::string b = bytes;
    b[8 + 7] = '\x7f';  // the high byte of the graph count
    refused(b, "not a usable replay buffer");
  }
  SECTION("an action outside the state's actions") {
    std::string b = bytes;
    // The transitions follow the graphs: 41 bytes each (state, action, reward, done, next,
    // cost count) plus 4 per oracle cost; the second of the three carries 3 of them (its
    // state has 2 + 1 % 3 frontiers). The action is the 8 bytes after the state id.
    const std::size_t first = b.size() - 3 * (8 + 8 + 8 + 1 + 8 + 8) - 3 * 4;
    b[first + 8] = '\x09';
    refused(b, "action out of range");
  }
  SECTION("oracle costs that do not match the actions") {
    std::string b = bytes;
    // The second transition's cost count (3) sits 8 bytes before its 3 floats, which end 41
    // bytes before the file does.
    const std::size_t count = b.size() - 41 - 3 * 4 - 8;
    REQUIRE(b[count] == '\x03');
    b[count] = '\x02';
    b.erase(count + 8, 4);
    refused(b, "oracle costs do not match the actions");
  }
  SECTION("a missing file") {
    fs::remove(f.path);
    auto back = ReplayBuffer::load(f.path, 8);
    REQUIRE_FALSE(back.ok());
    CHECK(back.error().code == Errc::io);
  }
}
