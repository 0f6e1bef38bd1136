#include "actions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace lfgen::python {

namespace py = pybind11;

namespace {

// "(1, 4)", "(4,)", "()": a shape as Python writes it.
template <typename Int>
std::string shape_text(const Int* dims, std::size_t ndim) {
  std::string s = "(";
  for (std::size_t d = 0; d < ndim; ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(dims[d]);
  }
  return s + (ndim == 1 ? ",)" : ")");
}

// "the action" (one env's) or "actions[i]" (row i of a batch): built only for a message.
std::string action_name(int index) {
  return index < 0 ? std::string("the action") : "actions[" + std::to_string(index) + "]";
}

// A Box action's finite values clipped to the bounds, as panda-gym and Gymnasium-Robotics clip
// theirs (an agent adding Gaussian noise relies on it); NaN and infinities are refused. An
// action inside the bounds is left bit for bit as it is.
void clip_box_action(std::span<float> a, const env::Space& space, int index) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(a[k])) {
      throw Error(action_name(index) + " has " + std::to_string(a[k]) + " at element " +
                  std::to_string(k) + "; give finite numbers (finite values outside " +
                  space.describe() + " are clipped to its bounds)");
    }
    a[k] = std::clamp(a[k], space.low()[k], space.high()[k]);
  }
}

// The batch's array -> out, element by element, for a C-contiguous array of T.
template <typename T>
void convert(const py::array& a, std::span<float> out) {
  const T* src = static_cast<const T*>(a.data());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(src[i]);
}

}  // namespace

void read_action(const py::handle& action, const env::Space& space, std::span<float> out) {
  const auto shown = [&] { return py::repr(action).cast<std::string>(); };
  if (space.is_discrete()) {
    const std::string want = "the action must be one integer in [0, " + std::to_string(space.n()) +
                             ") for " + space.describe() + ", got ";
    if (py::isinstance<py::array>(action)) {
      const auto a = py::reinterpret_borrow<py::array>(action);
      if (a.ndim() != 0) {
        throw Error(want + "an array of shape " +
                    shape_text(a.shape(), static_cast<std::size_t>(a.ndim())) + ": " + shown());
      }
    } else if (py::isinstance<py::sequence>(action)) {
      throw Error(want + shown());
    }
    double v = 0.0;
    try {
      v = action.cast<double>();
    } catch (const py::cast_error&) {
      throw Error(want + shown());
    }
    out[0] = static_cast<float>(v);
    if (!space.contains(out)) {
      throw Error("the action " + shown() + " is outside " + space.describe() +
                  "; give one inside the action space");
    }
    return;
  }
  py::array_t<float, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(action);
  } catch (const py::error_already_set&) {
  }
  const std::vector<int>& shape = space.shape();
  const std::string want = "the action must be " + std::to_string(out.size()) +
                           " numbers of shape " + shape_text(shape.data(), shape.size()) + " for " +
                           space.describe() + ", got ";
  if (!a) throw Error(want + shown());
  bool same = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; same && d < shape.size(); ++d) same = a.shape(d) == shape[d];
  if (!same) {
    throw Error(want + "shape " + shape_text(a.shape(), static_cast<std::size_t>(a.ndim())) + ": " +
                shown());
  }
  std::copy(a.data(), a.data() + out.size(), out.begin());
  clip_box_action(out, space, -1);
}

void read_actions(const py::array& actions, const env::Space& space, int num_envs,
                  std::span<float> out) {
  const int dim = space.flat_size();
  LFGEN_CHECK(out.size() == std::size_t(num_envs) * std::size_t(dim));
  const bool shape_ok =
      space.is_discrete()
          ? (actions.ndim() == 1 && actions.shape(0) == num_envs)
          : (actions.ndim() == 2 && actions.shape(0) == num_envs && actions.shape(1) == dim);
  if (!shape_ok) {
    const std::string got = shape_text(actions.shape(), static_cast<std::size_t>(actions.ndim()));
    throw Error("actions must have shape " +
                (space.is_discrete()
                     ? "(" + std::to_string(num_envs) + ",)"
                     : "(" + std::to_string(num_envs) + ", " + std::to_string(dim) + ")") +
                " (num_envs" + (space.is_discrete() ? "" : " x action size") + ") for " +
                space.describe() + ", got " + got);
  }
  const py::dtype dt = actions.dtype();
  const bool contiguous = (actions.flags() & py::array::c_style) != 0;
  if (contiguous && dt.is(py::dtype::of<std::int64_t>())) {
    convert<std::int64_t>(actions, out);
  } else if (contiguous && dt.is(py::dtype::of<std::int32_t>())) {
    convert<std::int32_t>(actions, out);
  } else if (contiguous && dt.is(py::dtype::of<float>())) {
    convert<float>(actions, out);
  } else if (contiguous && dt.is(py::dtype::of<double>())) {
    convert<double>(actions, out);
  } else {
    const char kind = dt.kind();
    if (kind != 'i' && kind != 'u' && kind != 'f' && kind != 'b') {
      throw Error("actions must be a numeric numpy array, got dtype " +
                  py::repr(dt).cast<std::string>());
    }
    auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(actions);
    std::copy(f.data(), f.data() + out.size(), out.begin());
  }
  for (int i = 0; i < num_envs; ++i) {
    const std::span<float> a(out.data() + std::size_t(i) * dim, dim);
    if (!space.is_discrete()) {
      clip_box_action(a, space, i);
    } else if (!space.contains(a)) {
      throw Error("actions[" + std::to_string(i) +
                  "] = " + (dim == 1 ? std::to_string(a[0]) : std::string("(vector)")) +
                  " is outside " + space.describe() + "; give actions inside the action space");
    }
  }
}

}  // namespace lfgen::python
