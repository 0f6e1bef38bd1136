// Reading JSON that a user gave (task, curriculum, layout and mapping files, a checkpoint's
// state, a value passed from Python): one reader, so that every such document gets the same
// limits and the same messages. The reader counts while it builds the document and refuses it
// at the first value past a limit, so that neither its time nor its memory grows past what the
// limits allow, whatever the input's size.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "base/json.h"

namespace lfgen {

// Deepest nesting of arrays and objects the reader accepts. lfgen's own files nest at most 6
// deep; the limit keeps the recursion of whatever later walks or prints the document bounded.
inline constexpr int kMaxJsonDepth = 64;
// Most members one JSON object may have (unless a reader lowers it, see JsonLimits). lfgen's
// JSON type keeps insertion order, and its objects find a key by a linear search, so that
// looking keys up in an object of n members costs n^2 / 2 comparisons (400,000 members:
// minutes). lfgen's own objects have at most a few thousand members (a task's objects, a
// mapping's entries); long lists are arrays.
inline constexpr int kMaxJsonMembers = 10000;
// Most values (numbers, strings, booleans, nulls, arrays and objects, each array element and
// object member counting once) one document may hold: the memory bound. A value takes at most
// about 115 bytes once read (16 in its array or object, its string's or container's own
// allocation, room to grow; measured: a million strings of 17 characters, 110 MiB), a string's
// characters besides, so that a document takes at most ~110 MiB more than its text, which lfgen
// reads only up to 64 MiB (base/files.h): a 63 MiB file, at most ~190 MiB in all (an array of
// empty arrays that size once took 1.3 GiB). lfgen's largest documents are a checkpoint's state
// (~200,000 values with the longest stop window) and a big search's curriculum.json (~100
// values a node).
inline constexpr long long kMaxJsonValues = 1'000'000;

// What one kind of document may hold, where it is less than the defaults above.
struct JsonLimits {
  int max_members = kMaxJsonMembers;  // per object
  // Why, for the message past max_members (e.g. "a task holds at most 1000 objects"); may be
  // null.
  const char* members_reason = nullptr;
};

// Builds a JSON document from its events (numbers, strings, the start and end of arrays and
// objects, keys), as a SAX parser gives them, counting as it goes: the nesting, each object's
// members, the document's values, and keys given twice. parse_json feeds it the events of JSON
// text; the Python bindings those of a Python value (python/core/convert.cc). Each event
// returns false once the document is refused, and error() then says why:
//   "WHAT is beyond what lfgen reads: arrays and objects nest deeper than 64 levels"
//   "WHAT is beyond what lfgen reads: an object has more than 10000 members"
//   "WHAT is beyond what lfgen reads: more than 1000000 values"
//   "WHAT has the key 'K' twice in one object: give each key once"
// `what` names the input, e.g. "task file 'a.json'" (already quoted by the caller).
class JsonBuilder {
 public:
  explicit JsonBuilder(std::string what, const JsonLimits& limits = {});
  ~JsonBuilder();
  JsonBuilder(const JsonBuilder&) = delete;
  JsonBuilder& operator=(const JsonBuilder&) = delete;

  bool null();
  bool boolean(bool v);
  bool number_integer(std::int64_t v);
  bool number_unsigned(std::uint64_t v);
  bool number_float(double v);
  bool string(std::string&& v);
  bool start_object();
  // A member's key; the member's value is the next value given.
  bool key(std::string&& k);
  bool end_object();
  bool start_array();
  bool end_array();

  // Why the document was refused; "" while it is not.
  const std::string& error() const;
  // The document, once its last event was given; throws lfgen::Error(error()) when refused.
  Json take();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Parses `text` with a JsonBuilder. Throws lfgen::Error "WHAT is not valid JSON: REASON"
// (REASON escaped, see base/quote.h) on a syntax error, invalid UTF-8, bytes after the document
// (a NUL included), and the builder's messages above past a limit or for a key given twice.
Json parse_json(std::string_view text, const std::string& what, const JsonLimits& limits = {});

// A JSON value for a message: compact, cut after `max_bytes` (base/quote.h), never throwing
// (a string that is not valid UTF-8 is printed with U+FFFD in its place).
std::string json_excerpt(const Json& j, std::size_t max_bytes = 200);

}  // namespace lfgen
