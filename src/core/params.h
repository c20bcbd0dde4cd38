// A planner's scenario section described as data: its keys, their types, ranges, defaults and help
// (SectionSchema), and the values a scenario gave them (ParamSection). A planner states its schema
// once in its registry entry (planner/factory.h); the scenario loader reads and checks a section by
// it, the effective-scenario JSON writes it back, the docs tables print it. The planner turns the
// values into its own parameter struct, so the loader never knows a planner's types.
#pragma once

#include <cassert>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/error.h"

namespace dmiasim {

/// One value as the scenario file holds it: an integer, a number, or a name (an enumeration's
/// value, or `auto`).
using ParamValue = std::variant<long long, double, std::string>;

enum class ParamType {
  Int,        ///< an integer in [int_lo, int_hi]
  Number,     ///< a finite number in [lo, hi]
  Name,       ///< one of `names`
  IntOrAuto,  ///< `auto` (kept as the name "auto") or an integer in [int_lo, int_hi]
};

/// One key of a section.
struct ParamKey {
  std::string name;
  ParamType type = ParamType::Int;
  ParamValue default_value;
  std::string help;                  ///< what the key does, for the docs tables and `dmiasim planners`
  std::string paper;                 ///< the paper's symbol or place for it ("N", "Definition 4"); may be empty
  std::string unit;                  ///< of a number or integer ("cells", "ms"); may be empty
  long long int_lo = 0, int_hi = 0;  ///< Int, IntOrAuto: the closed range
  double lo = 0.0, hi = 0.0;         ///< Number: the closed range
  std::vector<std::string> names;    ///< Name: the allowed names, in the enumeration's order
  std::string noun;                  ///< Name: what a value is called in messages ("mutation operator")
  /// Another key of the same section (read before this one) that this integer may not be below,
  /// checked as soon as this key is read, whether or not either was given; empty: none.
  std::string at_least;
};

/// A section's values: every key of its schema, given or defaulted, and where each given one was.
struct ParamSection {
  std::map<std::string, ParamValue> values;
  std::map<std::string, SourceLoc> given;  ///< the keys the scenario (or --set) wrote
  SourceLoc loc;                           ///< the section itself; file only when not written

  bool has(const std::string& key) const { return values.count(key) != 0; }
  /// Sets a value as code would write it: an integer, a number, or a name.
  template <class T>
  void set(const std::string& key, const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      static_assert(!std::is_same_v<T, bool>, "no section key is a bool");
    } else if constexpr (std::is_integral_v<T> || std::is_enum_v<T>) {
      values[key] = static_cast<long long>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      values[key] = static_cast<double>(v);
    } else {
      values[key] = std::string(v);
    }
  }
  /// Int and IntOrAuto (auto reads as `auto_value`).
  long long integer(const std::string& key, long long auto_value = 0) const {
    const ParamValue& v = values.at(key);
    if (std::holds_alternative<std::string>(v)) {
      assert(std::get<std::string>(v) == "auto");
      return auto_value;
    }
    return std::get<long long>(v);
  }
  double number(const std::string& key) const { return std::get<double>(values.at(key)); }
  const std::string& name(const std::string& key) const { return std::get<std::string>(values.at(key)); }
  /// The index of a Name value in its key's `names` (its enumeration value).
  std::size_t index(const std::string& key, const std::vector<std::string>& names) const {
    const std::string& n = name(key);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == n) return i;
    }
    assert(false && "a name outside the key's list");
    return 0;
  }
};

/// What a planner states about its section `planner.<name>`.
struct SectionSchema {
  std::string name;            ///< the section's key under `planner:` (the planner's name)
  std::string help;            ///< one line on what the section is for
  std::vector<ParamKey> keys;  ///< in the order they are read and checked
  /// The order messages list the allowed keys in ("allowed keys: ..."); empty: the order of `keys`.
  std::vector<std::string> listed;

  std::vector<std::string> allowed_keys() const {
    if (!listed.empty()) return listed;
    std::vector<std::string> out;
    for (const ParamKey& k : keys) out.push_back(k.name);
    return out;
  }
  const ParamKey* find(const std::string& key) const {
    for (const ParamKey& k : keys) {
      if (k.name == key) return &k;
    }
    return nullptr;
  }
  /// Every key at its default; `loc` is the section's position.
  ParamSection defaults(SourceLoc loc = {}) const {
    ParamSection s;
    s.loc = std::move(loc);
    for (const ParamKey& k : keys) s.values[k.name] = k.default_value;
    return s;
  }
};

}  // namespace dmiasim
