#pragma once
// What the binding files share: the functions that add each part of the API to the module, and
// the helpers that turn C++ storage into numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <span>

namespace neuroshard::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_models(py::module_& m);
void bind_connectivity(py::module_& m);
void bind_partition(py::module_& m);
void bind_ensemble(py::module_& m);
void bind_hw(py::module_& m);

// A one-dimensional numpy array over `values` without a copy; `owner` (the Python object that
// owns the storage) is kept alive as long as the array. Read-only unless `writeable`.
template <class T>
py::array_t<T> view(std::span<T> values, py::handle owner, bool writeable = true) {
  py::array_t<T> array({values.size()}, {sizeof(T)}, values.data(), owner);
  if (!writeable) py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}
template <class T>
py::array_t<T> view(std::span<const T> values, py::handle owner) {
  return view(std::span<T>(const_cast<T*>(values.data()), values.size()), owner, false);
}

// A new array holding a copy of `values`.
template <class T>
py::array_t<T> copy(std::span<const T> values) {
  py::array_t<T> array(values.size());
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

// Marks an array read-only (a copy whose writes would not reach the simulation).
inline void make_read_only(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace neuroshard::python
