#pragma once
/// A parameter spelled once. A type's options are a struct with default member values and a
/// `fields` member template that names each parameter once, with its doc, unit and range:
///
///   struct CgOptions {
///     std::string preconditioner = "jacobi";
///     double tolerance = 1e-10;
///     template <class F> void fields(F& f) {
///       f.choice("preconditioner", preconditioner, {"jacobi", "ichol", "bond_factor"}, "the preconditioner");
///       f("tolerance", tolerance, "relative residual to reach").in_range(0.0, 1.0, true, true);
///     }
///   };
///
/// schema_of<O>() visits a default-constructed O to build the Schema (defaults from the member
/// initializers); read_options<O>(params) visits a fresh O to read validated parameters into it.
/// The resolved scene is written from the validated parameters, so schema, reading and resolved
/// YAML cannot disagree. add_options registers a type whose factory receives the filled struct.
#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/params.hpp"
#include "core/registry.hpp"

namespace peribeam {

/// A single number v (the interval [v, v]) or a pair [a, b], a ≤ b (ParamType::interval).
struct Interval {
  double lo = 0, hi = 0;
};

class SchemaBuilder;

/// A struct that declares its parameters with fields().
template <class T>
concept OptionFields = requires(T t, SchemaBuilder& b) {
  t.fields(b);
};

/// An alternative of a variant parameter: OptionFields with a `static constexpr const char* type`.
template <class T>
concept OptionVariant = OptionFields<T> && requires {
  T::type;
};

/// Visits fields() to build a Schema.
class SchemaBuilder {
 public:
  ParamSpec& operator()(const char* name, double& v, const char* doc) { return add(name, ParamType::real, v, doc); }
  ParamSpec& operator()(const char* name, long& v, const char* doc) { return add(name, ParamType::integer, v, doc); }
  ParamSpec& operator()(const char* name, int& v, const char* doc) {
    return add(name, ParamType::integer, static_cast<long>(v), doc);
  }
  ParamSpec& operator()(const char* name, bool& v, const char* doc) { return add(name, ParamType::boolean, v, doc); }
  ParamSpec& operator()(const char* name, std::string& v, const char* doc) { return add(name, ParamType::string, v, doc); }
  ParamSpec& operator()(const char* name, std::array<double, 3>& v, const char* doc) {
    return add(name, ParamType::vec3, std::vector<double>(v.begin(), v.end()), doc);
  }
  ParamSpec& operator()(const char* name, std::vector<double>& v, const char* doc) {
    return add(name, ParamType::reals, v, doc);
  }
  ParamSpec& operator()(const char* name, std::vector<std::string>& v, const char* doc) {
    return add(name, ParamType::strings, v, doc);
  }
  ParamSpec& operator()(const char* name, Interval& v, const char* doc) {
    return add(name, ParamType::interval, std::vector<double>{v.lo, v.hi}, doc);
  }
  /// An optional value without a default (absent unless given).
  template <class T>
  ParamSpec& operator()(const char* name, std::optional<T>& v, const char* doc) {
    T probe{};
    ParamSpec& s = (*this)(name, probe, doc);
    s.default_value = std::monostate{};
    return s;
  }
  /// A nested map.
  template <OptionFields T>
  ParamSpec& operator()(const char* name, T& v, const char* doc) {
    ParamSpec& s = schema.add(name, ParamType::object, doc);
    s.nested = std::make_shared<Schema>(schema_of(v));
    return s;
  }
  /// A list of nested maps (default: the empty list).
  template <OptionFields T>
  ParamSpec& operator()(const char* name, std::vector<T>& v, const char* doc) {
    T item{};
    ParamSpec& s = schema.add(name, ParamType::objects, doc);
    s.nested = std::make_shared<Schema>(schema_of(item));
    s.default_value = std::vector<std::shared_ptr<ParamSet>>{};
    return s;
  }
  /// A nested map whose `type` picks one of the alternatives; the default is the one v holds.
  template <OptionVariant... A>
  ParamSpec& operator()(const char* name, std::variant<A...>& v, const char* doc) {
    ParamSpec& s = schema.add(name, ParamType::variant, doc);
    (
        [&] {
          A alt{};
          s.variants[A::type] = std::make_shared<Schema>(schema_of(alt));
        }(),
        ...);
    s.variant_default = std::visit([](const auto& alt) { return std::string(std::decay_t<decltype(alt)>::type); }, v);
    return s;
  }
  /// One of `choices` (a string member).
  ParamSpec& choice(const char* name, std::string& v, std::vector<std::string> choices, const char* doc) {
    ParamSpec& s = add(name, ParamType::choice, v, doc);
    s.choices = std::move(choices);
    return s;
  }
  /// One of the names of an enum's values.
  template <class E>
  ParamSpec& choice(const char* name, E& v, const std::vector<std::pair<std::string, E>>& names, const char* doc) {
    std::string def;
    std::vector<std::string> choices;
    for (const auto& [n, e] : names) {
      choices.push_back(n);
      if (e == v) def = n;
    }
    return choice(name, def, std::move(choices), doc);
  }
  /// The name of a scene entry of `kind` ("material", "section", "body").
  ParamSpec& reference(const char* name, std::string& v, const char* kind, const char* doc) {
    ParamSpec& s = add(name, ParamType::reference, v, doc);
    s.ref_kind = kind;
    if (v.empty()) s.default_value = std::monostate{};
    return s;
  }
  /// A list of names of scene entries of `kind`.
  ParamSpec& references(const char* name, std::vector<std::string>& v, const char* kind, const char* doc) {
    ParamSpec& s = add(name, ParamType::references, v, doc);
    s.ref_kind = kind;
    return s;
  }
  /// Keys the schema does not list (user-named maps such as section divisions): numbers or lists.
  void extra(std::map<std::string, std::vector<double>>&) { schema.allow_extra = true; }

