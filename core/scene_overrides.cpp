#include "core/scene_overrides.hpp"

#include <sstream>

#include "core/error.hpp"

namespace peribeam {

Override parse_override(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set expects path.to.key=value, got '" + arg + "'");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

namespace {

/// Applies one override to the document; returns the new node for location tracking.
YAML::Node apply_override(YAML::Node root, const Override& o) {
  std::vector<std::string> parts;
  std::stringstream ss(o.path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError("--set " + o.path + ": empty path component");
    parts.push_back(part);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw InputError({"--set " + o.path + "=" + o.value, 1, e.mark.column + 1}, e.msg);
  }
  if (!value.IsDefined() || value.IsNull()) value = YAML::Node(o.value);
  std::vector<YAML::Node> chain{root};
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node cur = chain.back();
    YAML::Node next;
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(parts[k]);
      } catch (...) {
        throw InputError("--set " + o.path + ": '" + parts[k] + "' must be a list index");
      }
      if (idx >= cur.size())
        throw InputError("--set " + o.path + ": index " + parts[k] + " is past the end of the list (" +
                         std::to_string(cur.size()) + " items)");
      next = cur[idx];
    } else if (cur.IsMap() || cur.IsNull()) {
      next = cur[parts[k]];
      if (!next.IsDefined() || next.IsNull()) {
        cur[parts[k]] = YAML::Node(YAML::NodeType::Map);
        next = cur[parts[k]];
      }
    } else {
      throw InputError("--set " + o.path + ": '" + parts[k] + "' is not inside a map or list");
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence()) {
    std::size_t idx = 0;
    try {
      idx = std::stoul(last);
    } catch (...) {
      throw InputError("--set " + o.path + ": '" + last + "' must be a list index");
    }
    if (idx >= parent.size()) throw InputError("--set " + o.path + ": index past the end of the list");
    parent[idx] = value;
    return parent[idx];
  }
  if (!parent.IsMap() && !parent.IsNull()) throw InputError("--set " + o.path + ": parent is not a map");
  parent[last] = value;
  return parent[last];
}

/// The key node of `key` in map `parent` (to locate keys created by an override).
YAML::Node key_node(const YAML::Node& parent, const std::string& key) {
  if (parent.IsMap())
    for (auto it = parent.begin(); it != parent.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
  return YAML::Node();
}

/// Every node under n, map keys included, paired with the override text that made them.
void collect_nodes(const YAML::Node& n, const std::string& text, std::vector<std::pair<YAML::Node, std::string>>& out) {
  out.emplace_back(n, text);
  if (n.IsSequence())
    for (const auto& c : n) collect_nodes(c, text, out);
  else if (n.IsMap())
    for (const auto& kv : n) {
      out.emplace_back(kv.first, text);
      collect_nodes(kv.second, text, out);
    }
}

}  // namespace

void apply_overrides(YAML::Node root, const std::vector<Override>& overrides,
                     std::vector<std::pair<YAML::Node, std::string>>& located) {
  for (const auto& o : overrides) {
    YAML::Node n = apply_override(root, o);
    const std::string text = o.path + "=" + o.value;
    collect_nodes(n, text, located);
    // Keys the override created (absent from the file) are located at the override too.
    std::vector<std::string> parts;
    std::stringstream ss(o.path);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    YAML::Node cur = root;
    for (const auto& part : parts) {
      if (!cur.IsMap()) break;
      YAML::Node k = key_node(cur, part);
      if (k.IsDefined() && k.Mark().line < 0) located.emplace_back(k, text);
      YAML::Node next = cur[part];
      cur.reset(next);
    }
  }
}

}  // namespace peribeam
