// SPDX-License-Identifier: Apache-2.0
#pragma once
// Duet's wire types ⇄ Python, field by field through their introspection (mw::for_each_field): a struct is a dict
// of the IDL's field names, a sequence of numbers a numpy array, a dual quaternion a duet.DQ. From Python, fields
// not given keep their defaults; a field the type does not have or a value of the wrong type is a ValueError
// naming the field path.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <type_traits>
#include <vector>

#include "duet/mw/introspection.hpp"

namespace duet::python {

namespace py = pybind11;

template <typename T>
struct IsVector : std::false_type {};
template <typename E, typename A>
struct IsVector<std::vector<E, A>> : std::true_type {};

template <typename T>
inline py::object to_py(const T& v) {
  if constexpr (std::is_same_v<T, mw::DualQuaternion>) {
    return py::cast(v.to_dq());
  } else if constexpr (std::is_same_v<T, bool>) {
    return py::bool_(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return py::float_(v);
  } else if constexpr (std::is_integral_v<T>) {
    return py::int_(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return py::str(v);
  } else if constexpr (IsVector<T>::value) {
    if constexpr (std::is_same_v<typename T::value_type, double>) return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
    else {
      py::list l;
      for (const auto& e : v) l.append(to_py(e));
      return l;
    }
  } else {
    py::dict d;
    mw::for_each_field(v, [&](const char* name, const auto& f) { d[name] = to_py(f); });
    return d;
  }
}

// A dict (or DQ, for a dual quaternion) into T; fields not given keep their defaults, unknown ones are an error
// naming the path.
template <typename T>
inline void from_py(py::handle h, T& v, const std::string& path) {
  try {
    if constexpr (std::is_same_v<T, mw::DualQuaternion>) {
      if (py::isinstance<dq::DualQuaternion>(h)) {
        v = mw::DualQuaternion::from(h.cast<dq::DualQuaternion>());
        return;
      }
      const auto a = h.cast<std::vector<double>>();
      if (a.size() != 8) throw py::value_error(path + ": " + std::to_string(a.size()) + " numbers, expected a DQ or 8 numbers");
      v = {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]};
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      v = h.cast<T>();
    } else if constexpr (IsVector<T>::value) {
      v.clear();
      std::size_t i = 0;
      for (py::handle e : py::iter(h)) from_py(e, v.emplace_back(), path + "[" + std::to_string(i++) + "]");
    } else {
      const py::dict d = h.cast<py::dict>();
      std::size_t used = 0;
      mw::for_each_field(v, [&](const char* name, auto& f) {
        if (!d.contains(name)) return;
        ++used;
        from_py(d[name], f, path.empty() ? name : path + "." + name);
      });
      if (used != d.size())
        for (const auto& [k, _] : d) {
          bool known = false;
          mw::for_each_field(v, [&](const char* name, auto&) { known = known || py::str(k).cast<std::string>() == name; });
          if (!known) throw py::value_error((path.empty() ? "" : path + ": ") + "no field '" + py::str(k).cast<std::string>() + "'");
        }
    }
  } catch (const py::cast_error&) {
    throw py::value_error((path.empty() ? std::string("the sample") : path) + ": " + py::repr(h).cast<std::string>() +
                          " is not of the field's type");
  }
}

}  // namespace duet::python
