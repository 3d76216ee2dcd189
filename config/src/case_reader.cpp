// SPDX-License-Identifier: MIT
// Case-file reading: YAML (yaml-cpp) -> validated, SI-converted ResolvedCase. Every kind of bad
// input becomes a gt::ConfigError naming file:line:column, the key's full path, the value and
// what is allowed; nothing is silently defaulted except numerics/output keys, which are listed.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granutherm/config/case.hpp"

namespace gt::config {

// ---------------------------------------------------------------- ResolvedCase accessors

const Entry& ResolvedCase::entry(const std::string& path) const {
  auto it = entries_.find(path);
  if (it == entries_.end())
    throw ConfigError(file_, 0, 0, path, "", "this key is required here but missing from the case");
  return it->second;
}
double ResolvedCase::si(const std::string& path) const {
  return entry(path).si;
}
long long ResolvedCase::integer(const std::string& path) const {
  return static_cast<long long>(entry(path).si);
}
bool ResolvedCase::boolean(const std::string& path) const {
  return entry(path).si != 0.0;
}
const std::string& ResolvedCase::text(const std::string& path) const {
  return entry(path).text;
}
const std::vector<double>& ResolvedCase::list(const std::string& path) const {
  return entry(path).si_list;
}
const std::vector<std::string>& ResolvedCase::words(const std::string& path) const {
  return entry(path).text_list;
}
std::vector<std::string> ResolvedCase::names(const std::string& map_path) const {
  auto it = names_.find(map_path);
  return it == names_.end() ? std::vector<std::string>{} : it->second;
}
size_t ResolvedCase::size(const std::string& list_path) const {
  auto it = sizes_.find(list_path);
  return it == sizes_.end() ? 0 : it->second;
}

void ResolvedCase::fail(const std::string& path, const std::string& allowed) const {
  Origin o{file_, 0, 0};
  std::string value;
  if (auto it = entries_.find(path); it != entries_.end()) {
    o = it->second.origin;
    value = it->second.text;
  } else {
    // The nearest enclosing section that has a position.
    std::string p = path;
    while (!p.empty()) {
      if (auto s = sections_.find(p); s != sections_.end()) {
        o = s->second;
        break;
      }
      size_t cut = p.find_last_of(".[");
      p = cut == std::string::npos ? "" : p.substr(0, cut);
    }
  }
  throw ConfigError(o.file, o.line, o.column, path, value, allowed);
}

// ---------------------------------------------------------------- the reader

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string kind_hint(const Key& k) {
  switch (k.kind) {
    case Kind::kQuantity:
      if (k.absolute_temperature) return "a temperature such as '25 degC'";
      return "a quantity in " + units::si_unit_name(k.dim) +
             (k.display_unit.empty() ? "" : ", e.g. '1 " + k.display_unit + "'");
    case Kind::kNumber:
      return "a plain number";
    case Kind::kInteger:
      return "a whole number";
    case Kind::kBoolean:
      return "true or false";
    case Kind::kString:
      return "text";
    case Kind::kChoice: {
      std::string s = "one of";
      for (const auto& c : k.choices) s += " '" + c + "'";
      return s;
    }
    case Kind::kSection:
      return "a section (key: value lines)";
    case Kind::kMap:
      return "named entries (name: {keys})";
    case Kind::kList:
      return "a list of entries";
    case Kind::kNumberList:
      return "a list of numbers, e.g. [1, 2]";
    case Kind::kQuantityList:
      return "a list of quantities in " + units::si_unit_name(k.dim);
    case Kind::kStringList:
      return "a list of names, e.g. [PA6, steel]";
  }
  return "";
}

}  // namespace

class CaseReader {
 public:
  CaseReader(std::string file, const std::vector<Override>& overrides) : file_(std::move(file)) {
    for (const auto& o : overrides) overridden_[o.path] = o.value;
  }

