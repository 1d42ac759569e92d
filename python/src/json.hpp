#pragma once
// nlohmann::json documents (the reports' to_json()) as Python objects: objects as dicts (in the
// document's order), arrays as lists, numbers as int or float, null as None.
#include <nlohmann/json.hpp>

#include "bindings.hpp"

namespace neuroshard::python {

py::object to_python(const nlohmann::json& value);
py::object to_python(const nlohmann::ordered_json& value);

}  // namespace neuroshard::python
