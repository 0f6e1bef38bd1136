#include "base/quote.h"

#include <algorithm>
#include <cstdint>

#include "base/error.h"

namespace lfgen {
namespace {

// Length of the well-formed UTF-8 sequence at s[i], or 0. Well-formed: no overlong forms, no
// surrogates, nothing above U+10FFFF (Unicode, Table 3-7).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<std::uint8_t>(s[i + k]); };
  const std::size_t left = s.size() - i;
  const std::uint8_t c = b(0);
  if (c < 0x80) return 1;
  auto cont = [&](std::size_t k, std::uint8_t lo = 0x80, std::uint8_t hi = 0xBF) {
    return k < left && b(k) >= lo && b(k) <= hi;
  };
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;  // no surrogates
  if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

// Length of the well-formed UTF-8 sequence at s[i] if it encodes a printable code point
// (not C0, DEL or C1 controls), else 0.
std::size_t printable_utf8(std::string_view s, std::size_t i) {
  const auto c = static_cast<std::uint8_t>(s[i]);
  if (c < 0x20 || c == 0x7F) return 0;
  const std::size_t n = utf8_length(s, i);
  // U+0080..U+009F, the C1 controls, are encoded C2 80..C2 9F.
  if (n == 2 && c == 0xC2 && static_cast<std::uint8_t>(s[i + 1]) < 0xA0) return 0;
  return n;
}

std::string escape_impl(std::string_view text, std::size_t max_bytes, bool in_quotes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(std::min(text.size(), max_bytes) + 2);
  if (in_quotes) out += '\'';
  std::size_t i = 0;
  while (i < text.size() && i < max_bytes) {
    const char c = text[i];
    if (c == '\\' || (in_quotes && c == '\'')) {
      out += '\\';
      out += c;
      ++i;
      continue;
    }
    const std::size_t n = printable_utf8(text, i);
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    const auto u = static_cast<std::uint8_t>(c);
    out += "\\x";
    out += kHex[u >> 4];
    out += kHex[u & 0xF];
    ++i;
  }
  if (in_quotes) out += '\'';
  if (i < text.size()) out += "... (" + std::to_string(text.size() - i) + " more bytes)";
  return out;
}

}  // namespace

std::string join(const std::vector<std::string>& names, JoinNames how,
                 std::string_view when_empty) {
  std::string s;
  for (const auto& x : names) {
    s += (s.empty() ? "" : ", ") + (how == JoinNames::kEscape ? escape(x) : x);
  }
  return s.empty() ? std::string(when_empty) : s;
}

std::size_t first_invalid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

std::string line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::string_view before = text.substr(0, offset);
  const auto line = 1 + std::count(before.begin(), before.end(), '\n');
  const auto nl = before.rfind('\n');
  const auto column = 1 + offset - (nl == std::string_view::npos ? 0 : nl + 1);
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

void require_utf8(std::string_view text, const std::string& name) {
  const std::size_t bad = first_invalid_utf8(text);
  if (bad == std::string_view::npos) return;
  static constexpr char kHex[] = "0123456789abcdef";
  const auto byte = static_cast<std::uint8_t>(text[bad]);
  throw Error(escape(name) + ": " + line_and_column(text, bad) + ": byte 0x" + kHex[byte >> 4] +
              kHex[byte & 0xF] + " is not UTF-8 text; save the file as UTF-8");
}

std::string escape(std::string_view text, std::size_t max_bytes) {
  return escape_impl(text, max_bytes, false);
}

std::string quote(std::string_view text, std::size_t max_bytes) {
  return escape_impl(text, max_bytes, true);
}

}  // namespace lfgen
