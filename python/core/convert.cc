#include "convert.h"

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::python {

py::object to_py(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

Json from_py(const py::handle& o, const std::string& what) {
  std::string text;
  try {
    text = py::module_::import("json")
               .attr("dumps")(o, py::arg("allow_nan") = false)
               .cast<std::string>();
  } catch (const py::error_already_set& e) {
    // Python's message, without the stack pybind11 appends ("\n\nAt:\n  ..."): one line.
    const std::string why = e.what();
    throw Error(what + " must be JSON-shaped (dicts, lists, strings, finite numbers): " +
                escape(why.substr(0, why.find('\n'))));
  }
  // The reader of every user's JSON (base/json_parse.h), with its limits on nesting and members.
  return parse_json(text, what);
}

std::optional<oomdp::Task> task_from_py(const py::handle& o, const std::string& what) {
  if (o.is_none()) return std::nullopt;
  if (py::isinstance<oomdp::Task>(o)) return o.cast<oomdp::Task>();
  if (!py::isinstance<py::dict>(o)) {
    throw Error(what +
                " must be a dict {\"goal\": ..., \"objects\": {...}} or an lfgen.Task, got " +
                py::str(py::type::of(o).attr("__name__")).cast<std::string>());
  }
  return oomdp::task_from_json(from_py(o, what));
}

env::EnvOptions env_options_from_py(const py::dict& options) {
  env::EnvOptions out;
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    if (name == "layout") {
      out.layout = value.is_none() ? Json(nullptr) : from_py(value, "the layout option");
      continue;
    }
    if (!py::isinstance<py::int_>(value) && !py::isinstance<py::float_>(value) &&
        !py::isinstance<py::bool_>(value)) {
      throw Error("env option " + quote(name) + " must be a number, got " +
                  py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    }
    out.values[name] = value.cast<double>();
  }
  return out;
}

oomdp::Fidelity fidelity_from_py(const std::string& s) {
  return oomdp::parse_fidelity(s);
}

}  // namespace lfgen::python
