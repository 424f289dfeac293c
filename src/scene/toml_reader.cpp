#include "src/scene/toml_reader.hpp"
#include <cmath>
#include <sstream>

namespace mpcflow {
namespace {
std::string show(const toml::node& n) {
  std::ostringstream s;
  if (n.is_string()) s << '"' << n.as_string()->get() << '"';
  else if (n.is_table()) s << "(a table)";
  else if (n.is_array()) s << "(an array)";
  else n.visit([&](auto&& v) { s << v; });
  return s.str();
}
std::string fmt_num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
void collect_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table()) collect_keys(*sub, key, out);
    else out.push_back(key);
  }
}
}  // namespace

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  if (hi >= 1e300) return lo_open ? "a number > " + fmt_num(lo) : "a number >= " + fmt_num(lo);
  return std::string("a number in ") + (lo_open ? "(" : "[") + fmt_num(lo) + ", " + fmt_num(hi) +
         (hi_open ? ")" : "]");
}

const toml::node* TomlReader::find(const std::string& key) const {
  return root_.at_path(key).node();
}

bool TomlReader::has(const std::string& key) const { return find(key) != nullptr; }

bool TomlReader::has_section(const std::string& section) const {
  const auto* n = find(section);
  return n && n->is_table();
}

double TomlReader::real(const std::string& key, double fallback, Range range) {
  used_.insert(key);
  const auto* n = find(key);
  if (!n) return fallback;
  double x;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) x = *v;
  else throw SceneError("scene key '" + key + "' = " + show(*n) + ": expected " + range.describe());
  if (!range.contains(x))
    throw SceneError("scene key '" + key + "' = " + show(*n) + ": allowed is " + range.describe());
  return x;
}

double TomlReader::real_required(const std::string& key, Range range) {
  if (!find(key)) throw SceneError("scene key '" + key + "' is required: " + range.describe());
  return real(key, 0.0, range);
}

int64_t TomlReader::integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) {
  used_.insert(key);
  const auto* n = find(key);
  if (!n) return fallback;
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n->is_integer()) throw SceneError("scene key '" + key + "' = " + show(*n) + ": expected " + allowed);
  const int64_t x = n->as_integer()->get();
  if (x < lo || x > hi) throw SceneError("scene key '" + key + "' = " + show(*n) + ": allowed is " + allowed);
  return x;
}

bool TomlReader::boolean(const std::string& key, bool fallback) {
  used_.insert(key);
  const auto* n = find(key);
  if (!n) return fallback;
  if (!n->is_boolean()) throw SceneError("scene key '" + key + "' = " + show(*n) + ": expected true or false");
  return n->as_boolean()->get();
}

std::string TomlReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  const std::string v = text(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  throw SceneError("scene key '" + key + "' = \"" + v + "\": allowed is one of " + list);
}

std::string TomlReader::text(const std::string& key, const std::string& fallback) {
  used_.insert(key);
  const auto* n = find(key);
  if (!n) return fallback;
  if (!n->is_string()) throw SceneError("scene key '" + key + "' = " + show(*n) + ": expected a string");
  return n->as_string()->get();
}

void TomlReader::reject_unknown_keys() const {
  std::vector<std::string> keys;
  collect_keys(root_, "", keys);
  for (const auto& k : keys)
    if (!used_.count(k))
      throw SceneError("scene key '" + k + "' is not known (see configs/README.md for the keys of each section)");
}

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set '" + assignment + "': expected section.key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word is a string
  }
  toml::table* t = &root;
  std::string rest = key;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    auto* node = t->get(part);
    if (!node) node = t->insert(part, toml::table{}).first->second.as_table();
    if (!node->is_table()) throw SceneError("--set '" + assignment + "': '" + part + "' is not a section");
    t = node->as_table();
  }
  t->insert_or_assign(rest, *parsed.get("v"));
}
}  // namespace mpcflow
