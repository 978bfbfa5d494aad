#include "pegnav/nav/csv.hpp"

namespace pegnav::csv {

std::string field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

Read next_record(std::string_view text, std::size_t& pos, std::vector<std::string>& fields) {
  fields.assign(1, {});
  bool in_quotes = false, after_quote = false, bad = false;
  for (std::size_t i = pos; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c != '"') {
        fields.back() += c;
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        in_quotes = false;
        after_quote = true;
      }
      continue;
    }
    if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
      pos = i + (c == '\r' ? 2 : 1);
      return bad ? Read::bad_quote : Read::record;
    }
    if (c == ',') {
      fields.emplace_back();
      after_quote = false;
    } else if (c == '"' && fields.back().empty() && !after_quote) {
      in_quotes = true;
    } else if (after_quote || c == '"') {
      bad = true;  // reported once the record is complete: a torn line is told apart first
    } else {
      fields.back() += c;
    }
  }
  return Read::unfinished;
}

}  // namespace pegnav::csv
