// Text from input files, made safe to print in one-line error messages: control bytes, DEL and bytes
// that are not well-formed UTF-8 become \xNN (so a hostile scene cannot move the cursor, ring the bell
// or break a log line), and long values are cut with an ellipsis.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gt {

// `text` with every byte that is a control character (< 0x20), DEL, or not part of well-formed UTF-8
// (RFC 3629: no overlongs, no surrogates, nothing above U+10FFFF) written as \xNN. Other characters,
// including backslashes and quotes, pass unchanged: applied to a whole message it only defuses bytes.
std::string printable(std::string_view text);

// A value quoted for a message: "..." with ", \ and the bytes printable() escapes backslash-escaped,
// cut after max_chars characters of the input with an ellipsis ("abc…").
std::string quote(std::string_view text, std::size_t max_chars = 60);

// printable(text), cut after about max_bytes bytes (never inside a UTF-8 character or a \xNN escape)
// with an ellipsis: the last defence for message parts that were not quote()d (paths, names).
std::string printable_cut(std::string_view text, std::size_t max_bytes);

// A library's message about `name` (OpenImageIO's "Could not open \"/x/sky.exr\": ...") without the name,
// for a message whose file part already names it: every occurrence, quoted or bare, becomes "the file".
std::string without_name(std::string text, const std::string& name);

}  // namespace gt
