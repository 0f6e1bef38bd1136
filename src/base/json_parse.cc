#include "base/json_parse.h"

#include <array>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {
namespace {

// Checks the limits of json_parse.h on the raw text, before parsing: brackets and commas
// outside strings. Returns what is wrong, or "" (a syntax error is left to the parser).
std::string check_limits(std::string_view text) {
  std::array<int, kMaxJsonDepth + 1> members{};  // per open bracket: commas seen; -1: an array
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '[':
      case '{':
        if (depth == kMaxJsonDepth) {
          return "arrays and objects nest deeper than " + std::to_string(kMaxJsonDepth) + " levels";
        }
        members[depth++] = c == '{' ? 0 : -1;
        break;
      case ']':
      case '}':
        if (depth > 0) --depth;
        break;
      case ',':
        if (depth > 0 && members[depth - 1] >= 0 && ++members[depth - 1] >= kMaxJsonMembers) {
          return "an object has more than " + std::to_string(kMaxJsonMembers) + " members";
        }
        break;
      default:
        break;
    }
  }
  return "";
}

}  // namespace

std::string json_excerpt(const Json& j, std::size_t max_bytes) {
  return escape(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), max_bytes);
}

Json parse_json(std::string_view text, const std::string& what) {
  if (const std::string why = check_limits(text); !why.empty()) {
    throw Error(what + " is beyond what lfgen reads: " + why);
  }
  // nlohmann's parser ends the document at a NUL byte, so that "{...}\0garbage" would pass;
  // JSON text holds no NUL (not even inside a string, where it must be written \u0000).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    throw Error(what + " is not valid JSON: a NUL byte at " + line_and_column(text, nul) +
                " (is it a JSON file? nothing may follow the document)");
  }
  // A key given twice in one object would otherwise keep its last value silently.
  std::vector<std::set<std::string>> keys;  // of each object being read
  const Json::parser_callback_t on_event = [&](int /*depth*/, nlohmann::json::parse_event_t event,
                                               Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) {
      keys.emplace_back();
    } else if (event == E::object_end) {
      keys.pop_back();
    } else if (event == E::key && !keys.back().insert(parsed.get<std::string>()).second) {
      throw Error(what + " has the key " + quote(parsed.get<std::string>()) +
                  " twice in one object: give each key once");
    }
    return true;
  };
  try {
    return Json::parse(text.begin(), text.end(), on_event);
  } catch (const nlohmann::json::exception& e) {
    throw Error(what + " is not valid JSON: " + escape(e.what(), 400));
  }
}

}  // namespace lfgen
