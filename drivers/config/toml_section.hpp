// One [section] of a TOML scenario file, read strictly: every read is
// type-checked, and a key nobody reads is an error naming the file, the
// section and the key, with the nearest known key as a suggestion. Shared by
// every program reading a scenario: the plant (plant/plant_config.cpp), the
// controller (hil/controller/controller_config.cpp) and the runner
// (hil/lib/scenario.cpp); `Error` is the exception type each throws
// (constructible from std::string). Every message starts with
// "<source>: <section>.<key>: ". Parse the file with toml_file.hpp.
//
// Two ways to declare the keys:
//   TomlSection(root, "plant", file, {"step_s", ...})   known keys up front:
//       unknown keys are reported by the constructor;
//   TomlSection(root, "pacing", file, /*strict=*/true)  the keys read are the
//       known ones: finish() reports the first key never read (strict) or
//       does nothing (a shared section other programs read too).
// Setup path only (allocates, throws).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <toml++/toml.h>

namespace hil::config {

namespace toml_detail {

/// Levenshtein distance between two keys (for the did-you-mean suggestion).
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// `v` with 10 significant digits, as the messages show numbers.
inline std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

/// "a string", "an integer", ...: the TOML type of `n` for a message.
inline std::string type_of(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

}  // namespace toml_detail

/// A strict reader of one [section]; every read of an absent key returns
/// the default it is given, so each default lives with its struct.
/// Setup path only: reads allocate and throw Error; not cycle-safe.
template <class Error>
class TomlSection {
 public:
  /// Known keys up front: throws Error for a key of the section not in `known`,
  /// or if `name` exists in `root` but is not a table. `root` must outlive this.
  TomlSection(const toml::table& root, std::string name, std::string source, std::set<std::string> known)
      : name_(std::move(name)), source_(std::move(source)), known_(std::move(known)), declared_(true) {
    open(root);
    for (const auto& [k, v] : *table_or_empty()) {
      const std::string key(k.str());
      if (!known_.count(key)) unknown(key);
    }
  }
  /// Keys learnt from the reads; finish() checks them if `strict`. Throws
  /// Error if `name` exists in `root` but is not a table. Only a bool binds
  /// here, so a one-key list `{"step_s"}` selects the constructor above
  /// (a plain `bool` parameter would take the pointer).
  template <class Bool>
    requires std::same_as<Bool, bool>
  TomlSection(const toml::table& root, std::string name, std::string source, Bool strict)
      : name_(std::move(name)), source_(std::move(source)), strict_(strict) {
    open(root);
  }

  /// Strict learning sections: throws Error for the first key never read.
  void finish() const {
    if (declared_ || !strict_ || !table_) return;
    for (const auto& [k, v] : *table_) {
      const std::string key(k.str());
      if (!known_.count(key)) unknown(key);
    }
  }

  /// Throws Error("<source>: <section>.<key>: <why>").
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw Error(source_ + ": " + name_ + "." + key + ": " + why);
  }

  /// The node of `key`, or nullptr if absent; marks `key` as read. Throws
  /// Error ("internal") for a key not declared to the first constructor.
  const toml::node* get(const std::string& key) const {
    if (declared_ && !known_.count(key)) throw Error("internal: " + name_ + "." + key + " not declared");
    if (!declared_) known_.insert(key);
    return table_ ? table_->get(key) : nullptr;
  }
  /// Whether `key` is present (and marks it as read).
  bool has(const std::string& key) const { return get(key) != nullptr; }

