// Decoding a scene's own motion (pipeline/frame_labels.h): motion model -> skeleton -> 21 landmark
// positions -> stream decoder (paper section 5, "the only hook").
#include "pipeline/frame_labels.h"

#include "decode/stream_decoder.h"
#include "pipeline/scene_frames.h"

namespace gt::pipeline {

std::vector<FrameLabel> decode_sequence(const Scene& scene, int last_frame) {
  std::vector<FrameLabel> out(last_frame + 1);
  if (!scene.decoding) return out;
  decode::StreamDecoder decoder(*scene.decoding);
  for (int f = 1; f <= last_frame; ++f) {
    const BonePose bones = scene_bones(scene, f);
    decode::Landmarks lm;
    for (int i = 0; i < kLandmarkCount; ++i) lm[i] = bones.position[landmark_joint(i)];
    if (scene.dataset) {  // independent frames: each one is a snapshot, nothing streams between them
      const decode::DecodeEvent e = decode::decode_snapshot(*scene.decoding, lm);
      out[f].label = e.label;
      out[f].snapshot = true;
      out[f].fingers_matched = e.fingers_matched;
      continue;
    }
    const auto ev = decoder.observe(lm);
    out[f].label = decoder.current_label();
    if (ev) {
      out[f].snapshot = ev->snapshot;
      out[f].fingers_matched = ev->fingers_matched;
    } else {
      out[f].fingers_matched = decoder.current().fingers_matched;
    }
  }
  return out;
}

}  // namespace gt::pipeline
