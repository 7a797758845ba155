// nlohmann::json <-> Python objects, through the json module (packs are small; one dump and one
// parse keep every number exactly as the pack file has it).
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace axo::python {

namespace py = pybind11;

inline py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

inline nlohmann::json from_python(const py::handle& o) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

}  // namespace axo::python
