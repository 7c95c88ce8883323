// Streaming decoder: completion detector + snapshot + best fit (paper sections 4-5).
#include "decode/stream_decoder.h"

#include "common/input_error.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace gt::decode {
namespace {

bool finite(const Landmarks& p) {
  for (const auto& v : p)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  return true;
}

// Settle mode's stillness test (issue 16). The hand is still when no digit's distal half (thumb MCP, IP,
// tip; finger PIP, DIP, tip, averaged) has moved, relative to the palm, by more than kStillSigmas times
// the tracker's noise over the last kStillSpan observations. The noise is measured on the input itself:
// bone lengths are constant on a real hand, so their spread over the last ~kNoiseWindow observations is
// landmark noise alone (a bone length differs by two landmarks' noise along the bone: sigma * sqrt 2),
// whatever the hand does. "Relative to the palm" = to the mean of the six landmarks on the rigid palm
// (wrist, thumb CMC, four knuckles), translation only: against the wrist alone, the wrist's own noise
// entered every digit's motion undivided; against the palm frame, the frame's rotation noise (from the
// knuckles) doubled it. For a still hand under the test's noise model (AR(1) jitter, 1-5 mm, 2 % outlier
// frames; hands 0.6-1.5x, 40 hands x 160 observations) that motion measures a median 2.0, 90th percentile
// 3.0, 95th 3.4 and 99th 4.3 noise sigmas whatever the noise level (against the wrist: 2.5, 3.7, 4.1,
// 5.0). kStillSigmas is the 95th percentile, the rule the wrist-relative version used (4 there): 19 still
// observations in 20 pass, and a moving finger covers many noise widths in 3 observations except when the
// noise is as large as its speed (5 mm jitter against 2-3 mm per observation on a small hand), which is
// where settle mode still errs (docs/decoding.md). A hand turning as a whole counts as moving and commits
// once it stops turning.
constexpr double kStillSigmas = 3.4;
constexpr int kNoiseWindow = 32;

void fill(DecodeEvent& e, BestFit fit, const ReadingSettings& r) {
  apply_min_margin(fit, r.min_margin);
  e.label = fit.label;
  e.margin = fit.margin;
  e.runner_up = fit.runner_up;
  e.fingers_matched = fit.fingers_matched;
  e.finger_error_deg = fit.finger_error_deg;
}

}  // namespace

StreamDecoder::StreamDecoder(DecodingLibrary lib, DetectorSettings s, ReadingSettings r)
    : lib_(std::move(lib)), reading_(r), settings_(s), detector_(s), detail_(shape_detail_for(lib_)) {
  std::vector<std::string> labels;
  for (const auto& g : lib_.gestures) {
    const auto it = std::find(labels.begin(), labels.end(), g.label);
    label_of_.push_back(int(it - labels.begin()));
    if (it == labels.end()) labels.push_back(g.label);
  }
  labels_ = labels.size();
  drops_.assign(labels_ * labels_, 0);
  for (size_t i = 0; i < lib_.gestures.size(); ++i)
    for (size_t j = 0; j < lib_.gestures.size(); ++j)
      if (j < lib_.gestures[i].refines.size() && lib_.gestures[i].refines[j] && label_of_[i] != label_of_[j])
        drops_[size_t(label_of_[i]) * labels_ + size_t(label_of_[j])] = 1;
  if (settings_.settle_frames > 0) {
    answers_.assign(size_t(settings_.settle_frames), -2);
    still_.assign(size_t(settings_.settle_frames), 0);
  }
  current_.label = kUnknownGesture;
  current_.finger_error_deg.fill(std::nan(""));
}

std::optional<DecodeEvent> StreamDecoder::observe(const Landmarks& positions) {
  const long long index = observations_++;
  if (!finite(positions)) return std::nullopt;
  if (settings_.settle_frames > 0) return observe_settling(positions, index);
  // The detector follows angles only; the snapshot is read again in full when a completion needs it.
  const HandShape shape = hand_shape(positions, reading_.up, ShapeDetail::Angles);
  if (!shape.valid) return std::nullopt;
  const CompletionCause cause = detector_.observe(shape);
  DecodeEvent e = current_;
  e.snapshot = false;
  e.cause = CompletionCause::None;
  e.observation = index;
  if (cause != CompletionCause::None) {
    // The joint stopped, turned or changed pace between the previous observation and this one: the previous
    // shape is the completed gesture (with no hold, this one is already on its way to the next).
    const Landmarks& snap = cause == CompletionCause::Start || !has_previous_ ? positions : previous_;
    fill(e, best_fit(lib_, hand_shape(snap, reading_.up, detail_)), reading_);
    e.snapshot = true;
    e.cause = cause;
  }
  previous_ = positions;
  has_previous_ = true;
  current_ = e;
  return e;
}

