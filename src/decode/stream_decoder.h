// The decoder the renderer and the `decode` command drive (paper sections 4-5): one observe() per minor
// frame with the 21 joint positions (the paper's "only hook"); on a detected completion it takes a snapshot
// and runs the best fit. It knows nothing of the render library, the sequence or when a gesture ends.
#pragma once

#include "decode/best_fit.h"
#include "decode/completion_detector.h"
#include "decode/decoding_library.h"
#include "decode/landmarks.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gt::decode {

struct DecodeEvent {
  std::string label;        // best guess, or "unknown"; between snapshots the last snapshot's label
  int fingers_matched = 0;  // essential fingers of that guess
  std::array<double, kFingers> finger_error_deg{};  // per finger of that guess, NaN when not compared
  double margin = -1;                               // confidence of that guess (BestFit::margin; <= 0 for unknown)
  std::string runner_up;                            // the best other answer it does not refine
  bool snapshot = false;                            // a completion was detected and decoded at this observation
  CompletionCause cause = CompletionCause::None;
  long long observation = 0;  // 0-based count of observe() calls
};

// How the decoder reads each snapshot, beyond the library: the input's up direction (orientation conditions;
// the default is the render side's world +Y, docs/architecture.md; image landmarks have y down: (0, -1, 0); nullopt =
// orientation-free) and --min-margin (weaker answers become unknown).
struct ReadingSettings {
  std::optional<Imath::V3d> up = Imath::V3d(0, 1, 0);
  double min_margin = -1;  // margins are >= -1: no answer is dropped
};

// "+x", "-x", ... "-z" -> that axis; "none" -> nullopt (orientation-free). Throws gt::InputError(option, what).
std::optional<Imath::V3d> parse_up_axis(const std::string& text, const std::string& option = "--up");

class StreamDecoder {
 public:
  explicit StreamDecoder(DecodingLibrary lib, DetectorSettings s = {}, ReadingSettings r = {});

  // One minor frame. Returns nullopt only when the landmarks are unusable (non-finite, or knuckles
  // degenerate); the observation still counts, and detection resumes with the next usable one.
  std::optional<DecodeEvent> observe(const Landmarks& positions);
  // The settle_frames mode (DetectorSettings::settle_frames > 0): completion read from held answers.
  std::optional<DecodeEvent> observe_settling(const Landmarks& positions, long long index);

  const std::string& current_label() const { return current_.label; }
  const DecodeEvent& current() const { return current_; }
  const DecodingLibrary& library() const { return lib_; }

 private:
  DecodingLibrary lib_;
  ReadingSettings reading_;
  DetectorSettings settings_;
  CompletionDetector detector_;
  // settle_frames mode: the last three observations (median filter), the last answers, what was reported.
  std::array<Landmarks, 3> recent_{};
  long long recent_count_ = 0;
  // Stillness (settle mode): filtered observations relative to the wrist in palm units (ring), each bone's
  // running length mean and variance (the tracker's own noise: a bone's length does not change as the hand
  // moves), and how many observations in a row have been still.
  static constexpr int kStillSpan = 3;
  std::array<Landmarks, kStillSpan + 1> relative_{};
  long long relative_count_ = 0;
  std::array<double, 20> bone_mean_{}, bone_var_{};
  long long bone_count_ = 0;
  int still_run_ = 0;
  std::vector<char> still_;    // per answer in answers_: the hand was still at that observation
  std::vector<int> answers_;   // ring of answer ids (label index, -1 unknown), settle_frames long
  std::vector<int> label_of_;  // gesture index -> answer id (variants share their label's id)
  std::vector<char> drops_;    // [a * labels + b]: answer a refines answer b (b asks less of the hand)
  size_t labels_ = 0;
  int reported_ = -2;  // answer id last reported (-2: none yet)
  int unknown_run_ = 0;
  ShapeDetail detail_ = ShapeDetail::Full;  // what best_fit needs of a shape (shape_detail_for)
  Landmarks previous_{};                    // the last usable observation (the paper detector's snapshot)
  bool has_previous_ = false;
  DecodeEvent current_;
  long long observations_ = 0;
};

// One landmark set decoded as a snapshot, without detection (the `decode --static` path). The default
// reading here is orientation-free (no up direction).
DecodeEvent decode_snapshot(const DecodingLibrary& lib, const Landmarks& positions,
                            const ReadingSettings& reading = {std::nullopt, -1});

}  // namespace gt::decode