  /// A finite number (TOML integer or float; the unit is the key's), or `def`
  /// if absent. Throws Error for another type or a non-finite value.
  double number(const std::string& key, double def) const {
    const toml::node* n = get(key);
    if (!n) return def;
    if (!(n->is_floating_point() || n->is_integer())) fail(key, "expected a number, got " + toml_detail::type_of(*n));
    const double v = n->value<double>().value();
    if (!std::isfinite(v)) fail(key, "must be finite (got " + toml_detail::fmt(v) + ")");
    return v;
  }
  /// number(), and throws Error unless > 0.
  double positive(const std::string& key, double def) const {
    const double v = number(key, def);
    if (!(v > 0.0)) fail(key, "must be > 0 (got " + toml_detail::fmt(v) + ")");
    return v;
  }
  /// number(), and throws Error unless >= 0.
  double non_negative(const std::string& key, double def) const {
    const double v = number(key, def);
    if (!(v >= 0.0)) fail(key, "must be >= 0 (got " + toml_detail::fmt(v) + ")");
    return v;
  }
  /// A TOML integer in [lo, hi], or `def` if absent (not range-checked).
  /// Throws Error for another type (a float too) or a value out of range.
  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = get(key);
    if (!n) return def;
    if (!n->is_integer()) fail(key, "expected an integer, got " + toml_detail::type_of(*n));
    const std::int64_t v = n->value<std::int64_t>().value();
    if (v < lo || v > hi)
      fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(v) + ")");
    return v;
  }
  /// true/false, or `def` if absent. Throws Error for another type.
  bool boolean(const std::string& key, bool def) const {
    const toml::node* n = get(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(key, "expected true or false, got " + toml_detail::type_of(*n));
    return n->value<bool>().value();
  }
  /// A string, one of `allowed` unless that is empty, or `def` if absent.
  /// Throws Error for another type or a value not allowed.
  std::string text(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) const {
    const toml::node* n = get(key);
    if (!n) return def;
    if (!n->is_string()) fail(key, "expected a string, got " + toml_detail::type_of(*n));
    std::string v = n->value<std::string>().value();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      fail(key, "\"" + v + "\" is not one of " + list);
    }
    return v;
  }
  /// An array of finite numbers (of `size` elements unless 0), or `def` if
  /// absent. Throws Error for another type, a non-number or non-finite
  /// element, or a wrong length.
  std::vector<double> list(const std::string& key, const std::vector<double>& def, std::size_t size = 0) const {
    const toml::node* n = get(key);
    if (!n) return def;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "expected an array of numbers, got " + toml_detail::type_of(*n));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (!(e.is_floating_point() || e.is_integer()))
        fail(key, "element " + std::to_string(i) + ": expected a number, got " + toml_detail::type_of(e));
      const double v = e.value<double>().value();
      if (!std::isfinite(v)) fail(key, "element " + std::to_string(i) + " must be finite");
      out.push_back(v);
    }
    if (size && out.size() != size)
      fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(out.size()));
    return out;
  }
  /// list() of exactly N numbers as an array.
  template <std::size_t N>
  std::array<double, N> fixed(const std::string& key, const std::array<double, N>& def) const {
    const auto v = list(key, std::vector<double>(def.begin(), def.end()), N);
    std::array<double, N> out{};
    std::copy(v.begin(), v.end(), out.begin());
    return out;
  }
  /// list() of exactly N numbers as an Eigen vector.
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& key, const Eigen::Matrix<double, N, 1>& def) const {
    const auto v = list(key, std::vector<double>(def.data(), def.data() + N), static_cast<std::size_t>(N));
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = v[static_cast<std::size_t>(i)];
    return out;
  }

 private:
  void open(const toml::table& root) {
    const toml::node* node = root.get(name_);
    if (!node) return;
    table_ = node->as_table();
    if (!table_) throw Error(source_ + ": [" + name_ + "] must be a table");
  }
  const toml::table* table_or_empty() const {
    static const toml::table empty;
    return table_ ? table_ : &empty;
  }
  [[noreturn]] void unknown(const std::string& key) const {
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& cand : known_) {
      const std::size_t d = toml_detail::edit_distance(key, cand);
      if (d < best_d) best_d = d, best = cand;
    }
    std::string msg = source_ + ": " + name_ + "." + key + ": unknown key";
    if (best_d <= std::max<std::size_t>(2, key.size() / 3)) {
      msg += "; did you mean " + best + "?";
    } else {
      msg += " (known:";
      for (const auto& c : known_) msg += " " + c;
      msg += ")";
    }
    throw Error(msg);
  }

  std::string name_;
  std::string source_;
  mutable std::set<std::string> known_;
  bool declared_ = false;
  bool strict_ = false;
  const toml::table* table_ = nullptr;
};

}  // namespace hil::config
