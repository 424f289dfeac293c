#pragma once
// Typed, range-checked access to a scene's TOML table. Every key read is recorded, so keys the
// program does not know are reported (a misspelt key must not be silently ignored).
// Errors name the key, the value given and what is allowed.
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include <toml++/toml.h>
#include "src/scene/scene.hpp"

namespace mpcflow {

// Closed or open interval for a numeric key; `what` describes it for error messages.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0.0, 1e300, true, false}; }
  static Range non_negative() { return {0.0, 1e300, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double x) const;
  std::string describe() const;
};

class TomlReader {
 public:
  explicit TomlReader(const toml::table& root) : root_(root) {}
  bool has(const std::string& key) const;
  bool has_section(const std::string& section) const;
  double real(const std::string& key, double fallback, Range range);
  double real_required(const std::string& key, Range range);
  int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi);
  bool boolean(const std::string& key, bool fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  std::string text(const std::string& key, const std::string& fallback);
  // Throws SceneError naming the first key present in the file that nothing read.
  void reject_unknown_keys() const;

 private:
  const toml::node* find(const std::string& key) const;
  const toml::table& root_;
  std::set<std::string> used_;
};

// Applies a "section.key=value" override; the value is parsed as a TOML value (numbers,
// booleans, quoted or bare strings).
void apply_override(toml::table& root, const std::string& assignment);

// Parses and validates; throws SceneError naming the key, value and what is allowed.
Scene parse_scene(const toml::table& table);
}  // namespace mpcflow
