// episodes.csv as `pegnav eval --resume` reads it back (nav/eval.hpp: parse_episodes_csv):
// any bytes. A refused file's message names the line; what is read accounts for the whole text
// (complete lines, then at most a torn last one); the complete part reads again to the same
// rows; and rows of a file with the status columns print (episodes_csv_row) as lines that read
// back and print the same.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.hpp"
#include "pegnav/nav/eval.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pegnav;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = parse_episodes_csv(text);
  if (!parsed) {
    const std::string& m = parsed.error().message;
    fuzz::check(m.starts_with("line "), "a refused episodes.csv names the line", m);
    return 0;
  }
  fuzz::check(parsed->complete_bytes <= size, "complete_bytes lies inside the text");
  fuzz::check(parsed->torn || parsed->complete_bytes == size,
              "a file that is not torn is read to its end");
  const std::string_view complete = text.substr(0, parsed->complete_bytes);
  auto again = parse_episodes_csv(complete);
  fuzz::check(again && !again->torn && again->rows.size() == parsed->rows.size(),
              "the complete lines read again to the same rows",
              again ? std::string(complete) : again.error().message);

  // Rows of a file with status and reason print as lines that read back and print the same.
  const std::string header = std::string(episodes_csv_header) + "," +
                             episodes_csv_status_columns + "\n";
  if (parsed->rows.empty() || !text.starts_with(header)) return 0;
  std::string printed = header;
  for (const EpisodeResult& r : parsed->rows) printed += episodes_csv_row(r);
  auto reread = parse_episodes_csv(printed);
  fuzz::check(reread && !reread->torn && reread->rows.size() == parsed->rows.size(),
              "printed rows read back", reread ? printed : reread.error().message);
  std::string reprinted = header;
  for (const EpisodeResult& r : reread->rows) reprinted += episodes_csv_row(r);
  fuzz::check(reprinted == printed, "printed rows print the same", printed + "\n--\n" + reprinted);
  return 0;
}
