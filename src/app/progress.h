// Render progress on stderr. On a terminal: one self-overwriting bar with frames done, percentage,
// last frame time and ETA (carriage return). Otherwise (logs, farms, CI): one line per frame,
// "frame 17 done 3.2 s". Thread-safe. Hand-written: Debian ships no small C++ progress library.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>

namespace gt::app {

class Progress {
 public:
  // total: frames this run will handle (rendered + skipped). tty: force a mode (tests); default
  // isatty(fileno(out)).
  explicit Progress(int total, std::FILE* out = stderr, std::optional<bool> tty = std::nullopt);
  ~Progress();  // finish() if not yet called

  void frame_done(int frame, double seconds);  // rendered and written
  void frame_skipped(int frame);               // --skip-existing: counts as done, not in the ETA
  // A warning or note that must not be overwritten by the bar: clears the bar line, prints, redraws.
  void message(const std::string& line);
  // Ends the bar line on a terminal ("\n"); later calls print nothing further.
  void finish();

  // "1:05:07" / "4:07" formatting used for ETA (exposed for tests).
  static std::string format_duration(double seconds);

 private:
  void draw_bar_locked();

  std::mutex mutex_;
  std::FILE* out_;
  bool tty_;
  int total_;
  int done_ = 0, skipped_ = 0;
  double last_seconds_ = 0.0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gt::app
