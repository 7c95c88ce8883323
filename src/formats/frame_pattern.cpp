// Frame file names from a "name.####" or "name.%04d" pattern (see frame_pattern.h).
#include "formats/frame_pattern.h"

#include <cstdio>

#include "common/input_error.h"

namespace gt::formats {

namespace {
bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

FramePattern::FramePattern(const std::string& pattern_in, const std::string& extension, const std::string& file,
                           const std::string& where) {
  const auto bad = [&](const std::string& what) {
    throw InputError(file, where,
                     "frame name pattern \"" + pattern_in + "\" " + what +
                         " (expected e.g. \"counting.####\" or \"counting.%04d\")");
  };
  if (extension.empty() || extension.find('.') != std::string::npos || extension.find('/') != std::string::npos)
    throw InputError(file, where, "internal: extension \"" + extension + "\" must be a bare name like exr");
  std::string pattern = pattern_in;
  if (ends_with(pattern, "." + extension)) pattern.resize(pattern.size() - extension.size() - 1);
  for (const char* other : {".exr", ".png", ".tif", ".tiff", ".jpg", ".jpeg"}) {
    if (ends_with(pattern, other)) bad(std::string("ends in ") + other + " but the output format is " + extension);
  }
  if (pattern.find('/') != std::string::npos) bad("contains '/': the folder is set separately");

  // Find exactly one token.
  size_t tok_begin = std::string::npos, tok_end = 0;
  int tokens = 0;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] == '#') {
      size_t j = i;
      while (j < pattern.size() && pattern[j] == '#') ++j;
      ++tokens;
      tok_begin = i;
      tok_end = j;
      width_ = static_cast<int>(j - i);
      i = j;
    } else if (pattern[i] == '%') {
      size_t j = i + 1;
      if (j < pattern.size() && pattern[j] == '%') {  // literal percent is not supported: keep names plain
        bad("contains \"%%\"");
      }
      int w = 0;
      bool zero = false;
      if (j < pattern.size() && pattern[j] == '0') {
        zero = true;
        ++j;
      }
      const size_t digits_begin = j;
      while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && j - digits_begin < 2) {
        w = 10 * w + (pattern[j] - '0');
        ++j;
      }
      if (j >= pattern.size() || pattern[j] != 'd') bad("has a '%' that is not %d or %0Nd");
      if (!zero && w != 0) bad("uses %Nd (space padding); write %0Nd");
      if (zero && w == 0) bad("uses %0d; write %0Nd with a width");
      ++tokens;
      tok_begin = i;
      tok_end = j + 1;
      width_ = w;
      i = j + 1;
    } else {
      ++i;
    }
  }
  if (tokens == 0) bad("has no frame number");
  if (tokens > 1) bad("has more than one frame number");
  if (width_ > 12) bad("pads the frame number to more than 12 digits");
  prefix_ = pattern.substr(0, tok_begin);
  suffix_ = pattern.substr(tok_end) + "." + extension;
  if (prefix_.empty() && suffix_.size() == extension.size() + 1) {
    // "####" alone is allowed (names like "0017.exr"), but a leading dot would hide the file.
  }
  if (!prefix_.empty() && prefix_[0] == '.') bad("starts with '.', which hides the files");
}

std::string FramePattern::file_name(int frame) const {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%0*d", width_, frame);
  return prefix_ + digits + suffix_;
}

std::string expand_frame_pattern(const std::string& pattern, int frame, const std::string& extension) {
  return FramePattern(pattern, extension).file_name(frame);
}

}  // namespace gt::formats
