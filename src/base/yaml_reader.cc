// yaml::load: the size, UTF-8 and syntax checks every YAML input gets first.
#include "base/yaml_reader.h"

#include <string>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::yaml {

YAML::Node load(const std::string& text, const std::string& file, const std::string& what,
                std::size_t max_bytes) {
  if (text.size() > max_bytes) {
    throw Error(fmt::format("{}: {} bytes, more than the {} {} may be", escape(file), text.size(),
                            max_bytes, what));
  }
  require_utf8(text, file);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(
        fmt::format("{}:{}: not valid YAML: {}", escape(file), e.mark.line + 1, escape(e.msg)));
  }
}

}  // namespace lfgen::yaml
