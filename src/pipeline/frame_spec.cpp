// --frames parser (see frame_spec.h).
#include "pipeline/frame_spec.h"

#include <algorithm>
#include <cctype>

#include "common/input_error.h"

namespace gt::pipeline {

namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::vector<int> parse_frame_spec(const std::string& spec, int first, int last, const std::string& where) {
  const std::string hint = " (expected N, A-B, A-BxS or A-B:S, comma-separated, e.g. 1-48x2,60)";
  const auto bad = [&](const std::string& item, const std::string& what) {
    throw InputError("", where, "\"" + item + "\": " + what);
  };
  if (trim(spec).empty()) throw InputError("", where, "empty frame list" + hint);
  if (first > last) throw InputError("", where, "the sequence has no frames to select");

  std::vector<int> frames;
  size_t start = 0;
  while (start <= spec.size()) {
    size_t comma = spec.find(',', start);
    if (comma == std::string::npos) comma = spec.size();
    const std::string item = trim(spec.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) throw InputError("", where, "empty item in \"" + spec + "\"" + hint);

    // Reads a non-negative integer at pos; returns -1 if none.
    size_t pos = 0;
    const auto number = [&](const char* what_for) -> long long {
      size_t b = pos;
      while (pos < item.size() && std::isdigit(static_cast<unsigned char>(item[pos]))) ++pos;
      if (pos == b) {
        if (b < item.size() && item[b] == '-') bad(item, std::string("negative ") + what_for + hint);
        bad(item, std::string("expected a number for the ") + what_for + hint);
      }
      if (pos - b > 9) bad(item, std::string(what_for) + " is too large");
      return std::stoll(item.substr(b, pos - b));
    };
    const long long a = number("frame");
    long long b = a, step = 1;
    if (pos < item.size()) {
      if (item[pos] != '-') bad(item, "unexpected '" + std::string(1, item[pos]) + "'" + hint);
      ++pos;
      b = number("range end");
      if (pos < item.size()) {
        if (item[pos] != 'x' && item[pos] != ':') bad(item, "unexpected '" + std::string(1, item[pos]) + "'" + hint);
        ++pos;
        step = number("step");
        if (step == 0) bad(item, "step must be at least 1");
      }
      if (pos != item.size()) bad(item, "unexpected text after the range" + hint);
      if (b < a) bad(item, "reversed range: write " + std::to_string(b) + "-" + std::to_string(a));
    }
    for (long long f : {a, b}) {
      if (f < first || f > last) {
        bad(item, "frame " + std::to_string(f) + " is outside the sequence's frames " + std::to_string(first) + "-" +
                      std::to_string(last));
      }
    }
    for (long long f = a; f <= b; f += step) frames.push_back(static_cast<int>(f));
    if (comma == spec.size()) break;
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

}  // namespace gt::pipeline
