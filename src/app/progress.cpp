// Progress bar / per-frame log lines (see progress.h).
#include "app/progress.h"

#include "common/printable.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace gt::app {

Progress::Progress(int total, std::FILE* out, std::optional<bool> tty)
    : out_(out),
      tty_(tty ? *tty : (::isatty(::fileno(out)) != 0)),
      total_(std::max(total, 0)),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

void Progress::draw_bar_locked() {
  constexpr int kWidth = 30;
  const int finished = done_ + skipped_;
  const double frac = total_ > 0 ? static_cast<double>(finished) / total_ : 1.0;
  const int fill = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<size_t>(fill), '#');
  bar.resize(kWidth, '.');
  // ETA from wall-clock elapsed per rendered frame: correct also when frames overlap in time.
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int remaining = total_ - finished;
  const std::string eta = done_ > 0 ? format_duration(elapsed / done_ * remaining) : "--:--";
  std::fprintf(out_, "\r[%s] %d/%d frames %3d%%  last %.1f s  ETA %s\x1b[K", bar.c_str(), finished, total_,
               static_cast<int>(std::lround(frac * 100)), last_seconds_, eta.c_str());
  std::fflush(out_);
}

void Progress::frame_done(int frame, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  ++done_;
  last_seconds_ = seconds;
  if (tty_)
    draw_bar_locked();
  else
    std::fprintf(out_, "frame %d done %.3f s\n", frame, seconds);  // ms: logs time frames of a fraction of a second
}

void Progress::frame_skipped(int frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  ++skipped_;
  if (tty_)
    draw_bar_locked();
  else
    std::fprintf(out_, "frame %d skipped (exists)\n", frame);
}

void Progress::message(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_ && !finished_) std::fprintf(out_, "\r\x1b[K");
  // Messages carry paths and names from the scene (a frame failure names its file): escaped and cut
  // like every error (common/printable.h, issue 18) so they cannot move the cursor or split the line.
  std::fprintf(out_, "%s\n", printable_cut(line, 2000).c_str());
  if (tty_ && !finished_ && done_ + skipped_ > 0) draw_bar_locked();
  std::fflush(out_);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (tty_ && done_ + skipped_ > 0) std::fprintf(out_, "\n");
  std::fflush(out_);
}

}  // namespace gt::app
