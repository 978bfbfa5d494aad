// Runs the built `pegnav maps ...` (PEGNAV_CLI_EXE) as a user would.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "pegnav/mapgen/generator.hpp"
#include "pegnav/world/map_io.hpp"

using namespace pegnav;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("pegnav_mapgen_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// Exit status of `pegnav <args>`, with stdout and stderr captured in `out`.
int run(const std::string& args, const fs::path& out) {
  const std::string cmd =
      std::string("\"") + PEGNAV_CLI_EXE + "\" " + args + " >\"" + out.string() + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("pegnav maps generate writes the same bytes for the same seed", "[mapgen][cli]") {
  const fs::path a = temp_dir("a"), b = temp_dir("b"), log = temp_dir("log");
  REQUIRE(run("maps generate --difficulty medium --count 2 --seed 5 --out " + a.string(), log) ==
          0);
  REQUIRE(run("maps generate --difficulty medium --count 2 --seed 5 --out " + b.string(), log) ==
          0);
  for (const char* name : {"medium_000005.png", "medium_000006.png"}) {
    INFO(name);
    REQUIRE(fs::exists(a / name));
    REQUIRE(fs::exists(b / name));
    CHECK(bytes(a / name) == bytes(b / name));
  }
  CHECK(std::distance(fs::directory_iterator(a), fs::directory_iterator()) == 2);
  // Map i is the generator's map for seed S + i.
  auto loaded = load_dungeon_png(a / "medium_000006.png");
  auto made = generate_dungeon(Difficulty::medium, 6);
  REQUIRE(loaded);
  REQUIRE(made);
  CHECK(loaded->ground_truth.cells() == made->ground_truth.cells());
  CHECK(bytes(a / "medium_000005.png") != bytes(a / "medium_000006.png"));
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove(log);
}

TEST_CASE("pegnav maps generate: sizes and bad input", "[mapgen][cli]") {
  const fs::path a = temp_dir("size"), log = temp_dir("log2");
  REQUIRE(run("maps generate --difficulty easy --count 1 --out " + a.string() +
                  " --width 320 --height 256",
              log) == 0);
  auto loaded = load_dungeon_png(a / "easy_000000.png");
  REQUIRE(loaded);
  CHECK(loaded->ground_truth.width() == 320);
  CHECK(loaded->ground_truth.height() == 256);
  // An output "directory" below a regular file cannot be created: exit 2, naming it.
  const fs::path blocker = a / "file";
  std::ofstream(blocker) << "x";
  const std::string bad = (blocker / "sub").string();
  CHECK(run("maps generate --difficulty easy --count 1 --out " + bad, log) == 2);
  CHECK_THAT(bytes(log), Catch::Contains(bad));
  CHECK(run("maps generate --difficulty hard --count 1 --out " + a.string(), log) == 2);
  CHECK(run("maps generate --difficulty easy --count 0 --out " + a.string(), log) == 2);
  CHECK(run("maps generate --difficulty easy --count 1 --width 50 --out " + a.string(), log) == 2);
  CHECK_THAT(bytes(log), Catch::Contains("width"));
  fs::remove_all(a);
  fs::remove(log);
}

TEST_CASE("pegnav maps stats summarises generated maps and folders", "[mapgen][cli]") {
  const fs::path dir = temp_dir("stats"), log = temp_dir("log3");
  REQUIRE(run("maps generate --difficulty complex --count 2 --seed 9 --out " + dir.string(), log) ==
          0);
  REQUIRE(run("maps stats --maps " + dir.string() + " --summary-csv", log) == 0);
  const std::string folder = bytes(log);
  CHECK_THAT(folder, Catch::Contains("free_fraction") && Catch::Contains("dead_ends") &&
                         Catch::Contains(",2,"));
  // The PNGs carry their goals, so the folder and the generator agree exactly.
  REQUIRE(run("maps stats --difficulty complex --count 2 --seed 9 --summary-csv", log) == 0);
  const std::string generated = bytes(log);
  auto without_source = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string line, out;
    std::getline(in, line);  // header
    while (std::getline(in, line)) out += line.substr(line.find(',')) + "\n";
    return out;
  };
  CHECK(without_source(folder) == without_source(generated));
  CHECK(run("maps stats", log) == 2);
  CHECK(run("maps stats --maps " + dir.string() + " --difficulty easy --count 1", log) == 2);
  fs::remove_all(dir);
  fs::remove(log);
}

TEST_CASE("pegnav maps stats quotes a map or folder name holding a comma or a quote",
          "[mapgen][cli][csv]") {
  const fs::path root = temp_dir("quoted"), log = temp_dir("log4");
  const fs::path dir = root / "maps, \"round 2\"";
  REQUIRE(run("maps generate --difficulty easy --count 1 --seed 3 --out '" + dir.string() + "'",
              log) == 0);
  fs::path png;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") png = e.path();
  REQUIRE_FALSE(png.empty());
  fs::rename(png, dir / "a,b \"c\".png");
  const fs::path csv = root / "per_map.csv";
  REQUIRE(run("maps stats --maps '" + dir.string() + "' --csv '" + csv.string() +
                  "' --summary-csv",
              log) == 0);
  const std::string per_map = bytes(csv);
  CHECK_THAT(per_map, Catch::Contains("\n\"a,b \"\"c\"\".png\",0."));
  const std::string summary = bytes(log);
  std::string quoted_dir = "\n\"";  // (built in steps: GCC 12's -Wrestrict false alarm)
  quoted_dir += root.string();
  quoted_dir += "/maps, \"\"round 2\"\"\",1,free_fraction,";
  CHECK_THAT(summary, Catch::Contains(quoted_dir));
  fs::remove_all(root);
  fs::remove(log);
}
