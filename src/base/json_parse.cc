#include "base/json_parse.h"

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

struct JsonBuilder::State {
  std::string what;
  JsonLimits limits;
  Json root;
  std::vector<Json*> open;                  // the arrays and objects being filled, innermost last
  std::vector<std::set<std::string>> keys;  // the keys of each open object, innermost last
  Json* member = nullptr;                   // the value of the key just read
  long long values = 0;
  std::string error;

  bool refuse(const std::string& why) {
    error = what + " is beyond what lfgen reads: " + why;
    return false;
  }

  // Puts `v` where the document's next value goes; a container is then the one filled.
  bool add(Json&& v) {
    if (!error.empty()) return false;
    if (++values > kMaxJsonValues) {
      return refuse("more than " + std::to_string(kMaxJsonValues) + " values");
    }
    const bool container = v.is_structured();
    if (container && open.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
      return refuse("arrays and objects nest deeper than " + std::to_string(kMaxJsonDepth) +
                    " levels");
    }
    Json* slot = nullptr;
    if (open.empty()) {
      root = std::move(v);
      slot = &root;
    } else if (open.back()->is_array()) {
      auto& array = open.back()->get_ref<Json::array_t&>();
      array.push_back(std::move(v));
      slot = &array.back();
    } else {
      *member = std::move(v);
      slot = member;
    }
    // A container's slot stays put while it is open: only the innermost container grows.
    if (container) open.push_back(slot);
    if (slot->is_object()) keys.emplace_back();
    return true;
  }

  bool close() {
    if (!error.empty()) return false;
    if (open.back()->is_object()) keys.pop_back();
    open.pop_back();
    return true;
  }
};

JsonBuilder::JsonBuilder(std::string what, const JsonLimits& limits)
    : s_(std::make_unique<State>()) {
  s_->what = std::move(what);
  s_->limits = limits;
}

JsonBuilder::~JsonBuilder() = default;

bool JsonBuilder::null() {
  return s_->add(Json(nullptr));
}
bool JsonBuilder::boolean(bool v) {
  return s_->add(Json(v));
}
bool JsonBuilder::number_integer(std::int64_t v) {
  return s_->add(Json(v));
}
bool JsonBuilder::number_unsigned(std::uint64_t v) {
  return s_->add(Json(v));
}
bool JsonBuilder::number_float(double v) {
  return s_->add(Json(v));
}
bool JsonBuilder::string(std::string&& v) {
  return s_->add(Json(std::move(v)));
}
bool JsonBuilder::start_object() {
  return s_->add(Json::object());
}
bool JsonBuilder::start_array() {
  return s_->add(Json::array());
}
bool JsonBuilder::end_object() {
  return s_->close();
}
bool JsonBuilder::end_array() {
  return s_->close();
}

bool JsonBuilder::key(std::string&& k) {
  State& s = *s_;
  if (!s.error.empty()) return false;
  auto& object = s.open.back()->get_ref<Json::object_t&>();
  if (object.size() >= static_cast<std::size_t>(s.limits.max_members)) {
    return s.refuse("an object has more than " + std::to_string(s.limits.max_members) + " members" +
                    (s.limits.members_reason ? std::string(" (") + s.limits.members_reason + ")"
                                             : std::string()));
  }
  // A key given twice would otherwise keep its last value silently.
  if (!s.keys.back().insert(k).second) {
    s.error = s.what + " has the key " + quote(k) + " twice in one object: give each key once";
    return false;
  }
  // Appended as it comes: the key is known to be new, so the ordered map's linear search for it
  // (what operator[] does) would only cost time.
  auto& members = static_cast<Json::object_t::Container&>(object);
  members.emplace_back(std::move(k), nullptr);
  s.member = &members.back().second;
  return true;
}

const std::string& JsonBuilder::error() const {
  return s_->error;
}

Json JsonBuilder::take() {
  if (!s_->error.empty()) throw Error(s_->error);
  LFGEN_CHECK(s_->open.empty());
  return std::move(s_->root);
}

namespace {

// nlohmann's SAX interface onto a JsonBuilder; a syntax error is kept for the message.
struct SaxToBuilder {
  JsonBuilder& b;
  std::string syntax_error;

  bool null() { return b.null(); }
  bool boolean(bool v) { return b.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return b.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return b.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& /*text*/) {
    return b.number_float(v);
  }
  bool string(Json::string_t& v) { return b.string(std::move(v)); }
  bool binary(Json::binary_t& /*v*/) { return false; }  // never in JSON text
  bool start_object(std::size_t /*size*/) { return b.start_object(); }
  bool key(Json::string_t& k) { return b.key(std::move(k)); }
  bool end_object() { return b.end_object(); }
  bool start_array(std::size_t /*size*/) { return b.start_array(); }
  bool end_array() { return b.end_array(); }
  bool parse_error(std::size_t /*position*/, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& e) {
    syntax_error = e.what();
    return false;
  }
};

}  // namespace

std::string json_excerpt(const Json& j, std::size_t max_bytes) {
  return escape(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), max_bytes);
}

Json parse_json(std::string_view text, const std::string& what, const JsonLimits& limits) {
  // nlohmann's parser ends the document at a NUL byte, so that "{...}\0garbage" would pass;
  // JSON text holds no NUL (not even inside a string, where it must be written \u0000).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    throw Error(what + " is not valid JSON: a NUL byte at " + line_and_column(text, nul) +
                " (is it a JSON file? nothing may follow the document)");
  }
  JsonBuilder builder(what, limits);
  SaxToBuilder sax{builder, {}};
  // Strict: bytes after the document are a syntax error.
  if (Json::sax_parse(text.begin(), text.end(), &sax)) return builder.take();
  if (!builder.error().empty()) throw Error(builder.error());
  throw Error(what + " is not valid JSON: " + escape(sax.syntax_error, 400));
}

}  // namespace lfgen
