// axo._axo: the compiled half of the axo Python package (python/axo/ wraps it with typed records
// and docstrings). Errors become Python exceptions: a file's problem is axo.InputError (with
// .file, .line and .problem), a pack's refused field axo.PackError, a bad argument ValueError.
#include <pybind11/pybind11.h>

#include "axo/ident/io/input_error.hpp"
#include "axo/models/pack/field_error.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/pack_error.hpp"
#include "axo_git_revision.h"
#include "bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_axo, m) {
  m.doc() = "axo-ident's C++ core (readers, fits, validation, models, runtime)";
  m.attr("__version__") = AXO_VERSION;
  m.attr("git_revision") = AXO_GIT_REVISION;
  m.attr("pack_format") = axo::models::kPackFormat;
  m.attr("pack_version") = axo::models::kPackVersion;
  static py::exception<axo::ident::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<std::runtime_error> pack_error(m, "PackError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const axo::ident::InputError& e) {
      PyObject* type = input_error.ptr();
      py::object value =
          py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", e.what()));
      value.attr("file") = e.file();
      value.attr("line") = e.line();
      value.attr("problem") = e.problem();
      PyErr_SetObject(type, value.ptr());
    } catch (const axo::runtime::PackError& e) {
      pack_error(e.what());
    } catch (const axo::models::FieldError& e) {
      pack_error(e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  axo::python::bind_readers(m);
  axo::python::bind_fits(m);
  axo::python::bind_models(m);
}
