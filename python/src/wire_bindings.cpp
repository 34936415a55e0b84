// SPDX-License-Identifier: Apache-2.0
// The wire from Python: a participant on a domain with either vendor (and a security identity, as the CLI's
// --identity), readers and writers of Duet's types by topic name, and discovery. Samples cross as dicts of the
// IDL's field names — numbers as floats/ints, sequences of numbers as numpy arrays, dual quaternions as duet.DQ —
// converted field by field through the types' introspection (no JSON in between). Waiting releases the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <type_traits>

#include "bindings.hpp"
#include "convert.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/qos.hpp"
#include "duet/mw/topics.hpp"

namespace py = pybind11;

namespace duet::python {
namespace {

mw::TypeId type_of(const std::string& name) {
  mw::TypeId id;
  if (mw::type_from_name(name, id) || mw::type_from_name("duet::msg::" + name, id)) return id;
  throw py::value_error("'" + name + "' is not a Duet type (KinematicState, JointVelocityCommand, TaskStatus, TaskEvent, ...)");
}

struct Reader {
  virtual ~Reader() = default;
  virtual py::object take() = 0;  // a dict, or None
  virtual bool wait(std::int64_t timeout_ns) = 0;
  virtual int writers() = 0;
};
struct Writer {
  virtual ~Writer() = default;
  virtual bool publish(py::handle sample) = 0;
  virtual int readers() = 0;
};

template <typename T>
struct TypedReader final : Reader {
  TypedReader(mw::Participant& p, const std::string& topic, const mw::Qos& q) : sub(p, topic, q) {}
  py::object take() override {
    if (!sub.take(scratch)) return py::none();
    return to_py(scratch);
  }
  bool wait(std::int64_t timeout_ns) override {
    py::gil_scoped_release unlocked;
    return sub.wait_for_data(timeout_ns);
  }
  int writers() override { return sub.status().matched_writers; }
  mw::Subscriber<T> sub;
  T scratch{};
};

template <typename T>
struct TypedWriter final : Writer {
  TypedWriter(mw::Participant& p, const std::string& topic, const mw::Qos& q) : pub(p, topic, q) {}
  bool publish(py::handle sample) override {
    T v{};
    from_py(sample, v, "");
    return pub.publish(v);
  }
  int readers() override { return pub.status().matched_readers; }
  mw::Publisher<T> pub;
};

// The Python object keeps the participant; readers and writers keep it alive (py::keep_alive) and the vendor
// participant outlives them anyway.
struct PyParticipant {
  std::unique_ptr<mw::Participant> p;
};

mw::Qos qos_named(const std::string& q, double period_s) {
  if (q == "reliable" || q == "command") return mw::command_qos();
  if (q == "state") return mw::state_qos(static_cast<std::int64_t>(period_s * 1e9));
  if (q == "best_effort") return {mw::Reliability::kBestEffort, mw::Durability::kVolatile, 100, 0, 0};
  throw py::value_error("qos '" + q + "': expected best_effort, reliable (command) or state");
}

}  // namespace

void bind_wire(py::module_& m) {
  py::class_<Reader>(m, "Reader", "Samples of one topic: take() → dict or None, wait(timeout_s) → bool.")
      .def("take", &Reader::take)
      .def("wait", [](Reader& r, double timeout_s) { return r.wait(static_cast<std::int64_t>(timeout_s * 1e9)); }, py::arg("timeout_s"))
      .def_property_readonly("matched_writers", &Reader::writers);
  py::class_<Writer>(m, "Writer", "publish(dict) → bool; fields not given keep their defaults.")
      .def("publish", &Writer::publish, py::arg("sample"))
      .def_property_readonly("matched_readers", &Writer::readers);
  py::class_<PyParticipant>(m, "Participant", "A DDS participant: Participant(domain, backend='cyclonedds', interface='', peers=[], identity='').")
      .def(py::init([](int domain, const std::string& backend, const std::string& interface, const std::vector<std::string>& peers,
                       const std::string& identity) {
             mw::ParticipantOptions o;
             o.domain = domain;
             o.backend = mw::parse_backend(backend);
             o.interface = interface;
             o.peers = peers;
             o.security_enclave = identity;
             return PyParticipant{mw::Participant::create(o)};
           }),
           py::arg("domain"), py::arg("backend") = "cyclonedds", py::arg("interface") = "", py::arg("peers") = std::vector<std::string>{},
           py::arg("identity") = "")
      .def("reader", [](PyParticipant& p, const std::string& topic, const std::string& type, const std::string& qos) {
             const mw::Qos q = qos_named(qos, 0.01);
             return mw::with_type(type_of(type), [&]<typename T>() -> std::unique_ptr<Reader> { return std::make_unique<TypedReader<T>>(*p.p, topic, q); });
           }, py::arg("topic"), py::arg("type"), py::arg("qos") = "best_effort", py::keep_alive<0, 1>(),
           "A reader of `topic` of Duet type `type` (best_effort depth 100 matches every writer; reliable for commands).")
      .def("writer", [](PyParticipant& p, const std::string& topic, const std::string& type, const std::string& qos, double period_s) {
             const mw::Qos q = qos_named(qos, period_s);
             return mw::with_type(type_of(type), [&]<typename T>() -> std::unique_ptr<Writer> { return std::make_unique<TypedWriter<T>>(*p.p, topic, q); });
           }, py::arg("topic"), py::arg("type"), py::arg("qos") = "reliable", py::arg("period_s") = 0.01, py::keep_alive<0, 1>(),
           "A writer of `topic` (reliable keep-last 1 as commands and events; 'state' with the publisher's period).")
      .def("topics", [](PyParticipant& p) {
             py::list l;
             for (const mw::EndpointInfo& e : p.p->endpoints()) {
               py::dict d;
               d["topic"] = e.topic;
               d["type"] = e.type;
               d["writer"] = e.is_writer;
               d["guid"] = e.guid;
               l.append(d);
             }
             return l;
           }, "The endpoints discovery has reported so far (topic, type, writer, guid).")
      .def_property_readonly("domain", [](const PyParticipant& p) { return p.p->domain(); });
  m.def("topic", [](const std::string& robot, const std::string& instance, const std::string& leaf) { return mw::topic(robot, instance, leaf); },
        py::arg("robot"), py::arg("instance"), py::arg("leaf"), "Duet's topic name duet/<robot>/<instance>/<leaf>.");
}

}  // namespace duet::python
