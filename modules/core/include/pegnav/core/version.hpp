#pragma once
/// Library and plugin-ABI versions.
///
/// C++ types live in an inline namespace named after the ABI major version, so a plugin built
/// against another major version cannot silently link against this host's types.

#define PEGNAV_ABI_MAJOR 1
#define PEGNAV_ABI_MINOR 1

#define PEGNAV_ABI_NAMESPACE_BEGIN inline namespace abi_v1 {
#define PEGNAV_ABI_NAMESPACE_END }

namespace pegnav {
inline constexpr unsigned abi_major = PEGNAV_ABI_MAJOR;
inline constexpr unsigned abi_minor = PEGNAV_ABI_MINOR;
inline constexpr const char* library_version = "1.0.0";
}  // namespace pegnav