  ResolvedCase read(YAML::Node root, const Schema& schema) {
    out_.file_ = file_;
    if (!root.IsDefined() || root.IsNull())
      throw ConfigError(file_, 1, 0, "", "",
                        "the case file is empty; it needs at least the sections of the schema");
    if (!root.IsMap()) fail_node(root, "", "the case file must be a mapping of sections (key: value)");
    resolved_ = YAML::Clone(root);
    section(root, resolved_, schema, "");
    run_checks(schema, "");
    YAML::Emitter em;
    em << resolved_;
    out_.yaml_ = std::string(em.c_str()) + "\n";
    return std::move(out_);
  }

 private:
  Origin origin_of(const YAML::Node& n, const std::string& path) const {
    for (const auto& [p, v] : overridden_) {
      if (path == p || path.rfind(p + ".", 0) == 0 || path.rfind(p + "[", 0) == 0)
        return Origin{"--set " + p + "=" + v, 0, 0};
    }
    // A null value ("density:") has no position of its own: point at its key.
    if (!n.IsDefined() || n.IsNull() || n.Mark().is_null()) {
      if (auto k = key_origin_.find(path); k != key_origin_.end()) return k->second;
    }
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return Origin{file_, 0, 0};
    return Origin{file_, m.line + 1, m.column + 1};
  }

