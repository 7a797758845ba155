// The groups of axo._axo, each bound in its own file (module.cpp calls them in this order).
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace axo::python {

namespace py = pybind11;

void bind_readers(py::module_& m);  ///< readers.cpp: every log format
void bind_fits(py::module_& m);     ///< fits.cpp: motor fits, muscle calibration, validation, packs
void bind_models(py::module_& m);   ///< models.cpp: the physics and the runtime's steps

}  // namespace axo::python
