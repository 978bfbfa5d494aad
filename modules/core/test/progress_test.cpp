#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "pegnav/core/progress.hpp"

using pegnav::ProgressBar;

namespace {

/// What the bar wrote into a temporary file.
struct Capture {
  std::FILE* f = std::tmpfile();
  ~Capture() { std::fclose(f); }
  std::string text() const {
    std::fflush(f);
    std::string s;
    std::rewind(f);
    for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
    return s;
  }
};

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("off a terminal the bar writes a line at every tenth and at milestones",
          "[progress]") {
  Capture c;
  {
    ProgressBar bar(100, "episodes", true, c.f, false);
    for (int i = 0; i < 100; ++i) bar.advance("success 1.00");
    bar.update(100, "done", true);
  }
  const auto s = c.text();
  CHECK(count(s, "\n") == 11);  // ten tenths and the milestone
  CHECK(count(s, "\r") == 0);
  CHECK(s.find("[###############               ] 50/100 episodes  success 1.00\n") !=
        std::string::npos);
  CHECK(s.find("100/100 episodes  done\n") != std::string::npos);
}

TEST_CASE("on a terminal the bar is redrawn in place and messages go above it", "[progress]") {
  Capture c;
  {
    ProgressBar bar(4, "episodes", true, c.f, true);
    bar.advance("a");
    bar.message("held-back evaluation: SPL 0.9");
    bar.advance("b");
  }  // the destructor ends the line
  const auto s = c.text();
  CHECK(count(s, "\r") == 3);  // two updates and the redraw after the message
  CHECK(s.find("1/4 episodes  a\x1b[K\nheld-back evaluation: SPL 0.9\n\r") != std::string::npos);
  CHECK(s.substr(s.size() - 1) == "\n");
  CHECK(count(s, "2/4 episodes  b") == 1);
}

TEST_CASE("a disabled bar or one with nothing to count stays harmless", "[progress]") {
  Capture c;
  {
    ProgressBar off(10, "episodes", false, c.f, true);
    off.advance("x");
    off.message("nothing");
    CHECK(off.done() == 1);
  }
  CHECK(c.text().empty());
  Capture z;
  {
    ProgressBar empty(0, "episodes", true, z.f, false);
    empty.update(0, "", true);
  }
  CHECK(z.text() == "[                              ] 0/0 episodes\n");
}
