#pragma once
/// Typed plugin parameters (Nav2-style, validated at configure time).
///
/// A plugin's `Params` struct lists its fields once; `parse_params` fills it from the
/// configuration block, refusing unknown keys, wrong types and out-of-range values with a
/// message that names the file, the line and the key:
///
///   struct Params {
///     int replan_steps = 10;
///     static auto fields() {
///       return std::tuple{param("replan_steps", &Params::replan_steps, "steps per decision")
///                             .in(1, 10000)};
///     }
///   };
///
/// An optional `Result<void> validate() const` member checks constraints between fields.

#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "pegnav/core/result.hpp"

namespace pegnav {
PEGNAV_ABI_NAMESPACE_BEGIN

/// A scalar as written in a config file, with where it was written.
struct ParamValue {
  std::string text;
  std::string file;  ///< empty: given on the command line (`--set`)
  int line = 0;      ///< 1-based; 0 when unknown
};

/// The parameters of one plugin instance (or of the navigator itself).
struct ParamBlock {
  std::string path;    ///< dotted config path, e.g. `navigator.frontier_policy`
  std::string plugin;  ///< plugin name (empty for non-plugin blocks)
  std::string plugin_file;  ///< where `plugin:` was set (empty: on the command line, `--set`)
  std::string file;    ///< where the block is defined
  int line = 0;
  std::map<std::string, ParamValue> values;
};

/// "file:line: " (or "--set: ") for messages.
inline std::string where(const std::string& file, int line) {
  if (file.empty()) return "command line (--set): ";
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

template <class P, class T>
struct Field {
  std::string_view name;
  T P::*member;
  std::string_view doc;
  std::optional<double> lo{};
  std::optional<double> hi{};
  std::vector<std::string_view> allowed{};

  /// Inclusive range for numbers.
  Field in(double low, double high) && {
    lo = low;
    hi = high;
    return std::move(*this);
  }
  /// Allowed values for strings.
  Field one_of(std::vector<std::string_view> values) && {
    allowed = std::move(values);
    return std::move(*this);
  }
};

template <class P, class T>
Field<P, T> param(std::string_view name, T P::*member, std::string_view doc) {
  static_assert(std::is_same_v<T, bool> || std::is_same_v<T, int> ||
                    std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint64_t> ||
                    std::is_same_v<T, double> || std::is_same_v<T, std::string>,
                "parameter types: bool, int, int64_t, uint64_t, double, std::string");
  return Field<P, T>{name, member, doc};
}

/// A parameter-less plugin uses `NoParams`.
struct NoParams {
  static auto fields() { return std::tuple<>{}; }
};

namespace detail {

template <class T>
constexpr std::string_view type_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, double>) return "number";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else if constexpr (std::is_unsigned_v<T>) return "non-negative integer";
  else return "integer";
}

inline std::optional<bool> parse_bool(std::string_view s) {
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  return std::nullopt;
}

template <class T>
std::optional<T> parse_scalar(const std::string& s) {
  if constexpr (std::is_same_v<T, std::string>) {
    return s;
  } else if constexpr (std::is_same_v<T, bool>) {
    return parse_bool(s);
  } else {
    T v{};
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc{} || p != e || b == e) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>) {
      if (!(v == v) || v == std::numeric_limits<T>::infinity() ||
          v == -std::numeric_limits<T>::infinity())
        return std::nullopt;
    }
    return v;
  }
}

template <class T>
std::string show(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
  else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else {
    std::ostringstream os;
    os << v;
    return os.str();
  }
}

inline std::string join(const std::vector<std::string_view>& v) {
  std::string out;
  for (auto s : v) out += (out.empty() ? "" : ", ") + std::string(s);
  return out;
}

template <class P>
concept HasValidate = requires(const P& p) {
  { p.validate() } -> std::same_as<Result<void>>;
};

}  // namespace detail

/// Fills `P` from `block`, starting from `P{}`'s defaults.
template <class P>
Result<P> parse_params(const ParamBlock& block) {
  P out{};
  const auto fields = P::fields();
  for (const auto& entry : block.values) {
    // Not a structured binding: lambdas capture those only from clang 16 (the fuzz build).
    const std::string& key = entry.first;
    const ParamValue& value = entry.second;
    std::optional<Error> err;
    bool found = false;
    std::apply(
        [&](const auto&... f) {
          (
              [&] {
                if (found || f.name != key) return;
                found = true;
                using T = std::remove_cvref_t<decltype(out.*(f.member))>;
                const std::string loc = where(value.file, value.line) + block.path + "." + key;
                auto parsed = detail::parse_scalar<T>(value.text);
                if (!parsed) {
                  err = make_error(Errc::invalid_input, loc + ": expected " +
                                                            std::string(detail::type_name<T>()) +
                                                            ", got '" + value.text + "'");
                  return;
                }
                if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
                  const double d = static_cast<double>(*parsed);
                  if ((f.lo && d < *f.lo) || (f.hi && d > *f.hi)) {
                    err = make_error(Errc::invalid_input,
                                     loc + ": value " + value.text + " out of range [" +
                                         detail::show(f.lo.value_or(-1e308)) + ", " +
                                         detail::show(f.hi.value_or(1e308)) + "]");
                    return;
                  }
                }
                if constexpr (std::is_same_v<T, std::string>) {
                  if (!f.allowed.empty()) {
                    bool ok = false;
                    for (auto a : f.allowed) ok = ok || a == *parsed;
                    if (!ok) {
                      err = make_error(Errc::invalid_input, loc + ": '" + *parsed +
                                                                "' is not one of: " +
                                                                detail::join(f.allowed));
                      return;
                    }
                  }
                }
                out.*(f.member) = *parsed;
              }(),
              ...);
        },
        fields);
    if (err) return std::move(*err);
    if (!found) {
      std::vector<std::string_view> names;
      std::apply([&](const auto&... f) { (names.push_back(f.name), ...); }, fields);
      return make_error(Errc::invalid_input,
                        where(value.file, value.line) + block.path + "." + key +
                            ": unknown key '" + key + "'" +
                            (names.empty() ? std::string(" (this plugin takes no parameters)")
                                           : " (known: " + detail::join(names) + ")"));
    }
  }
  if constexpr (detail::HasValidate<P>) {
    if (auto v = out.validate(); !v) {
      return make_error(v.error().code,
                        where(block.file, block.line) + block.path + ": " + v.error().message);
    }
  }
  return out;
}

/// One line per field: `name (type, default D, range [lo, hi]): doc`.
template <class P>
std::string describe_params() {
  std::string out;
  const P defaults{};
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              using T = std::remove_cvref_t<decltype(defaults.*(f.member))>;
              out += std::string(f.name) + " (" + std::string(detail::type_name<T>()) +
                     ", default " + detail::show(defaults.*(f.member));
              if (f.lo || f.hi)
                out += ", range [" + detail::show(f.lo.value_or(-1e308)) + ", " +
                       detail::show(f.hi.value_or(1e308)) + "]";
              if (!f.allowed.empty()) out += ", one of: " + detail::join(f.allowed);
              out += "): " + std::string(f.doc) + "\n";
            }(),
            ...);
      },
      P::fields());
  return out;
}

PEGNAV_ABI_NAMESPACE_END
}  // namespace pegnav
