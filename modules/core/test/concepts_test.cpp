#include <catch2/catch.hpp>

#include "pegnav/core/runtime.hpp"

using namespace pegnav;

namespace {

struct Policy {
  using concept_tag = frontier_policy_tag;
  using Params = NoParams;
  explicit Policy(const Params&) {}
  Result<std::size_t> select(const PolicyInput& in, const PolicyContext&) {
    return in.action_indices.size() - 1;
  }
  void reset(std::uint64_t s) { seed = s; }
  std::uint64_t seed = 0;
};

struct Untagged {  // same shape, but never opted in
  using Params = NoParams;
  explicit Untagged(const Params&) {}
  Result<std::size_t> select(const PolicyInput&, const PolicyContext&) { return std::size_t{0}; }
  void reset(std::uint64_t) {}
};

struct Throws {
  using concept_tag = frontier_policy_tag;
  using Params = NoParams;
  explicit Throws(const Params&) {}
  Result<std::size_t> select(const PolicyInput&, const PolicyContext&) {
    throw std::runtime_error("boom");
  }
  void reset(std::uint64_t) {}
};

struct Source {
  using concept_tag = map_source_tag;
  using Params = NoParams;
  explicit Source(const Params&) {}
  Result<Scenario> load(const EpisodeRequest&) { return Scenario{}; }
};

struct Extractor {
  using concept_tag = graph_extractor_tag;
  using Params = NoParams;
  explicit Extractor(const Params&) {}
  Result<PolicyInput> extract(const NavState&) { return PolicyInput{}; }
  void reset() {}
};

struct Controller {
  using concept_tag = motion_controller_tag;
  using Params = NoParams;
  explicit Controller(const Params&) {}
  Result<void> set_path(std::span<const Point2>) { return ok(); }
  Result<ControlOutput> compute(const ControlInput&) { return ControlOutput{}; }
  void reset() {}
};

PolicyInput two_actions() {
  PolicyInput in;
  in.positions = {{0, 0}, {1, 0}, {2, 0}};
  in.vertices = {0, 1, 2};
  in.features = FeatureMatrix::Zero(3, feature::count);
  in.robot_index = 0;
  in.action_indices = {1, 2};
  return in;
}

}  // namespace

TEST_CASE("models satisfy their concept, and only theirs", "[core][concepts]") {
  STATIC_REQUIRE(FrontierPolicy<Policy>);
  STATIC_REQUIRE_FALSE(FrontierPolicy<Untagged>);
  STATIC_REQUIRE(MapSource<Source>);
  STATIC_REQUIRE_FALSE(FrontierPolicy<Source>);
  STATIC_REQUIRE(GraphExtractor<Extractor>);
  STATIC_REQUIRE(MotionController<Controller>);
  STATIC_REQUIRE_FALSE(MotionController<Extractor>);
  STATIC_REQUIRE(kind_of<Policy>() == PluginKind::frontier_policy);
  STATIC_REQUIRE(kind_of<Source>() == PluginKind::map_source);
  STATIC_REQUIRE(kind_of<Extractor>() == PluginKind::graph_extractor);
  STATIC_REQUIRE(kind_of<Controller>() == PluginKind::motion_controller);
  STATIC_REQUIRE(std::is_base_of_v<FrontierPolicyInterface, FrontierPolicyAdapter<Policy>>);
}

TEST_CASE("the adapter forwards to the model", "[core][concepts]") {
  auto rt = make_runtime<Policy>(ParamBlock{});
  REQUIRE(rt);
  FrontierPolicyInterface& p = **rt;
  REQUIRE(p.reset(7));
  NavState state;
  auto r = p.select(two_actions(), PolicyContext{&state, nullptr});
  REQUIRE(r);
  CHECK(*r == 1);
  CHECK(static_cast<FrontierPolicyAdapter<Policy>&>(p).get().seed == 7);
}

TEST_CASE("the adapter turns exceptions and bad indices into errors", "[core][concepts]") {
  auto rt = make_runtime<Throws>(ParamBlock{});
  REQUIRE(rt);
  auto r = (*rt)->select(two_actions(), PolicyContext{});
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::internal);
  CHECK_THAT(r.error().message, Catch::Contains("boom"));

  auto empty = make_runtime<Policy>(ParamBlock{});
  PolicyInput none = two_actions();
  none.action_indices.clear();
  auto e = (*empty)->select(none, PolicyContext{});
  REQUIRE_FALSE(e);
  CHECK_THAT(e.error().message, Catch::Contains("no action"));
}

TEST_CASE("all four adapters construct through make_runtime", "[core][concepts]") {
  CHECK(make_runtime<Source>(ParamBlock{}));
  CHECK(make_runtime<Extractor>(ParamBlock{}));
  CHECK(make_runtime<Controller>(ParamBlock{}));
  ParamBlock extra;
  extra.path = "navigator.map_source";
  extra.values["size"] = ParamValue{"3", "a.yaml", 4};
  auto r = make_runtime<Source>(extra);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("a.yaml:4") && Catch::Contains("unknown key"));
}
