#pragma once
/// Result files that a kill cannot leave half written.

#include <filesystem>
#include <string_view>

#include "pegnav/core/result.hpp"

namespace pegnav::files {

/// Writes `text` to `file.tmp` beside it, then renames it over `file` (atomic on POSIX): a
/// reader, or a process killed meanwhile, sees the old file or the new one, never a mix.
Result<void> write_atomically(const std::filesystem::path& file, std::string_view text);

/// Appends `text` to `file` with one write (O_APPEND), so that a kill leaves at most an
/// unfinished last line, which the reader detects by its missing line end.
Result<void> append(const std::filesystem::path& file, std::string_view text);

/// The whole file; an error names it.
Result<std::string> read(const std::filesystem::path& file);

}  // namespace pegnav::files
