// Streaming decoder: completion detector + snapshot + best fit (paper sections 4-5).
#include "decode/stream_decoder.h"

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
    : lib_(std::move(lib)), reading_(r), detector_(s) {
  current_.label = kUnknownGesture;
  current_.finger_error_deg.fill(std::nan(""));
}

std::optional<DecodeEvent> StreamDecoder::observe(const Landmarks& positions) {
  const long long index = observations_++;
  if (!finite(positions)) return std::nullopt;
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

DecodeEvent decode_snapshot(const DecodingLibrary& lib, const Landmarks& positions, const ReadingSettings& reading) {
  DecodeEvent e;
  e.snapshot = true;
  const HandShape shape = finite(positions) ? hand_shape(positions, reading.up) : HandShape{};
  fill(e, best_fit(lib, shape), reading);
  return e;
}

}  // namespace gt::decode
