// Navigator configurations (config/config.hpp: load_navigator_config): the input is the
// config file, the base it may extend (written as base.yaml) and `--set` overrides, separated
// by NUL bytes. A config that loads must print (to_yaml) as a config that loads the same.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "pegnav/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  const auto parts = fuzz::split(data, size, 8);
  const auto file = fuzz::scratch() / "navigator.yaml";
  fuzz::write_file(file, parts[0]);
  fuzz::write_file(fuzz::scratch() / "base.yaml", parts.size() > 1 ? parts[1] : "");
  std::vector<std::string> overrides;
  for (std::size_t i = 2; i < parts.size(); ++i) overrides.emplace_back(parts[i]);
  auto cfg = load_navigator_config(file, overrides);
  if (!cfg) {
    // The error names the config or its base (both in the scratch folder), or, for what an
    // override wrote, "command line (--set)" or the --set text.
    const std::string& m = cfg.error().message;
    if (m.find("--set") == std::string::npos) fuzz::check_names(m, fuzz::scratch());
    return 0;
  }
  const std::string printed = to_yaml(*cfg);
  auto again = parse_navigator_config(printed, file.string());
  fuzz::check(bool(again), "the printed config loads", again ? printed : again.error().message);
  fuzz::check(to_yaml(*again) == printed, "the printed config prints the same", printed);
  return 0;
}
