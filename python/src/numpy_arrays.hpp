// numpy arrays over C++ vectors without copying: the vector is moved onto the heap and the array
// views its storage, owning it through a capsule (freed when the last view goes). Vectors of
// fixed-size rows (std::array<T, K>) become (N, K) arrays the same way, their layout being
// contiguous. Arrays coming in are taken as float64 C-contiguous (numpy converts when needed).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <vector>

namespace axo::python {

namespace py = pybind11;

template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, owned->data(), free_when_done);
}

template <class T, std::size_t K>
py::array_t<T> to_numpy(std::vector<std::array<T, K>>&& v) {
  auto* owned = new std::vector<std::array<T, K>>(std::move(v));
  py::capsule free_when_done(
      owned, [](void* p) { delete static_cast<std::vector<std::array<T, K>>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size()), static_cast<py::ssize_t>(K)},
                        owned->empty() ? nullptr : owned->front().data(), free_when_done);
}

using InputArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A 1-D float64 array's values (one copy, into the vector the C++ code takes).
inline std::vector<double> to_vector(const InputArray& a, const char* name) {
  if (a.ndim() != 1) throw py::value_error(std::string(name) + ": expected a 1-D array");
  return std::vector<double>(a.data(), a.data() + a.size());
}

}  // namespace axo::python
