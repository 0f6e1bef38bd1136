// curriculum.requires values: a minimum, or a relation between parameters (spec_relations.h).
#include "oomdp/spec_relations.h"

#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::oomdp {

using yaml::Reader;

Requirement read_requirement(const Reader& r, ParamRef ref, const YAML::Node& v,
                             const std::string& key,
                             const std::function<ParamRef(const YAML::Node&)>& read_ref) {
  Requirement req{std::move(ref), 0.0, {}};
  if (!v.IsScalar()) r.fail(v, key, "must be a number or class.parameter [+ N | - N]");
  const std::string text = v.Scalar();
  const std::size_t letter = text.find_first_not_of(" +-0123456789.eE");
  if (letter == std::string::npos || std::isdigit(static_cast<unsigned char>(text[0])) != 0 ||
      text[0] == '-' || text[0] == '.') {
    req.min = r.number(v, key);
    return req;
  }
  // class.param, then an optional offset.
  const std::size_t end = text.find_first_of(" +-");
  try {
    req.of = read_ref(YAML::Node(text.substr(0, end)));
  } catch (const Error& e) {
    // read_ref's message (on a node of no line), at this value's line.
    const std::string msg = e.what();
    const std::string prefix = fmt::format("{}: {}: ", escape(r.file()), escape(key));
    r.fail(v, key, msg.rfind(prefix, 0) == 0 ? msg.substr(prefix.size()) : msg);
  }
  std::string rest = end == std::string::npos ? std::string() : text.substr(end);
  rest.erase(0, rest.find_first_not_of(' '));
  if (!rest.empty()) {
    const char sign = rest[0];
    std::string number = rest.substr(1);
    number.erase(0, number.find_first_not_of(' '));
    std::size_t used = 0;
    double n = 0.0;
    try {
      n = std::stod(number, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if ((sign != '+' && sign != '-') || used == 0 || used != number.size() || !std::isfinite(n)) {
      r.fail(v, key,
             fmt::format("{} is not a relation; write class.parameter, class.parameter + N or "
                         "class.parameter - N (N a number), e.g. door.count or door.count + 1",
                         quote(text)));
    }
    req.min = sign == '-' ? -n : n;
  }
  if (req.of == req.ref) {
    r.fail(v, key,
           fmt::format("{} compares {} with itself, so it {}; relate it to another parameter",
                       quote(text), req.ref.str(), req.min <= 0 ? "always holds" : "never holds"));
  }
  return req;
}

}  // namespace lfgen::oomdp
