// The JSON reader of common/json_reader.h: typed reads with declared ranges, key tracking per object,
// and file/text parsing whose syntax errors say line and column (what an editor shows).
#include "common/json_reader.h"

#include "common/input_policy.h"
#include "common/printable.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gt::json {
namespace {

// RFC 6901: "~" and "/" in a key are written "~0" and "~1".
std::string escape_pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void line_column(const std::string& text, size_t offset, size_t& line, size_t& col) {
  line = 1;
  col = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
}

}  // namespace

bool Range::contains(double v) const {
  if (v < lo || v > hi) return false;
  if (lo_open && v == lo) return false;
  if (hi_open && v == hi) return false;
  return true;
}

std::string Range::describe() const {
  const auto end = [](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    return format_number(v);
  };
  return std::string(lo_open ? "(" : "[") + end(lo) + ", " + end(hi) + (hi_open ? ")" : "]");
}

Value::Value(const nlohmann::json& j, std::string file, std::string pointer)
    : j_(&j), file_(std::move(file)), pointer_(std::move(pointer)) {}

void Value::fail(const std::string& what) const { throw InputError(file_, pointer_.empty() ? "/" : pointer_, what); }

std::string Value::describe(const nlohmann::json& j) {
  if (j.is_string()) return "string " + quote(j.get_ref<const std::string&>(), 40);
  // dump() escapes control characters; strings nested in arrays or objects may still hold invalid
  // UTF-8, which dump() would refuse: replace those bytes.
  std::string d = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (d.size() > 40) d = d.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + printable(d);
}

double Value::number(const Range& range, std::string_view unit) const {
  if (!j_->is_number()) fail("expected a number, got " + describe(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  if (!range.contains(v)) {
    std::string what = "expected a number in " + range.describe();
    if (!unit.empty()) what += " " + std::string(unit);
    fail(what + ", got " + format_number(v));
  }
  return v;
}

long long Value::integer(long long lo, long long hi) const {
  if (!j_->is_number()) fail("expected an integer, got " + describe(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) fail("expected an integer, got " + describe(*j_));
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j_->dump());
  // Unsigned 64-bit values above 2^63 are out of any range asked here; read exactly otherwise.
  if (j_->is_number_integer()) return j_->get<long long>();
  return static_cast<long long>(v);
}

bool Value::boolean() const {
  if (!j_->is_boolean()) fail("expected true or false, got " + describe(*j_));
  return j_->get<bool>();
}

std::string Value::string() const {
  if (!j_->is_string()) fail("expected a string, got " + describe(*j_));
  return j_->get<std::string>();
}

std::string Value::nonempty_string(std::string_view what) const {
  if (!j_->is_string() || j_->get_ref<const std::string&>().empty())
    fail("expected " + std::string(what) + ", got " + describe(*j_));
  return j_->get<std::string>();
}

Imath::V3d Value::vec3(const Range& each) const {
  if (!j_->is_array() || j_->size() != 3) fail("expected an array of 3 numbers, got " + describe(*j_));
  Imath::V3d v;
  for (int i = 0; i < 3; ++i) v[i] = Value((*j_)[i], file_, pointer_ + "/" + std::to_string(i)).number(each);
  return v;
}

Object Value::object() const { return Object(*this); }
Array Value::array() const { return Array(*this); }

Object::Object(const Value& v) : self_(v) {
  if (!v.is_object()) v.fail("expected an object, got " + Value::describe(v.raw()));
}

void Object::note(std::string_view key) {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
}

std::string Object::pointer_of(std::string_view key) const { return pointer() + "/" + escape_pointer_token(key); }

bool Object::has(std::string_view key) {
  note(key);
  return self_.raw().contains(key);
}

std::optional<Value> Object::find(std::string_view key) {
  note(key);
  const auto it = self_.raw().find(key);
  if (it == self_.raw().end()) return std::nullopt;
  return Value(*it, file(), pointer_of(key));
}

Value Object::at(std::string_view key, std::string_view what) {
  if (auto v = find(key)) return *v;
  std::string unread;
  for (auto it = self_.raw().begin(); it != self_.raw().end(); ++it)
    if (std::find(asked_.begin(), asked_.end(), it.key()) == asked_.end())
      unread += (unread.empty() ? "" : ", ") + quote(it.key(), 40);
  std::string msg = "missing (expected " + std::string(what) + ")";
  if (!unread.empty()) msg += "; keys not read here: " + unread;
  throw InputError(file(), pointer_of(key), msg);
}

void Object::allow(std::initializer_list<std::string_view> keys) {
  for (auto k : keys) note(k);
}

void Object::finish() const {
  for (auto it = self_.raw().begin(); it != self_.raw().end(); ++it) {
    if (std::find(asked_.begin(), asked_.end(), it.key()) != asked_.end()) continue;
    std::string list;
    for (const auto& a : asked_) list += (list.empty() ? "" : ", ") + a;
    throw InputError(file(), pointer_of(it.key()), "unknown key " + quote(it.key(), 40) + " (allowed: " + list + ")");
  }
}

Array::Array(const Value& v) : self_(v) {
  if (!v.is_array()) v.fail("expected an array, got " + Value::describe(v.raw()));
}

Value Array::operator[](std::size_t i) const {
  return Value(self_.raw()[i], self_.file(), self_.pointer() + "/" + std::to_string(i));
}

const Array& Array::expect_size(std::size_t n, std::string_view what) const {
  if (size() != n) fail("expected " + std::string(what) + ", got " + Value::describe(self_.raw()));
  return *this;
}

nlohmann::json parse_text(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    size_t line, col;
    line_column(text, e.byte, line, col);
    std::string msg = e.what();
    const auto pos = msg.find("syntax error");
    if (pos != std::string::npos) msg = msg.substr(pos);
    throw InputError(source, "line " + std::to_string(line) + " column " + std::to_string(col), "invalid JSON: " + msg);
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double ("1e999", which is how some writers spell infinity) is reported
    // by nlohmann as out_of_range 406 without a byte offset: point at the token instead.
    std::string msg = e.what();
    if (const auto pos = msg.find("] "); pos != std::string::npos) msg = msg.substr(pos + 2);
    std::string where;
    if (const auto q = msg.find('\''); q != std::string::npos) {
      const std::string token = msg.substr(q + 1, msg.find('\'', q + 1) - q - 1);
      if (const size_t at = token.empty() ? std::string::npos : text.find(token); at != std::string::npos) {
        size_t line, col;
        line_column(text, at, line, col);
        where = "line " + std::to_string(line) + " column " + std::to_string(col);
      }
    }
    throw InputError(source, where, "invalid JSON: " + msg + (e.id == 406 ? " (expected a finite number)" : ""));
  }
}

nlohmann::json read_file(const std::string& path) {
  // Opened once and checked as opened (issue 18): a regular file (a FIFO or device would block or never
  // end) inside the allowed roots, of bounded size.
  return parse_text(read_confined_file(path), path);
}

}  // namespace gt::json