  [[noreturn]] void fail_node(const YAML::Node& n, const std::string& path, const std::string& allowed,
                              const std::string& value = "") const {
    Origin o = origin_of(n, path);
    throw ConfigError(o.file, o.line, o.column, path, value, allowed);
  }

  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }

  void section(const YAML::Node& node, YAML::Node resolved, const Schema& schema, const std::string& path) {
    if (!path.empty())
      out_.sections_[path] = key_origin_.count(path) ? key_origin_.at(path) : origin_of(node, path);
    // Unknown and duplicate keys.
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail_node(it->first, path, "keys must be plain names");
      const std::string name = it->first.Scalar();
      if (!seen.insert(name).second) fail_node(it->first, join(path, name), "duplicate key");
      if (!it->first.Mark().is_null())
        key_origin_[join(path, name)] = Origin{file_, it->first.Mark().line + 1, it->first.Mark().column + 1};
      if (!schema.find(name)) {
        std::string allowed = "unknown key '" + name + "'";
        const Key* best = nullptr;
        size_t best_d = 3;
        for (const auto& k : schema.keys()) {
          size_t d = edit_distance(name, k.name);
          if (d < best_d) best_d = d, best = &k;
        }
        if (best) allowed += " (did you mean '" + best->name + "'?)";
        allowed += "; allowed keys here:";
        for (const auto& k : schema.keys()) allowed += " " + k.name;
        fail_node(it->first, join(path, name), allowed);
      }
    }
    for (const auto& key : schema.keys()) {
      const std::string p = join(path, key.name);
      YAML::Node value = node[key.name];
      if (!value.IsDefined()) {
        if (key.required) {
          // Point at the section's own key line ("PA6:"), else the section's first line.
          Origin o = key_origin_.count(path) ? key_origin_.at(path) : origin_of(node, path);
          throw ConfigError(o.file, o.line, o.column, p, "",
                            "missing required key '" + key.name + "': " + kind_hint(key) +
                                (key.doc.empty() ? "" : " (" + key.doc + ")"));
        }
        if (key.default_text) {
          YAML::Node def = YAML::Load(*key.default_text);
          resolved[key.name] = def;
          if (key.kind == Kind::kSection || key.kind == Kind::kMap || key.kind == Kind::kList) {
            value_of(def, resolved[key.name], key, p);  // its own keys record their defaults
          } else {
            leaf(def, key, p, /*is_default=*/true);
            out_.defaults_.push_back(p + " = " + *key.default_text);
          }
        }
        continue;
      }
      value_of(value, resolved[key.name], key, p);
    }
  }

  void value_of(const YAML::Node& value, YAML::Node resolved, const Key& key, const std::string& p) {
    switch (key.kind) {
      case Kind::kSection:
        if (!value.IsMap()) fail_node(value, p, "expected " + kind_hint(key), scalar_text(value));
        section(value, resolved, *key.sub, p);
        return;
      case Kind::kMap: {
        if (!value.IsMap() || value.size() == 0)
          fail_node(value, p, "expected " + kind_hint(key), scalar_text(value));
        out_.sections_[p] = origin_of(value, p);
        std::vector<std::string> names;
        for (auto it = value.begin(); it != value.end(); ++it) {
          const std::string name = it->first.Scalar();
          if (std::find(names.begin(), names.end(), name) != names.end())
            fail_node(it->first, join(p, name), "duplicate name");
          names.push_back(name);
          if (!it->first.Mark().is_null())
            key_origin_[join(p, name)] =
                Origin{file_, it->first.Mark().line + 1, it->first.Mark().column + 1};
          if (!it->second.IsMap())
            fail_node(it->second, join(p, name), "expected a section of keys for '" + name + "'");
          section(it->second, resolved[name], *key.sub, join(p, name));
        }
        out_.names_[p] = names;
        return;
      }
      case Kind::kList: {
        if (!value.IsSequence()) fail_node(value, p, "expected " + kind_hint(key), scalar_text(value));
        out_.sections_[p] = origin_of(value, p);
        if (value.size() < key.min_items || value.size() > key.max_items)
          fail_node(
              value, p,
              fmt::format("expected {} to {} entries, got {}", key.min_items, key.max_items, value.size()));
        for (size_t i = 0; i < value.size(); ++i) {
          const std::string ip = fmt::format("{}[{}]", p, i);
          if (!value[i].IsMap()) fail_node(value[i], ip, "each entry must be a section of keys");
          section(value[i], resolved[i], *key.sub, ip);
        }
        out_.sizes_[p] = value.size();
        return;
      }
      default:
        leaf(value, key, p, false);
    }
  }

  static std::string scalar_text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : ""; }

  double quantity_of(const YAML::Node& n, const Key& key, const std::string& p) {
    if (!n.IsScalar() || n.Scalar().empty()) fail_node(n, p, "expected " + kind_hint(key));
    const std::string text = n.Scalar();
    double v = 0.0;
    try {
      units::Dimension dim =
          key.kind == Kind::kNumber || key.kind == Kind::kNumberList ? units::kDimensionless : key.dim;
      v = units::parse_as(text, dim, key.absolute_temperature);
    } catch (const units::UnitError& e) {
      fail_node(
          n, p,
          std::string(e.what()) + (key.display_unit.empty() ? "" : " (e.g. '1 " + key.display_unit + "')"),
          text);
    }
    const std::optional<double> inside = accept_in_range(key, text, v);
    if (!inside) fail_node(n, p, "out of range; allowed: " + describe_range(key), text);
    return *inside;
  }

  void leaf(const YAML::Node& n, const Key& key, const std::string& p, bool is_default) {
    Entry e;
    e.kind = key.kind;
    e.origin = is_default ? Origin{"(default)", 0, 0} : origin_of(n, p);
    e.defaulted = is_default;
    switch (key.kind) {
      case Kind::kQuantity:
      case Kind::kNumber:
        e.text = n.IsScalar() ? n.Scalar() : "";
        e.si = quantity_of(n, key, p);
        break;
      case Kind::kInteger: {
        if (!n.IsScalar()) fail_node(n, p, "expected " + kind_hint(key));
        e.text = n.Scalar();
        long long v = 0;
        auto [ptr, ec] = std::from_chars(e.text.data(), e.text.data() + e.text.size(), v);
        if (ec != std::errc() || ptr != e.text.data() + e.text.size())
          fail_node(n, p, "expected " + kind_hint(key), e.text);
        if (!key.range.contains(static_cast<double>(v)))
          fail_node(n, p, "out of range; allowed: " + describe_range(key), e.text);
        e.si = static_cast<double>(v);
        break;
      }
      case Kind::kBoolean: {
        if (!n.IsScalar()) fail_node(n, p, "expected " + kind_hint(key));
        e.text = n.Scalar();
        if (e.text == "true" || e.text == "yes" || e.text == "on")
          e.si = 1.0;
        else if (e.text == "false" || e.text == "no" || e.text == "off")
          e.si = 0.0;
        else
          fail_node(n, p, "expected " + kind_hint(key), e.text);
        break;
      }
      case Kind::kString:
        if (!n.IsScalar()) fail_node(n, p, "expected " + kind_hint(key));
        e.text = n.Scalar();
        break;
      case Kind::kChoice:
        if (!n.IsScalar()) fail_node(n, p, "expected " + kind_hint(key));
        e.text = n.Scalar();
        if (std::find(key.choices.begin(), key.choices.end(), e.text) == key.choices.end())
          fail_node(n, p, "expected " + kind_hint(key), e.text);
        break;
      case Kind::kNumberList:
      case Kind::kQuantityList:
        if (!n.IsSequence() || n.size() == 0) fail_node(n, p, "expected " + kind_hint(key), scalar_text(n));
        for (size_t i = 0; i < n.size(); ++i)
          e.si_list.push_back(quantity_of(n[i], key, fmt::format("{}[{}]", p, i)));
        e.text = fmt::format("[{} values]", n.size());
        break;
      case Kind::kStringList:
        if (!n.IsSequence() || n.size() == 0) fail_node(n, p, "expected " + kind_hint(key), scalar_text(n));
        for (size_t i = 0; i < n.size(); ++i) {
          if (!n[i].IsScalar()) fail_node(n[i], fmt::format("{}[{}]", p, i), "expected a name");
          e.text_list.push_back(n[i].Scalar());
        }
        e.text = "[" + fmt::format("{}", fmt::join(e.text_list, ", ")) + "]";
        break;
      default:
        break;
    }
    out_.entries_[p] = std::move(e);
  }

  // Cross-checks run once the whole tree is known (a pair can name a material defined later).
  void run_checks(const Schema& schema, const std::string& path) {
    for (const auto& c : schema.checks()) c(out_, path);
    for (const auto& key : schema.keys()) {
      if (!key.sub) continue;
      const std::string p = join(path, key.name);
      if (key.kind == Kind::kSection && out_.sections_.count(p)) run_checks(*key.sub, p);
      if (key.kind == Kind::kMap)
        for (const auto& name : out_.names(p)) run_checks(*key.sub, join(p, name));
      if (key.kind == Kind::kList)
        for (size_t i = 0; i < out_.size(p); ++i) run_checks(*key.sub, fmt::format("{}[{}]", p, i));
    }
  }

  std::string file_;
  std::map<std::string, std::string> overridden_;
  std::map<std::string, Origin> key_origin_;  // full path -> position of its key in the file
  ResolvedCase out_;
  YAML::Node resolved_;
};

