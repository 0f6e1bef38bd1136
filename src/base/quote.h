// Echoing user input in messages. A spec, a task file or a file name may hold any byte; copied
// raw into an error message, a control byte or broken UTF-8 garbles the terminal or the log it
// lands in. Every message that repeats what the user wrote goes through escape() or quote():
//   - printable ASCII and well-formed printable UTF-8 (U+00A0 and up) are kept as they are;
//   - every other byte (controls, DEL, C1 controls, a byte that is not part of a well-formed
//     UTF-8 sequence) becomes \xNN (two lowercase hex digits), a backslash becomes \\, and in
//     quote() a single quote becomes \' — so the escaped text always says which bytes were read;
//   - text longer than `max_bytes` is cut there (at a character boundary) and ends with
//     "... (N more bytes)", so that a huge key cannot make a huge message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace lfgen {

inline constexpr std::size_t kQuoteMaxBytes = 200;

// `text` escaped as above, without surrounding quotes (e.g. for a parser's own message).
std::string escape(std::string_view text, std::size_t max_bytes = kQuoteMaxBytes);
// `text` escaped and in single quotes: quote("a\x01b") == "'a\\x01b'".
std::string quote(std::string_view text, std::size_t max_bytes = kQuoteMaxBytes);

// Whether join() escapes each name: kEscape for names that come from the user's input (a spec's
// classes, keys), kRaw for names the program made or that are escaped already.
enum class JoinNames { kEscape, kRaw };
// "a, b, c": `names` joined with ", " for a message's list of what is valid; `when_empty` when
// there is none.
std::string join(const std::vector<std::string>& names, JoinNames how = JoinNames::kEscape,
                 std::string_view when_empty = "");

// The offset of the first byte of `text` that is not part of a well-formed UTF-8 sequence, or
// std::string_view::npos when it is all UTF-8. The YAML readers refuse text that is not: every
// string they read may end up in a JSON document (config.json, generate's output), and JSON
// holds UTF-8 only.
std::size_t first_invalid_utf8(std::string_view text);
// "line L, column C" of byte `offset` of `text` (1-based), for messages.
std::string line_and_column(std::string_view text, std::size_t offset);
// Throws lfgen::Error "NAME:LINE: byte 0xNN at column C is not UTF-8 text; ..." at the first
// byte of `text` that is not UTF-8; `name` stands for the file.
void require_utf8(std::string_view text, const std::string& name);

}  // namespace lfgen
