// Bindings of compiled plugins through the C ABI version 3 (railhopf/plugin.h; version 2 loads
// too, on the ideal track): the table a plugin declares, and its model on a contact source and a track.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "railhopf/plugin_model.hpp"

namespace py = pybind11;

namespace {

const railhopf_model* model_of(const py::capsule& cap) {
  const std::string name = cap.name() ? cap.name() : "";
  if (name != RAILHOPF_MODEL_CAPSULE && name != RAILHOPF_MODEL_CAPSULE_V2)
    throw py::value_error(std::string("capsule must be named '") + RAILHOPF_MODEL_CAPSULE + "' (or '" +
                          RAILHOPF_MODEL_CAPSULE_V2 + "')");
  const auto* m = static_cast<const railhopf_model*>(cap.get_pointer());
  if ((name == RAILHOPF_MODEL_CAPSULE) != (m->abi == RAILHOPF_PLUGIN_ABI))  // the struct's layout follows its ABI
    throw py::value_error("capsule '" + name + "' holds a railhopf_model of ABI " + std::to_string(m->abi));
  return m;
}

template <class F>
auto translated(F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw railhopf::ModelDomainError(e.what());
  }
}

}  // namespace

void register_plugin(py::module_& m) {
  using railhopf::PluginModel;
  m.attr("PLUGIN_ABI") = RAILHOPF_PLUGIN_ABI;
  m.def(
      "plugin_table",
      [](py::capsule cap) {
        const railhopf::ModelTable t = translated([&] { return railhopf::plugin_table(*model_of(cap)); });
        py::list parameters;
        for (const auto& p : t.parameters)
          parameters.append(py::make_tuple(p.name, p.unit, p.description, railhopf::check_name(p.check)));
        py::dict d;
        d["name"] = t.name;
        d["description"] = t.description;
        d["states"] = py::tuple(py::cast(t.states));
        d["parameters"] = py::tuple(parameters);
        d["outputs"] = py::tuple(py::cast(t.outputs));
        d["coordinates"] = py::tuple(py::cast(t.coordinates));
        d["contact_coordinates"] = py::tuple(py::cast(t.contact_coordinates));
        d["uses_contact"] = model_of(cap)->uses_contact != 0;
        d["wheelset_positions"] = py::tuple(py::cast(railhopf::plugin_wheelset_positions(*model_of(cap))));
        return d;
      },
      py::arg("capsule"),
      "The table a plugin's railhopf_model declares: name, description, states, parameters (name, unit, "
      "description, check), outputs, coordinates, contact_coordinates, uses_contact, wheelset_positions [m].");
  py::class_<PluginModel, railhopf::Model, std::shared_ptr<PluginModel>>(
      m, "PluginModel", "A model from a compiled plugin through the C ABI version 3 (railhopf/plugin.h).")
      .def(py::init([](py::capsule cap, std::vector<double> p, std::shared_ptr<railhopf::contact::ContactSource> src) {
             // keep the capsule (and so the plugin's module) alive as long as the model
             auto model = translated([&] {
               return std::make_shared<PluginModel>(model_of(cap), std::move(p),
                                                    std::shared_ptr<const railhopf::contact::ContactSource>(src));
             });
             return model;
           }),
           py::arg("capsule"), py::arg("parameters"), py::arg("contact") = nullptr, py::keep_alive<1, 2>())
      .def_property_readonly("r0", &PluginModel::centred_rolling_radius,
                             "Centred rolling radius of the contact source [m] (0 without contact).")
      .def_property_readonly("takes_track", &PluginModel::takes_track,
                             "The plugin declares its wheelsets (ABI 3): it runs on a track input.")
      .def(
          "set_track",
          [](PluginModel& self, std::shared_ptr<railhopf::TrackInput> track) {
            if (!self.takes_track())
              throw railhopf::ModelDomainError(self.table().name + ": the plugin declares no wheelsets (ABI 3), "
                                               "so it takes no track input");
            self.set_track(std::shared_ptr<const railhopf::TrackInput>(std::move(track)));
          },
          py::arg("track").none(true), "Drive the model by a track input (None: the ideal track).")
      .def_property_readonly("wheelset_positions", &PluginModel::wheelset_positions,
                             "Longitudinal positions of the wheelsets [m], forward positive (empty: no track input).")
      .def_property_readonly("has_track", [](const PluginModel& self) { return static_cast<bool>(self.track()); });
}
