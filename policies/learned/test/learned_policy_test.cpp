// The learned plugin type: selection modes, seeding, and refusals at creation.
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "random_graphs.hpp"
#include "learned/learned_policy.hpp"
#include "learned/network.hpp"
#include "pegnav/core/runtime.hpp"

// After the torch headers: glog (through LibTorch) defines a CHECK of its own.
#include <catch2/catch.hpp>

using namespace pegnav;
using namespace pegnav::policies;
namespace fs = std::filesystem;

namespace {
struct Weights {
  fs::path dir = fs::temp_directory_path() / ("pegnav_lp_" + std::to_string(::getpid()));
  std::string file = (dir / "w.pt").string();
  Weights() {
    fs::create_directories(dir);
    torch::manual_seed(4);
    learned::NetworkConfig c;
    c.embedding = 16;
    c.heads = 2;
    REQUIRE(learned::save_actor(learned::Actor(c), file).ok());
  }
  ~Weights() { fs::remove_all(dir); }
};
ParamBlock block(const std::string& weights, const std::string& selection = "greedy") {
  ParamBlock b;
  b.path = "navigator.frontier_policy";
  b.plugin = "learned";
  b.values["weights"] = ParamValue{weights, "", 0};
  b.values["selection"] = ParamValue{selection, "", 0};
  return b;
}
}  // namespace

TEST_CASE("learned policy: greedy picks the most probable frontier", "[learned][policy]") {
  Weights w;
  LearnedPolicy::Params p;
  p.weights = w.file;
  LearnedPolicy policy(p);
  const PolicyInput g = learned::test::random_graph(8, 5, 11);
  const auto probs = policy.probabilities(g);
  REQUIRE(probs.size() == 5);
  double sum = 0;
  for (double q : probs) sum += q;
  CHECK(sum == Approx(1.0).margin(1e-5));
  const auto best = std::max_element(probs.begin(), probs.end()) - probs.begin();
  CHECK(policy.select(g, {}).value() == static_cast<std::size_t>(best));
}

TEST_CASE("learned policy: stochastic selection is seeded by reset", "[learned][policy]") {
  Weights w;
  LearnedPolicy::Params p;
  p.weights = w.file;
  p.selection = "stochastic";
  LearnedPolicy a(p), b(p);
  const PolicyInput g = learned::test::random_graph(6, 6, 12);
  a.reset(5);
  b.reset(5);
  std::vector<std::size_t> sa, sb;
  for (int i = 0; i < 40; ++i) {
    sa.push_back(a.select(g, {}).value());
    sb.push_back(b.select(g, {}).value());
  }
  CHECK(sa == sb);
  CHECK(std::set<std::size_t>(sa.begin(), sa.end()).size() > 1);
}

TEST_CASE("learned policy: bad weights are refused with invalid_input", "[learned][policy]") {
  Weights w;
  auto missing = make_runtime<LearnedPolicy>(block((w.dir / "nope.pt").string()));
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == Errc::invalid_input);
  CHECK_THAT(missing.error().message, Catch::Contains("nope.pt") && Catch::Contains("does not exist"));
  std::ofstream(w.dir / "junk.pt") << "not weights";
  auto junk = make_runtime<LearnedPolicy>(block((w.dir / "junk.pt").string()));
  REQUIRE_FALSE(junk.ok());
  CHECK(junk.error().code == Errc::invalid_input);
  CHECK_THAT(junk.error().message, Catch::Contains("junk.pt"));
  auto fine = make_runtime<LearnedPolicy>(block(w.file, "stochastic"));
  CHECK(fine.ok());
}

TEST_CASE("learned policy: the shipped model lives next to the plugin folder",
          "[learned][policy]") {
  CHECK(shipped_weights_path("/opt/pegnav/lib/pegnav/plugins/pegnav_learned.so") ==
        "/opt/pegnav/lib/pegnav/models/learned.pt");
  CHECK(shipped_weights_path("/opt/pegnav/lib/pegnav/plugins/pegnav_learned.so",
                             "learned_paper_inputs") ==
        "/opt/pegnav/lib/pegnav/models/learned_paper_inputs.pt");
  CHECK(shipped_weights_path("/opt/pegnav/lib/libpegnav_learned.so.1", "learned_subgoal") ==
        "/opt/pegnav/lib/pegnav/models/learned_subgoal.pt");
  CHECK(shipped_weights_path("/opt/pegnav/lib/pegnav/backends/pegnav_learned.so") ==
        "/opt/pegnav/lib/pegnav/models/learned.pt");
}

TEST_CASE("learned policy: a shipped model is named, not a path, and a missing one is refused",
          "[learned][policy]") {
  auto named = [](const std::string& model) {
    ParamBlock b = block("");
    b.values.erase("weights");
    b.values["model"] = ParamValue{model, "", 0};
    return make_runtime<LearnedPolicy>(b);
  };
  auto path = named("../../etc/x");
  REQUIRE_FALSE(path);
  CHECK_THAT(path.error().message, Catch::Contains("model '../../etc/x': not a shipped model"));
  auto missing = named("no_such_model");
  REQUIRE_FALSE(missing);
  CHECK_THAT(missing.error().message, Catch::Contains("no shipped model 'no_such_model'"));
}
