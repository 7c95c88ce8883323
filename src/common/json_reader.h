// The one reader for the JSON files people edit (scene, gesture library, decoding library, render
// settings). An Object remembers every key it was asked about, and finish() reports the first key nobody
// asked for (pbrt-v4's ParameterDictionary::ReportUnused, Mitsuba 3's unqueried-property error), so a typo
// is never silently ignored and the allowed keys are exactly the ones the parser reads. Ranges are
// declared where a value is read. Every error is InputError(file, JSON pointer, what): one message form,
// "file: /json/pointer: what", with quoted input escaped (common/printable.h).
#pragma once

#include "common/input_error.h"
#include "common/name_table.h"

#include <Imath/ImathVec.h>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gt::json {

// A numeric interval: [lo, hi], with either end open. describe() prints it as messages show it.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static constexpr Range any() { return {}; }
  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static constexpr Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
  bool contains(double v) const;
  std::string describe() const;
};

class Object;
class Array;

// One value at a JSON pointer of a file. Cheap to copy; refers to the document, which must outlive it.
class Value {
 public:
  Value(const nlohmann::json& j, std::string file, std::string pointer);

  const nlohmann::json& raw() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  [[noreturn]] void fail(const std::string& what) const;

  bool is_null() const { return j_->is_null(); }
  bool is_bool() const { return j_->is_boolean(); }
  bool is_number() const { return j_->is_number(); }
  bool is_string() const { return j_->is_string(); }
  bool is_object() const { return j_->is_object(); }
  bool is_array() const { return j_->is_array(); }

  // A finite number in `range`; `unit` (e.g. "deg") follows the range in the message.
  double number(const Range& range = Range::any(), std::string_view unit = {}) const;
  // An integral number (5 or 5.0) in [lo, hi].
  long long integer(long long lo, long long hi) const;
  bool boolean() const;
  std::string string() const;
  std::string nonempty_string(std::string_view what = "a non-empty string") const;
  // One of the table's names; the message lists them all.
  template <class E, std::size_t N>
  E choice(const NameTable<E, N>& table) const {
    const std::string s = string();
    if (const auto v = parse_name(table, s)) return *v;
    fail("expected " + names_list(table) + ", got " + describe(*j_));
  }
  // [x, y, z], each a finite number in `each`.
  Imath::V3d vec3(const Range& each = Range::any()) const;
  Object object() const;  // fails unless an object
  Array array() const;    // fails unless an array

  // "number 5", "string \"abc\"" (escaped, cut): how messages show a value that has the wrong type.
  static std::string describe(const nlohmann::json& j);

 private:
  const nlohmann::json* j_;
  std::string file_, pointer_;
};

// A JSON object whose keys are read through it. Keys asked about by has(), find() or at() are known;
// finish() throws for the first other key: `unknown key "k" (allowed: a, b, c)`.
class Object {
 public:
  Object(const Value& v);  // fails unless v is an object
  const std::string& file() const { return self_.file(); }
  const std::string& pointer() const { return self_.pointer(); }
  const Value& self() const { return self_; }
  [[noreturn]] void fail(const std::string& what) const { self_.fail(what); }

  bool has(std::string_view key);
  std::optional<Value> find(std::string_view key);
  // A required key; missing: `missing (expected WHAT)` at pointer/key, naming keys nobody asked for yet
  // (a misspelt required key is reported as itself, not as the key it should have been).
  Value at(std::string_view key, std::string_view what);
  // Keys that are known but carry nothing the parser reads (comments such as "description").
  void allow(std::initializer_list<std::string_view> keys);
  // Fails on the first key (in the document's order) that was never asked about.
  void finish() const;

 private:
  void note(std::string_view key);
  std::string pointer_of(std::string_view key) const;
  Value self_;
  std::vector<std::string> asked_;
};

class Array {
 public:
  Array(const Value& v);  // fails unless v is an array
  std::size_t size() const { return self_.raw().size(); }
  bool empty() const { return size() == 0; }
  Value operator[](std::size_t i) const;
  const Value& self() const { return self_; }
  [[noreturn]] void fail(const std::string& what) const { self_.fail(what); }
  // Fails unless the array has exactly n elements: "expected WHAT".
  const Array& expect_size(std::size_t n, std::string_view what) const;

 private:
  Value self_;
};

// A JSON file people edit: InputError(path, "line L column C", parser message) on a syntax error, or
// (path, "", "cannot open: <reason>" / "not a regular file" / outside the roots / over file_mb): the file is
// opened once and checked as opened (common/input_policy.h open_confined).
nlohmann::json read_file(const std::string& path);
// The same for text already in memory; `source` names it in messages.
nlohmann::json parse_text(const std::string& text, const std::string& source);

// The root value of a document read from `file`.
inline Value root(const nlohmann::json& doc, const std::string& file) { return Value(doc, file, ""); }

}  // namespace gt::json
