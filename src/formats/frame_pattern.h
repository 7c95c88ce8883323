// Frame file names: "counting.####" + frame 17 + format exr -> "counting.0017.exr". The number of '#'
// is the zero-padded width; printf-like "%04d" (or "%d") is accepted too. The extension comes from the
// output format. Blender/Nuke-style padding, so sequences load as one clip in compositors.
#pragma once

#include <string>

namespace gt::formats {

class FramePattern {
 public:
  // pattern: exactly one frame token (a run of '#', or %d / %0Nd), no '/'. extension: "exr" or "png"
  // (no dot). A pattern that already ends in ".<extension>" is accepted; another image extension
  // (".png" for exr output) is an error. Errors throw InputError(file, where, ...).
  FramePattern(const std::string& pattern, const std::string& extension, const std::string& file = "",
               const std::string& where = "/output/name");

  // "counting.0017.exr". Frames wider than the padding print in full (12345 with #### -> 12345).
  std::string file_name(int frame) const;

  int width() const { return width_; }  // 0 for "%d"

 private:
  std::string prefix_, suffix_;  // suffix includes ".<extension>"
  int width_ = 0;
};

// One-shot form of FramePattern(pattern, extension).file_name(frame).
std::string expand_frame_pattern(const std::string& pattern, int frame, const std::string& extension);

}  // namespace gt::formats
