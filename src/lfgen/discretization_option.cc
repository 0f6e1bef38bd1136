#include "lfgen/discretization_option.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

// The parameters LF_Gen discretizes in this spec, "a.b, c.d".
std::string discretized_list(const oomdp::Spec& spec) {
  std::string out;
  for (const auto& c : spec.domain.classes()) {
    for (const auto& p : c.parameters) {
      if (p.range.cardinality() <= spec.lf_gen.max_cardinality) continue;
      out += (out.empty() ? "" : ", ") + c.name + "." + p.name;
    }
  }
  return out.empty() ? std::string("none") : out;
}

std::string format_x(double x) {
  return fmt::format("{}", x);
}

}  // namespace

std::string DiscretizationOption::params_text() const {
  std::string out;
  for (const auto& p : params) {
    if (!out.empty()) out += "+";
    out += p.str();
  }
  return out;
}

std::string DiscretizationOption::label(std::size_t i) const {
  return params_text() + "=" + format_x(values.at(i));
}

DiscretizationOption parse_discretization_option(const std::string& text, const oomdp::Spec& spec,
                                                 const std::string& option, int max_values) {
  const std::string usage =
      fmt::format("{} CLASS.PARAM=X1,X2,... (e.g. wall.width=0.125,0.25)", option);
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw Error(fmt::format("{} {}: no '=': give {}", option, quote(text), usage));
  }
  DiscretizationOption out;
  for (const std::string& name : split(text.substr(0, eq), '+')) {
    const auto dot = name.find('.');
    const oomdp::ObjectClass* cls =
        dot == std::string::npos ? nullptr : spec.domain.find_class(name.substr(0, dot));
    const oomdp::Parameter* param = nullptr;
    if (cls) {
      for (const auto& p : cls->parameters) {
        if (p.name == name.substr(dot + 1)) param = &p;
      }
    }
    if (!param || param->range.cardinality() <= spec.lf_gen.max_cardinality) {
      throw Error(fmt::format(
          "{}: {} is not a parameter that LF_Gen discretizes in this spec ({}): use one of {}",
          option, quote(name),
          param ? "its range has few enough values to be kept as it is" : "no such CLASS.PARAM",
          discretized_list(spec)));
    }
    out.params.push_back({cls->name, param->name});
    for (std::size_t k = 0; k + 1 < out.params.size(); ++k) {
      if (out.params[k] == out.params.back()) {
        throw Error(fmt::format("{}: {} is named twice", option, quote(name)));
      }
    }
  }
  const std::string values = text.substr(eq + 1);
  for (const std::string& v : split(values, ',')) {
    double x = 0.0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !std::isfinite(x)) {
      throw Error(fmt::format("{}: {} is not a number: give {}", option, quote(v), usage));
    }
    for (const auto& ref : out.params) {
      const auto& range = spec.domain.get_parameter(ref.cls, ref.param).range;
      if (const std::string why = oomdp::discretization_problem(range, x); !why.empty()) {
        throw Error(fmt::format("{}: {} = {}: {}", option, ref.str(), v, why));
      }
    }
    for (double seen : out.values) {
      if (seen == x) throw Error(fmt::format("{}: {} is given twice", option, quote(v)));
    }
    out.values.push_back(x);
    if (static_cast<int>(out.values.size()) > max_values) {
      throw Error(max_values == 1 ? fmt::format("{}: one value, not {}", option, quote(values))
                                  : fmt::format("{}: more than {} values", option, max_values));
    }
  }
  return out;
}

oomdp::Spec with_discretization(oomdp::Spec spec, const std::vector<oomdp::ParamRef>& params,
                                double x) {
  for (const auto& p : params) spec.lf_gen.discretization[p] = x;
  return spec;
}

}  // namespace lfgen
