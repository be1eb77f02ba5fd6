#include "core/params.hpp"

#include <algorithm>
#include <numeric>

namespace peribeam {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::real: return "real";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::string: return "string";
    case ParamType::choice: return "choice";
    case ParamType::vec3: return "[x, y, z]";
    case ParamType::reals: return "list of reals";
    case ParamType::strings: return "list of strings";
    case ParamType::reference: return "name";
    case ParamType::references: return "list of names";
    case ParamType::object: return "map";
    case ParamType::objects: return "list of maps";
    case ParamType::variant: return "map with type";
    case ParamType::interval: return "value or [min, max]";
  }
  return "?";
}

ParamSpec& Schema::add(std::string name, ParamType type, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.doc = std::move(doc);
  params.push_back(std::move(s));
  return params.back();
}

ParamSpec& Schema::required(std::string name, ParamType type, std::string doc) {
  ParamSpec& s = add(std::move(name), type, std::move(doc));
  s.required = true;
  return s;
}

ParamSpec& Schema::optional(std::string name, ParamType type, ParamValue def, std::string doc) {
  ParamSpec& s = add(std::move(name), type, std::move(doc));
  s.default_value = std::move(def);
  return s;
}

const ParamSpec* Schema::find(const std::string& name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {
template <class T>
const T& get_as(const ParamSet& ps, const std::string& key, const char* what) {
  auto it = ps.values.find(key);
  if (it == ps.values.end() || std::holds_alternative<std::monostate>(it->second))
    ps.fail("", "missing parameter '" + key + "'");
  const T* v = std::get_if<T>(&it->second);
  if (!v) ps.fail(key, std::string("parameter '") + key + "' is not a " + what);
  return *v;
}
}  // namespace

bool ParamSet::has(const std::string& key) const {
  auto it = values.find(key);
  return it != values.end() && !std::holds_alternative<std::monostate>(it->second);
}
double ParamSet::real(const std::string& key) const {
  auto it = values.find(key);
  if (it != values.end())
    if (const long* i = std::get_if<long>(&it->second)) return static_cast<double>(*i);
  return get_as<double>(*this, key, "real");
}
long ParamSet::integer(const std::string& key) const { return get_as<long>(*this, key, "integer"); }
bool ParamSet::boolean(const std::string& key) const { return get_as<bool>(*this, key, "boolean"); }
const std::string& ParamSet::string(const std::string& key) const { return get_as<std::string>(*this, key, "string"); }
std::array<double, 3> ParamSet::vec3(const std::string& key) const {
  const auto& v = get_as<std::vector<double>>(*this, key, "vector");
  if (v.size() != 3) fail(key, "expected three values");
  return {v[0], v[1], v[2]};
}
const std::vector<double>& ParamSet::reals(const std::string& key) const {
  return get_as<std::vector<double>>(*this, key, "list of reals");
}
const std::vector<std::string>& ParamSet::strings(const std::string& key) const {
  return get_as<std::vector<std::string>>(*this, key, "list of strings");
}
const ParamSet& ParamSet::object(const std::string& key) const {
  return *get_as<std::shared_ptr<ParamSet>>(*this, key, "map");
}
const std::vector<std::shared_ptr<ParamSet>>& ParamSet::objects(const std::string& key) const {
  return get_as<std::vector<std::shared_ptr<ParamSet>>>(*this, key, "list of maps");
}
std::array<double, 2> ParamSet::interval(const std::string& key) const {
  const auto& v = get_as<std::vector<double>>(*this, key, "interval");
  if (v.size() == 1) return {v[0], v[0]};
  if (v.size() != 2) fail(key, "expected a value or [min, max]");
  return {v[0], v[1]};
}
const SourceLocation& ParamSet::location(const std::string& key) const {
  auto it = locations.find(key);
  return it == locations.end() ? where : it->second;
}
void ParamSet::fail(const std::string& key, const std::string& message) const {
  throw InputError(key.empty() ? where : location(key), message);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  std::iota(prev.begin(), prev.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  // A plausible typo: at most a third of the word's letters wrong (at least 2 allowed).
  std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

}  // namespace peribeam
