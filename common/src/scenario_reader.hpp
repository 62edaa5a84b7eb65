#pragma once
// Reading a scenario file: typed values from YAML nodes, and errors that name the file, the line, the field and the
// value. Internal to swirl_core (scenario.cpp, scenario_checks.cpp).

#include "show_number.hpp"
#include "swirl/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <sstream>
#include <string>

namespace swirl::detail {

inline std::string show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

inline std::string showVec(const Vec3& v, int dim) {
  std::ostringstream s;
  s.precision(10);
  s << "[";
  for (int i = 0; i < dim; ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

/// Reads typed values from YAML nodes, and throws ScenarioError naming file, line, field and value.
class Reader {
 public:
  Reader(std::string source, int dimension) : source_(std::move(source)), dimension_(dimension) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    throw ScenarioError(source_, line(node), field, show(node), message);
  }
  [[noreturn]] void failValue(const YAML::Node& node, const std::string& field, const std::string& value,
                              const std::string& message) const {
    throw ScenarioError(source_, line(node), field, value, message);
  }
  static int line(const YAML::Node& node) { return node.IsDefined() ? node.Mark().line + 1 : 0; }

  void requireMap(const YAML::Node& node, const std::string& field, std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, field, "must be a mapping");
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, field, "every key must be a plain name");
      const std::string key = it->first.as<std::string>();
      const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return key == k; });
      if (!known) {
        std::string list;
        for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
        throw ScenarioError(source_, line(it->first), join(field, key), "'" + key + "'",
                            "unknown key; expected one of: " + list);
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) fail(node, field, "must be a finite number");
    return v;
  }
  double positive(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(v > 0.0)) fail(node, field, "must be > 0");
    return v;
  }
  double nonNegative(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (v < 0.0) fail(node, field, "must be >= 0");
    return v;
  }
  /// A speed limit: a positive number, or `none` / null for no limit.
  double limit(const YAML::Node& node, const std::string& field) const {
    if (node.IsNull() || (node.IsScalar() && node.Scalar() == "none")) return kUnlimited;
    return positive(node, field);
  }
  int integer(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be an integer");
    long long v = 0;
    if (!YAML::convert<long long>::decode(node, v)) fail(node, field, "must be an integer");
    if (v < 0 || v > 2147483647LL) fail(node, field, "must be in [0, 2147483647]");
    return static_cast<int>(v);
  }
  bool boolean(const YAML::Node& node, const std::string& field) const {
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) fail(node, field, "must be true or false");
    return v;
  }
  std::string word(const YAML::Node& node, const std::string& field, std::initializer_list<const char*> allowed) const {
    if (!node.IsScalar()) fail(node, field, "must be a word");
    const std::string v = node.Scalar();
    std::string list;
    for (const char* k : allowed) {
      if (v == k) return v;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    fail(node, field, "must be one of: " + list);
  }
  /// A point or vector with exactly `dimension` components; z = 0 in 2-D.
  Vec3 vec(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != dimension_)
      fail(node, field, "must be a list of " + std::to_string(dimension_) + " numbers");
    Vec3 v = Vec3::Zero();
    for (int i = 0; i < dimension_; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  Vec3 vec3(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, field, "must be a list of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  const std::string& source() const { return source_; }
  int dimension() const { return dimension_; }

 private:
  std::string source_;
  int dimension_;
};

/// The checks across a parsed scenario's parts (ids, bounds, obstacles, other agents, eq. 3, the step); throws
/// ScenarioError, and adds warnings to s.warnings.
void validate(const Reader& r, const YAML::Node& root, Scenario& s);

}  // namespace swirl::detail
