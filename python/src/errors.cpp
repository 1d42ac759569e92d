// C++ exceptions as Python exceptions with the C++ message. Each neuroshard error class has its
// Python counterpart under neuroshard (Error, ParameterError, DataError, ConfigError,
// ModelFileError, ProfileError); a parameter error is also a ValueError, the Python convention
// for a value out of its domain.
#include "bindings.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::python {

namespace {

// A new exception class of the module, derived from `bases` (a class or a tuple of classes).
py::object exception_class(py::module_& m, const char* name, py::handle bases, const char* doc) {
  const std::string qualified = std::string("neuroshard.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  py::object result = py::reinterpret_steal<py::object>(type);
  m.attr(name) = result;
  return result;
}

}  // namespace

void bind_errors(py::module_& m) {
  // Kept for the life of the interpreter, as the translator below refers to them.
  static py::object error, parameter, data, config, model_file, profile;
  error = exception_class(m, "Error", PyExc_RuntimeError, "An error raised by neuroshard.");
  parameter = exception_class(m, "ParameterError", py::make_tuple(error, py::handle(PyExc_ValueError)),
                              "A model, projection or run was given a value outside its domain.");
  data =
      exception_class(m, "DataError", error, "Place-recognition data (images, traverses, lists) that cannot be used.");
  config =
      exception_class(m, "ConfigError", data, "A protocol configuration that is invalid; the message names the field.");
  model_file =
      exception_class(m, "ModelFileError", data,
                      "A trained-expert or counts file that is corrupt, truncated or of another configuration.");
  profile = exception_class(m, "ProfileError", error, "A chip resource profile that is malformed.");

  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ensemble::ConfigError& e) {
      PyErr_SetString(config.ptr(), e.what());
    } catch (const ensemble::ModelFileError& e) {
      PyErr_SetString(model_file.ptr(), e.what());
    } catch (const ensemble::DataError& e) {
      PyErr_SetString(data.ptr(), e.what());
    } catch (const hw::ProfileError& e) {
      PyErr_SetString(profile.ptr(), e.what());
    } catch (const ParameterError& e) {
      PyErr_SetString(parameter.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
}

}  // namespace neuroshard::python