  /// The schema of a struct's fields().
  template <OptionFields T>
  static Schema schema_of(T& v) {
    SchemaBuilder b;
    v.fields(b);
    return std::move(b.schema);
  }

  Schema schema;

 private:
  ParamSpec& add(const char* name, ParamType type, ParamValue def, const char* doc) {
    return schema.optional(name, type, std::move(def), doc);
  }
};

/// Visits fields() to read validated parameters into the struct.
class OptionsReader {
 public:
  explicit OptionsReader(const ParamSet& p) : p_(p) {}
  ParamSpec& operator()(const char* name, double& v, const char*) {
    return set(name, [&] { v = p_.real(name); });
  }
  ParamSpec& operator()(const char* name, long& v, const char*) {
    return set(name, [&] { v = p_.integer(name); });
  }
  ParamSpec& operator()(const char* name, int& v, const char*) {
    return set(name, [&] { v = static_cast<int>(p_.integer(name)); });
  }
  ParamSpec& operator()(const char* name, bool& v, const char*) {
    return set(name, [&] { v = p_.boolean(name); });
  }
  ParamSpec& operator()(const char* name, std::string& v, const char*) {
    return set(name, [&] { v = p_.string(name); });
  }
  ParamSpec& operator()(const char* name, std::array<double, 3>& v, const char*) {
    return set(name, [&] { v = p_.vec3(name); });
  }
  ParamSpec& operator()(const char* name, std::vector<double>& v, const char*) {
    return set(name, [&] { v = p_.reals(name); });
  }
  ParamSpec& operator()(const char* name, std::vector<std::string>& v, const char*) {
    return set(name, [&] { v = p_.strings(name); });
  }
  ParamSpec& operator()(const char* name, Interval& v, const char*) {
    return set(name, [&] {
      const auto iv = p_.interval(name);
      v = {iv[0], iv[1]};
    });
  }
  template <class T>
  ParamSpec& operator()(const char* name, std::optional<T>& v, const char* doc) {
    if (!p_.has(name)) return set(name, [&] { v.reset(); });
    T value{};
    (*this)(name, value, doc);
    v = std::move(value);
    return dummy_;
  }
  template <OptionFields T>
  ParamSpec& operator()(const char* name, T& v, const char*) {
    return set(name, [&] { v = read(p_.object(name), T{}); });
  }
  template <OptionFields T>
  ParamSpec& operator()(const char* name, std::vector<T>& v, const char*) {
    return set(name, [&] {
      v.clear();
      for (const auto& item : p_.objects(name)) v.push_back(read(*item, T{}));
    });
  }
  template <OptionVariant... A>
  ParamSpec& operator()(const char* name, std::variant<A...>& v, const char*) {
    return set(name, [&] {
      const ParamSet& q = p_.object(name);
      (
          [&] {
            if (q.type == A::type) v = read(q, A{});
          }(),
          ...);
    });
  }
  ParamSpec& choice(const char* name, std::string& v, const std::vector<std::string>&, const char*) {
    return set(name, [&] { v = p_.string(name); });
  }
  template <class E>
  ParamSpec& choice(const char* name, E& v, const std::vector<std::pair<std::string, E>>& names, const char*) {
    return set(name, [&] {
      for (const auto& [n, e] : names)
        if (n == p_.string(name)) v = e;
    });
  }
  ParamSpec& reference(const char* name, std::string& v, const char*, const char*) {
    return set(name, [&] { v = p_.string(name); });
  }
  ParamSpec& references(const char* name, std::vector<std::string>& v, const char*, const char*) {
    return set(name, [&] { v = p_.strings(name); });
  }
  /// Every key the validated set holds beyond the ones visited so far.
  void extra(std::map<std::string, std::vector<double>>& out) {
    for (const auto& [key, value] : p_.values) {
      if (std::find(seen_.begin(), seen_.end(), key) != seen_.end()) continue;
      if (const double* d = std::get_if<double>(&value)) out[key] = {*d};
      else if (const auto* r = std::get_if<std::vector<double>>(&value)) out[key] = *r;
    }
  }

  /// A struct read from validated parameters.
  template <OptionFields T>
  static T read(const ParamSet& p, T v) {
    OptionsReader r(p);
    v.fields(r);
    return v;
  }

 private:
  template <class F>
  ParamSpec& set(const char* name, F&& f) {
    seen_.emplace_back(name);
    if (p_.has(name)) f();
    return dummy_;
  }
  const ParamSet& p_;
  std::vector<std::string> seen_;
  ParamSpec dummy_;  ///< the fluent setters' target while reading: nothing to set
};

/// The schema of options struct O.
template <OptionFields O>
Schema schema_of() {
  O o{};
  return SchemaBuilder::schema_of(o);
}

/// An options struct O read from validated parameters.
template <OptionFields O>
O read_options(const ParamSet& p) {
  return OptionsReader::read(p, O{});
}

/// Registers a type whose parameters are the fields of O: make(const O&, const ParamSet&,
/// BuildContext&) returns std::shared_ptr<T> (the ParamSet locates errors the factory finds).
template <class T, OptionFields O, class F>
void add_options(Registry& registry, Kind kind, std::string name, std::string summary, F make) {
  registry.add(kind, std::move(name), std::move(summary), schema_of<O>(),
               [make](const ParamSet& p, BuildContext& c) -> std::shared_ptr<SceneObject> {
                 std::shared_ptr<T> obj = make(read_options<O>(p), p, c);
                 return obj;
               });
}

}  // namespace peribeam
