// The --frames option: which frames of a sequence to render. Syntax (comma list of items, spaces
// allowed): N | A-B | A-BxS | A-B:S (every S-th frame from A through B). Farm chunking as in
// Blender/Deadline frame lists; the result is sorted and unique so chunks compose.
#pragma once

#include <string>
#include <vector>

namespace gt::pipeline {

// Parses spec against the sequence's frames first..last (inclusive). Throws InputError("", where, ...)
// naming the offending item for: empty spec or item, non-numbers, negative numbers, reversed ranges
// (20-10), zero or missing steps, and frames outside first..last. Returns sorted unique frames.
std::vector<int> parse_frame_spec(const std::string& spec, int first, int last, const std::string& where = "--frames");

}  // namespace gt::pipeline
