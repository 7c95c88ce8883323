// Decoding a landmark file (paper sections 4-5 and its section 6 future work: real tracker landmarks;
// README "Gesture decoding"): rows are a time sequence run through the streaming decoder (one output row
// per snapshot) or, with static_rows, each row is a snapshot (one output row per input row). Streams in
// constant memory; the output CSV is written atomically (or to standard output).
#pragma once

#include "decode/completion_detector.h"
#include "decode/decoding_library.h"
#include "decode/stream_decoder.h"

#include <string>

namespace gt::pipeline {

struct DecodeRequest {
  std::string input;
  std::string library;  // "" = the shipped models/decoding.json (found from the working directory or the binary)
  std::string output;   // "" = standard output
  double aspect = 1.0;  // image width / height for normalised image landmarks (x and z are scaled by it)
  bool static_rows = false;
  decode::DetectorSettings detector;
  double min_margin = -1;  // weaker answers become unknown
  std::string up;          // "" = -y for wide (image) rows, +y for the long motion CSV (world)
};

// Throws InputError for an unreadable library or landmark file, a malformed row (naming its line) or an
// unwritable output (naming -o); a failed run leaves no output file.
void run_decode_job(const DecodeRequest& request);
// The same with a library already loaded (request.library is not read): for callers that decode many
// files with one library, such as the keypoint_csv fuzz target.
void run_decode_job(const DecodeRequest& request, const decode::DecodingLibrary& library);

// "W/H" (16/9) or a number, > 0; throws InputError("", "--aspect", ...).
double parse_aspect(const std::string& text);

}  // namespace gt::pipeline
