#pragma once
/// Parameter schemas (what a registered type accepts) and validated parameter sets (what it got).
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"

namespace peribeam {

/// The value type of one parameter.
enum class ParamType {
  real,        ///< a floating-point number
  integer,     ///< a whole number
  boolean,     ///< true / false
  string,      ///< free text
  choice,      ///< one of ParamSpec::choices
  vec3,        ///< three reals [x, y, z]
  reals,       ///< a list of reals (length bounds in min_items / max_items)
  strings,     ///< a list of strings
  reference,   ///< the name of a scene entry of kind ParamSpec::ref_kind ("material", "section", "body")
  references,  ///< a list of such names
  object,      ///< a nested map validated by ParamSpec::nested
  objects,     ///< a list of nested maps validated by ParamSpec::nested
  variant,     ///< a nested map whose `type` key picks one of ParamSpec::variants
  interval,    ///< a single real v (the degenerate interval [v, v]) or a pair [a, b] with a <= b
};

/// Printable name of a ParamType ("real", "list of reals", ...).
const char* to_string(ParamType t);

struct Schema;

/// A value as stored in a ParamSet.
struct ParamSet;
using ParamValue = std::variant<std::monostate, double, long, bool, std::string, std::vector<double>,
                                std::vector<std::string>, std::shared_ptr<ParamSet>, std::vector<std::shared_ptr<ParamSet>>>;

/// One parameter of a schema: name, type, default or required, unit, range, one-line doc.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  std::string doc;
  std::string unit;                ///< "mm", "MPa", "N", "" for dimensionless
  bool required = false;           ///< no default: must be given
  ParamValue default_value;        ///< used when absent and not required (monostate: optional, no default)
  std::optional<double> min, max;  ///< bounds for numbers (and every item of reals / vec3)
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;                                     ///< for choice
  std::string ref_kind;                                                 ///< for reference(s): "material", "section", "body"
  std::size_t min_items = 0, max_items = static_cast<std::size_t>(-1);  ///< list length bounds
  std::shared_ptr<Schema> nested;                                       ///< for object / objects
  std::map<std::string, std::shared_ptr<Schema>> variants;              ///< for variant, by `type` value
  std::string variant_default;  ///< for variant: the type used when the key is absent

  // Fluent setters so schemas read like tables.
  ParamSpec& with_unit(std::string u) {
    unit = std::move(u);
    return *this;
  }
  ParamSpec& in_range(std::optional<double> lo, std::optional<double> hi, bool lo_excl = false, bool hi_excl = false) {
    min = lo;
    max = hi;
    min_exclusive = lo_excl;
    max_exclusive = hi_excl;
    return *this;
  }
  ParamSpec& positive() { return in_range(0.0, std::nullopt, true); }
  /// No default: the scene must give the value.
  ParamSpec& require() {
    required = true;
    default_value = std::monostate{};
    variant_default.clear();  // a required variant names its type
    return *this;
  }
  ParamSpec& items(std::size_t lo, std::size_t hi) {
    min_items = lo;
    max_items = hi;
    return *this;
  }
};

/// The parameters a registered type accepts. The key `type` is implicit and never listed.
struct Schema {
  std::vector<ParamSpec> params;
  bool allow_extra = false;  ///< accept unknown keys (maps of user-chosen names, e.g. `divisions`)

  /// Adds a parameter; returns it for the fluent setters.
  ParamSpec& add(std::string name, ParamType type, std::string doc);
  /// Adds a required parameter.
  ParamSpec& required(std::string name, ParamType type, std::string doc);
  /// Adds a parameter with a default value.
  ParamSpec& optional(std::string name, ParamType type, ParamValue def, std::string doc);
  /// The spec named `name`, or nullptr.
  const ParamSpec* find(const std::string& name) const;
};

/// Validated parameters: every declared key present (default filled in) unless optional without
/// default; each value remembers where it came from so that factories can report located errors.
struct ParamSet {
  std::string type;      ///< value of the `type` key ("" when the schema has none)
  std::string name;      ///< scene entry name ("" for list entries)
  SourceLocation where;  ///< location of the map itself
  std::map<std::string, ParamValue> values;
  std::map<std::string, SourceLocation> locations;
  std::map<std::string, bool> defaulted;  ///< true when the value came from the schema default
  std::vector<std::string> order;         ///< keys in schema order, for the resolved scene

  bool has(const std::string& key) const;
  double real(const std::string& key) const;
  long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  std::array<double, 3> vec3(const std::string& key) const;
  const std::vector<double>& reals(const std::string& key) const;
  const std::vector<std::string>& strings(const std::string& key) const;
  const ParamSet& object(const std::string& key) const;
  const std::vector<std::shared_ptr<ParamSet>>& objects(const std::string& key) const;
  /// Interval [a, b] of an `interval` parameter (a == b for a single value).
  std::array<double, 2> interval(const std::string& key) const;
  /// Location of a key's value (falls back to the map's location).
  const SourceLocation& location(const std::string& key) const;
  /// Throws InputError located at `key` (or at the map when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
};

/// Levenshtein edit distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate closest to `word` if it is close enough to be a plausible typo, else "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace peribeam