std::optional<DecodeEvent> StreamDecoder::observe_settling(const Landmarks& positions, long long index) {
  recent_[size_t(recent_count_ % 3)] = positions;
  ++recent_count_;
  Landmarks filtered = positions;
  if (recent_count_ >= 3)
    for (int i = 0; i < kLandmarks; ++i)
      for (int k = 0; k < 3; ++k) {
        const double a = recent_[0][i][k], b = recent_[1][i][k], c = recent_[2][i][k];
        filtered[i][k] = std::max(std::min(a, b), std::min(std::max(a, b), c));
      }
  const HandShape shape = hand_shape(filtered, reading_.up, detail_);
  if (!shape.valid) return std::nullopt;
  // Stillness: the input's noise from bone lengths, then each digit's distal motion against it.
  Landmarks& rel = relative_[size_t(relative_count_ % relative_.size())];
  Imath::V3d ref = filtered[kWristLandmark] + filtered[chain_landmark(0, 0)];
  for (int f = 1; f < kFingers; ++f) ref += filtered[chain_landmark(f, 0)];
  ref /= 6;
  for (int i = 0; i < kLandmarks; ++i) rel[i] = (filtered[i] - ref) / shape.frame.size;
  ++relative_count_;
  double variance = 0;
  const double alpha = 1.0 / double(std::min<long long>(++bone_count_, kNoiseWindow));
  for (int d = 0, b = 0; d < kFingers; ++d)
    for (int k = 0; k < 4; ++k, ++b) {
      const int from = k == 0 ? kWristLandmark : chain_landmark(d, k - 1);
      const double dev = (rel[chain_landmark(d, k)] - rel[from]).length() - bone_mean_[size_t(b)];
      bone_mean_[size_t(b)] += alpha * dev;
      bone_var_[size_t(b)] = (1 - alpha) * (bone_var_[size_t(b)] + alpha * dev * dev);
      variance += bone_var_[size_t(b)];
    }
  const double sigma = std::sqrt(variance / (2 * 20));  // per coordinate, palm units
  bool still = false;
  if (relative_count_ > kStillSpan) {
    const Landmarks& then = relative_[size_t((relative_count_ - 1 - kStillSpan) % relative_.size())];
    double motion = 0;
    for (int d = 0; d < kFingers; ++d) {
      Imath::V3d moved(0, 0, 0);
      for (int k = 1; k <= 3; ++k) moved += rel[chain_landmark(d, k)] - then[chain_landmark(d, k)];
      motion = std::max(motion, moved.length() / 3);
    }
    still = motion <= kStillSigmas * sigma;
  }
  still_run_ = still ? still_run_ + 1 : 0;
  BestFit fit = best_fit(lib_, shape);
  apply_min_margin(fit, reading_.min_margin);
  const int id = fit.gesture < 0 ? -1 : label_of_[size_t(fit.gesture)];
  const size_t w = answers_.size();
  std::rotate(answers_.begin(), answers_.begin() + 1, answers_.end());
  answers_.back() = id;
  std::rotate(still_.begin(), still_.begin() + 1, still_.end());
  still_.back() = still;
  unknown_run_ = id < 0 ? unknown_run_ + 1 : 0;
  DecodeEvent e = current_;
  e.snapshot = false;
  e.cause = CompletionCause::None;
  e.observation = index;
  CompletionCause cause = CompletionCause::None;
  if (reported_ == -2) {
    cause = CompletionCause::Start;
  } else if (id != reported_) {
    const long long held = std::count(answers_.begin(), answers_.end(), id);
    const long long need = w >= 3 ? static_cast<long long>(w) - 1 : static_cast<long long>(w);
    const bool settled = held >= need;
    // A gesture: the hand was still at one of the observations that gave it (a moving hand passes through
    // other gestures' shapes: fist before thumbs-up, one before L). Unknown: still throughout its 2N run.
    bool seen_still = false;
    for (size_t j = 0; j < w; ++j) seen_still = seen_still || (answers_[j] == id && still_[j]);
    // An answer that only drops a condition of the one reported (one after L, fist after thumbs-up, four
    // after five) is what noise on one digit and the first observations of the next movement look like:
    // it needs the hand still at two observations in a row, not at one (two is what a hold of four
    // observations leaves a 3-observation stillness span after the 3-median: exact input still decodes).
    const bool drop = id >= 0 && reported_ >= 0 && drops_[size_t(reported_) * labels_ + size_t(id)];
    const bool commit =
        id >= 0 ? seen_still && (!drop || still_run_ >= 2) : unknown_run_ >= 2 * int(w) && still_run_ >= 2 * int(w);
    if (settled && commit) cause = CompletionCause::Stop;
  }
  if (cause != CompletionCause::None) {
    fill(e, fit, reading_);
    e.snapshot = true;
    e.cause = cause;
    reported_ = id;
  }
  current_ = e;
  return e;
}

std::optional<Imath::V3d> parse_up_axis(const std::string& text, const std::string& option) {
  if (text == "none") return std::nullopt;
  if (text.size() != 2 || (text[0] != '+' && text[0] != '-') || text[1] < 'x' || text[1] > 'z')
    throw InputError("", option, "expected +x, -x, +y, -y, +z, -z or none, got '" + text + "'");
  Imath::V3d v(0, 0, 0);
  v[text[1] - 'x'] = text[0] == '+' ? 1 : -1;
  return v;
}

DecodeEvent decode_snapshot(const DecodingLibrary& lib, const Landmarks& positions, const ReadingSettings& reading) {
  DecodeEvent e;
  e.snapshot = true;
  const HandShape shape = finite(positions) ? hand_shape(positions, reading.up, shape_detail_for(lib)) : HandShape{};
  fill(e, best_fit(lib, shape), reading);
  return e;
}

}  // namespace gt::decode
