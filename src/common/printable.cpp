// Escaping input text for messages (common/printable.h): a small UTF-8 validator (RFC 3629 table 3.7 of
// the Unicode standard: well-formed byte sequences) and \xNN for everything else.
#include "common/printable.h"

#include <cstdint>

namespace gt {
namespace {

// Length of the well-formed UTF-8 sequence starting at s[i] (1..4), or 0 if it is not one.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<uint8_t>(s[i + k]); };
  const uint8_t c = b(0);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  uint8_t lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // no overlongs
    if (c == 0xED) hi = 0x9F;  // no UTF-16 surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // no overlongs
    if (c == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(1) < lo || b(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(k) < 0x80 || b(k) > 0xBF) return 0;
  return n;
}

void append_hex(std::string& out, uint8_t c) {
  static const char* kHex = "0123456789abcdef";
  out += "\\x";
  out += kHex[c >> 4];
  out += kHex[c & 15];
}

// Appends up to max_chars characters of text (escaped); returns false if it stopped early.
bool append_escaped(std::string& out, std::string_view text, bool quote, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size();) {
    if (chars == max_chars) return false;
    ++chars;
    const auto c = static_cast<uint8_t>(text[i]);
    if (c < 0x20 || c == 0x7F) {
      if (quote && c == '\n')
        out += "\\n";
      else if (quote && c == '\t')
        out += "\\t";
      else
        append_hex(out, c);
      ++i;
      continue;
    }
    if (quote && (c == '"' || c == '\\')) {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) {
      append_hex(out, c);
      ++i;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return true;
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  append_escaped(out, text, false, static_cast<std::size_t>(-1));
  return out;
}

std::string quote(std::string_view text, std::size_t max_chars) {
  std::string out = "\"";
  const bool whole = append_escaped(out, text, true, max_chars);
  if (!whole) out += "\u2026";
  out += '"';
  return out;
}

std::string printable_cut(std::string_view text, std::size_t max_bytes) {
  std::string s = printable(text);
  if (s.size() <= max_bytes) return s;
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<uint8_t>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  for (std::size_t k = 1; k <= 3 && k <= cut; ++k)                         // not inside \xNN
    if (s[cut - k] == '\\' && cut - k + 1 < s.size() && s[cut - k + 1] == 'x') {
      cut -= k;
      break;
    }
  s.resize(cut);
  s += "\u2026";
  return s;
}

std::string without_name(std::string text, const std::string& name) {
  if (name.empty()) return text;
  for (const std::string& form : {"\"" + name + "\"", "'" + name + "'", name}) {
    for (size_t at = text.find(form); at != std::string::npos; at = text.find(form, at))
      text.replace(at, form.size(), "the file");
  }
  return text;
}

}  // namespace gt