namespace {

// Split "a.b[2].c" into steps; a step is a name or an index.
struct Step {
  std::string name;
  long index = -1;
};

std::vector<Step> split_path(const std::string& path, const std::string& arg) {
  std::vector<Step> steps;
  size_t i = 0;
  auto bad = [&]() -> ConfigError {
    return ConfigError("--set " + arg, 0, 0, path, "",
                       "malformed key path; expected names joined by '.', e.g. materials.PA6.density");
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      size_t close = path.find(']', i);
      if (close == std::string::npos) throw bad();
      std::string digits = path.substr(i + 1, close - i - 1);
      long idx = -1;
      auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), idx);
      if (ec != std::errc() || ptr != digits.data() + digits.size() || idx < 0) throw bad();
      steps.push_back({"", idx});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
    } else {
      size_t end = path.find_first_of(".[", i);
      if (end == std::string::npos) end = path.size();
      if (end == i) throw bad();
      steps.push_back({path.substr(i, end - i), -1});
      i = end;
      if (i < path.size() && path[i] == '.') ++i;
    }
  }
  if (steps.empty()) throw bad();
  return steps;
}

void apply_override(YAML::Node& root, const Override& o) {
  const std::string arg = o.path + "=" + o.value;
  std::vector<Step> steps = split_path(o.path, arg);
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + arg, 0, 0, o.path, o.value, std::string("not a valid YAML value: ") + e.msg);
  }
  // Walk with fresh handles: assigning to a yaml-cpp Node reference rebinds, so index afresh.
  std::vector<YAML::Node> chain{root};
  for (size_t s = 0; s + 1 < steps.size(); ++s) {
    YAML::Node cur = chain.back();
    if (steps[s].index >= 0) {
      if (!cur.IsSequence() || static_cast<size_t>(steps[s].index) >= cur.size())
        throw ConfigError("--set " + arg, 0, 0, o.path, o.value, "index out of range in the key path");
      chain.push_back(cur[static_cast<size_t>(steps[s].index)]);
    } else {
      if (!cur.IsMap() && !cur.IsNull())
        throw ConfigError("--set " + arg, 0, 0, o.path, o.value,
                          "'" + steps[s].name + "' is not inside a section");
      // A section the file leaves out (to its defaults) is created by the override.
      if (!cur[steps[s].name].IsDefined()) cur[steps[s].name] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(cur[steps[s].name]);
    }
  }
  YAML::Node parent = chain.back();
  const Step& last = steps.back();
  if (last.index >= 0) {
    if (!parent.IsSequence() || static_cast<size_t>(last.index) >= parent.size())
      throw ConfigError("--set " + arg, 0, 0, o.path, o.value, "index out of range in the key path");
    parent[static_cast<size_t>(last.index)] = value;
  } else {
    if (!parent.IsMap() && !parent.IsNull() && parent.IsDefined())
      throw ConfigError("--set " + arg, 0, 0, o.path, o.value,
                        "the parent of '" + last.name + "' is not a section");
    parent[last.name] = value;
  }
}

