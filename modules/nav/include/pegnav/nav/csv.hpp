#pragma once
/// RFC 4180 fields for every CSV pegnav writes (episodes.csv, curves.csv, `pegnav maps stats
/// --csv`): a field holding a comma, a double quote or a line break is written in double
/// quotes with its quotes doubled, and read back to the same text.

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pegnav::csv {

/// `text` as one field: unchanged, or quoted when it must be.
std::string field(std::string_view text);

/// What `next_record` found.
enum class Read {
  record,      ///< `fields` holds one record; `pos` is past its line end
  unfinished,  ///< the text ends inside the record (e.g. an append cut short): `pos` unchanged
  bad_quote,   ///< a quote inside an unquoted field, or text after a closing quote
};

/// Splits the record starting at `pos` into `fields`. A line end is "\n" or "\r\n"; inside
/// quotes it belongs to the field.
Read next_record(std::string_view text, std::size_t& pos, std::vector<std::string>& fields);

/// Reads a whole field as a number (`std::from_chars`: no sign for unsigned types, no spaces,
/// no trailing text); false, `v` unspecified, when it is not one.
template <class T>
bool number(std::string_view s, T& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && p == s.data() + s.size() && !s.empty();
}

}  // namespace pegnav::csv
