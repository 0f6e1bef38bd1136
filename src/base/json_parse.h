// Reading JSON that a user gave (task, curriculum, layout and mapping files, a checkpoint's
// state): one function, so that every such file gets the same limits and the same messages.
#pragma once

#include <string>
#include <string_view>

#include "base/json.h"

namespace lfgen {

// Deepest nesting of arrays and objects parse_json accepts. lfgen's own files nest at most 6
// deep; the limit keeps the recursion of whatever later walks or prints the document bounded.
inline constexpr int kMaxJsonDepth = 64;
// Most members one JSON object may have. lfgen's JSON type keeps insertion order, and its
// objects find a key by a linear search, so that parsing an object of n members costs n^2 / 2
// key comparisons (400,000 members: minutes). lfgen's own objects have at most a few thousand
// members (a task's objects, a mapping's entries); long lists are arrays, which cost nothing.
inline constexpr int kMaxJsonMembers = 10000;

// Parses `text`. Throws lfgen::Error "WHAT is not valid JSON: REASON" (REASON escaped, see
// base/quote.h) on a syntax error, invalid UTF-8, bytes after the document (a NUL included),
// "WHAT has the key K twice in one object" for a key given twice, and "WHAT ...: nests deeper than
// ..." /
// "... has more than ... members" past the limits above. `what` names the input, e.g.
// "task file 'a.json'" (already quoted by the caller).
Json parse_json(std::string_view text, const std::string& what);

// A JSON value for a message: compact, cut after `max_bytes` (base/quote.h), never throwing
// (a string that is not valid UTF-8 is printed with U+FFFD in its place).
std::string json_excerpt(const Json& j, std::size_t max_bytes = 200);

}  // namespace lfgen
