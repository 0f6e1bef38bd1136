#include "convert.h"

#include <cmath>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::python {

py::object to_py(const Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

namespace {

// A str's UTF-8 bytes; false (and `why`) for one that has none (a lone surrogate).
bool utf8_text(PyObject* str, std::string& out, std::string& why) {
  Py_ssize_t n = 0;
  const char* c = PyUnicode_AsUTF8AndSize(str, &n);
  if (c == nullptr) {
    PyErr_Clear();
    why = "a string holds characters that are not UTF-8 text (a lone surrogate)";
    return false;
  }
  out.assign(c, static_cast<std::size_t>(n));
  return true;
}

// A dict key as json.dumps writes it: a string as it is, true, false, null, a number's repr.
// False (and `why`, in Python's words) for a key json.dumps refuses.
bool key_text(PyObject* k, std::string& out, std::string& why) {
  if (PyUnicode_Check(k)) return utf8_text(k, out, why);
  if (k == Py_None || PyBool_Check(k)) {
    out = k == Py_None ? "null" : k == Py_True ? "true" : "false";
    return true;
  }
  if (PyFloat_Check(k) && !std::isfinite(PyFloat_AS_DOUBLE(k))) {
    why = "Out of range float values are not JSON compliant";
    return false;
  }
  if (PyLong_Check(k) || PyFloat_Check(k)) {
    // The type's own repr, as json.dumps takes it (not a subclass's __str__).
    const auto repr = py::reinterpret_steal<py::object>(PyLong_Check(k) ? PyLong_Type.tp_repr(k)
                                                                        : PyFloat_Type.tp_repr(k));
    if (!repr) throw py::error_already_set();
    out = repr.cast<std::string>();
    return true;
  }
  why = std::string("keys must be str, int, float, bool or None, not ") + Py_TYPE(k)->tp_name;
  return false;
}

// Gives `o`'s events to `b`, depth first, as json.dumps would write it. False when `b` refused
// the document (b.error() says why) or `o` holds what JSON cannot (`why`, in Python's words).
// The recursion is bounded: `b` refuses the 65th level of nesting (kMaxJsonDepth).
bool feed(JsonBuilder& b, PyObject* o, std::string& why) {
  if (o == Py_None) return b.null();
  if (PyBool_Check(o)) return b.boolean(o == Py_True);
  if (PyLong_Check(o)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(o, &overflow);
    if (overflow == 0) return b.number_integer(v);
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(o);
      if (!PyErr_Occurred()) return b.number_unsigned(u);
      PyErr_Clear();
    }
    const double d = PyLong_AsDouble(o);
    if (PyErr_Occurred()) {
      PyErr_Clear();
      why = "an integer is too large for a JSON number";
      return false;
    }
    return b.number_float(d);
  }
  if (PyFloat_Check(o)) {
    const double d = PyFloat_AS_DOUBLE(o);
    if (!std::isfinite(d)) {
      const char* name = std::isnan(d) ? "nan" : d > 0 ? "inf" : "-inf";
      why = std::string("Out of range float values are not JSON compliant: ") + name;
      return false;
    }
    return b.number_float(d);
  }
  if (PyUnicode_Check(o)) {
    std::string text;
    return utf8_text(o, text, why) && b.string(std::move(text));
  }
  if (PyDict_Check(o)) {
    if (!b.start_object()) return false;
    PyObject* k = nullptr;
    PyObject* v = nullptr;
    Py_ssize_t pos = 0;
    while (PyDict_Next(o, &pos, &k, &v)) {
      std::string key;
      if (!key_text(k, key, why) || !b.key(std::move(key)) || !feed(b, v, why)) return false;
    }
    return b.end_object();
  }
  if (PyList_Check(o) || PyTuple_Check(o)) {
    if (!b.start_array()) return false;
    const bool list = PyList_Check(o);
    for (Py_ssize_t i = 0; i < (list ? PyList_GET_SIZE(o) : PyTuple_GET_SIZE(o)); ++i) {
      if (!feed(b, list ? PyList_GET_ITEM(o, i) : PyTuple_GET_ITEM(o, i), why)) return false;
    }
    return b.end_array();
  }
  why = std::string("Object of type ") + Py_TYPE(o)->tp_name + " is not JSON serializable";
  return false;
}

}  // namespace

Json from_py(const py::handle& o, const std::string& what, const JsonLimits& limits) {
  // The reader of every user's JSON (base/json_parse.h), fed the value's events as it is walked.
  JsonBuilder builder(what, limits);
  std::string why;
  if (!feed(builder, o.ptr(), why) && builder.error().empty()) {
    throw Error(what +
                " must be JSON-shaped (dicts, lists, strings, finite numbers): " + escape(why));
  }
  return builder.take();  // throws the builder's refusal
}

curriculum::Curriculum curriculum_dict_from_py(const py::handle& o) {
  return curriculum::curriculum_from_json(from_py(o, "the curriculum", oomdp::kTaskJsonLimits));
}

std::optional<oomdp::Task> task_from_py(const py::handle& o, const std::string& what) {
  if (o.is_none()) return std::nullopt;
  if (py::isinstance<oomdp::Task>(o)) return o.cast<oomdp::Task>();
  if (!py::isinstance<py::dict>(o)) {
    throw Error(what +
                " must be a dict {\"goal\": ..., \"objects\": {...}} or an lfgen.Task, got " +
                py::str(py::type::of(o).attr("__name__")).cast<std::string>());
  }
  return oomdp::task_from_json(from_py(o, what, oomdp::kTaskJsonLimits));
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
