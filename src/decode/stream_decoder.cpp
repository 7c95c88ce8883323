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
    : lib_(std::move(lib)), reading_(r), settings_(s), detector_(s) {
  std::vector<std::string> labels;
  for (const auto& g : lib_.gestures) {
    const auto it = std::find(labels.begin(), labels.end(), g.label);
    label_of_.push_back(int(it - labels.begin()));
    if (it == labels.end()) labels.push_back(g.label);
  }
  if (settings_.settle_frames > 0) answers_.assign(size_t(settings_.settle_frames), -2);
  current_.label = kUnknownGesture;
  current_.finger_error_deg.fill(std::nan(""));
}

std::optional<DecodeEvent> StreamDecoder::observe(const Landmarks& positions) {
  const long long index = observations_++;
  if (!finite(positions)) return std::nullopt;
  if (settings_.settle_frames > 0) return observe_settling(positions, index);
  HandShape shape = hand_shape(positions, reading_.up);
  if (!shape.valid) return std::nullopt;
  const CompletionCause cause = detector_.observe(shape);
  DecodeEvent e = current_;
  e.snapshot = false;
  e.cause = CompletionCause::None;
  e.observation = index;
  if (cause != CompletionCause::None) {
    // The joint stopped, turned or changed pace between the previous observation and this one: the previous
    // shape is the completed gesture (with no hold, this one is already on its way to the next).
    const HandShape& snap = previous_.valid ? previous_ : shape;
    fill(e, best_fit(lib_, cause == CompletionCause::Start ? shape : snap), reading_);
    e.snapshot = true;
    e.cause = cause;
  }
  previous_ = std::move(shape);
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
  const HandShape shape = hand_shape(filtered, reading_.up);
  if (!shape.valid) return std::nullopt;
  BestFit fit = best_fit(lib_, shape);
  apply_min_margin(fit, reading_.min_margin);
  const int id = fit.gesture < 0 ? -1 : label_of_[size_t(fit.gesture)];
  const size_t w = answers_.size();
  std::rotate(answers_.begin(), answers_.begin() + 1, answers_.end());
  answers_.back() = id;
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
    if (settled && (id >= 0 || unknown_run_ >= 2 * int(w))) cause = CompletionCause::Stop;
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
  const HandShape shape = finite(positions) ? hand_shape(positions, reading.up) : HandShape{};
  fill(e, best_fit(lib, shape), reading);
  return e;
}

}  // namespace gt::decode