ResolvedCase read_node(YAML::Node root, const std::string& name, const Schema& schema,
                       const std::vector<Override>& overrides) {
  if ((!root.IsDefined() || root.IsNull()) && !overrides.empty()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : overrides) apply_override(root, o);
  CaseReader reader(name, overrides);
  return reader.read(root, schema);
}

YAML::Node parse_yaml(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, e.mark.line + 1, e.mark.column + 1, "", "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, 0, 0, "", "", std::string("YAML error: ") + e.what());
  }
}

}  // namespace

ResolvedCase load_case_text(const std::string& text, const std::string& name, const Schema& schema,
                            const std::vector<Override>& overrides) {
  return read_node(parse_yaml(text, name), name, schema, overrides);
}

ResolvedCase load_case(const std::string& path, const Schema& schema,
                       const std::vector<Override>& overrides) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError(path, 0, 0, "", "", "cannot open the case file (does it exist and is it readable?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_case_text(ss.str(), path, schema, overrides);
}

std::vector<std::string> top_level_keys(const std::string& path) {
  std::vector<std::string> keys;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) return keys;
    for (auto it = root.begin(); it != root.end(); ++it)
      if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
  } catch (const YAML::Exception&) {
    keys.clear();
  }
  return keys;
}

Override parse_override(const std::string& arg) {
  size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 > arg.size())
    throw ConfigError("--set " + arg, 0, 0, "", arg,
                      "expected key.path=value, e.g. --set materials.PA6.density='1150 kg/m^3'");
  return Override{arg.substr(0, eq), arg.substr(eq + 1)};
}

}  // namespace gt::config
