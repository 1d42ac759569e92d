// The hardware layer: chip profiles, and trained experts compiled for one (mapped onto integer
// compartments, quantised, allocated to cores), the report read as a dict.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>

#include "interruptible.hpp"
#include "json.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/hw/compile.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::python {

namespace {

namespace fs = std::filesystem;

// A built-in profile by name, or a profile file.
hw::ResourceProfile resolve_profile(const std::string& name_or_file) {
  if (fs::is_regular_file(name_or_file)) return hw::load_profile(name_or_file);
  return hw::builtin_profile(name_or_file);
}

// A trained expert as the hardware layer receives it: as it answers queries (the configuration's
// test-time variant applied), with the configuration's neurons and connections.
hw::NamedExpert hardware_expert(const ensemble::ExpertConfig& config, const ensemble::ExpertModel& model) {
  return {ensemble::expert_name(model.block), ensemble::answering_spec(config, model)};
}

hw::CompileOptions compile_options(int weight_bits, const std::string& thresholds, const std::string& placement) {
  hw::CompileOptions options;
  options.quantiser.weight_bits = weight_bits;
  if (thresholds == "cluster")
    options.quantiser.thresholds = hw::ThresholdPolicy::Cluster;
  else if (thresholds == "split-cores")
    options.quantiser.thresholds = hw::ThresholdPolicy::SplitCores;
  else
    fail_parameter("compile: thresholds must be 'cluster' or 'split-cores', got '{}'", thresholds);
  options.allocation.thresholds = options.quantiser.thresholds;
  if (placement == "greedy")
    options.allocation.placement = hw::PlacementStrategy::Greedy;
  else if (placement == "traffic-aware")
    options.allocation.placement = hw::PlacementStrategy::TrafficAware;
  else
    fail_parameter("compile: placement must be 'greedy' or 'traffic-aware', got '{}'", placement);
  return options;
}

hw::Backend backend_from(const std::string& name) {
  for (const hw::Backend b : {hw::Backend::FloatConductance, hw::Backend::FloatCurrent, hw::Backend::FixedCurrent,
                              hw::Backend::FixedConductance})
    if (name == hw::backend_name(b)) return b;
  fail_parameter("backend must be one of float_conductance, float_current, fixed_current, fixed_conductance, got '{}'",
                 name);
}

}  // namespace

void bind_hw(py::module_& m) {
  py::class_<hw::ResourceProfile>(m, "ResourceProfile", "A neuromorphic chip described as data")
      .def_readonly("name", &hw::ResourceProfile::name)
      .def_readonly("description", &hw::ResourceProfile::description)
      .def("to_dict", [](const hw::ResourceProfile& p) { return to_python(p.to_json()); })
      .def(
          "to_json", [](const hw::ResourceProfile& p, int indent) { return p.to_json().dump(indent); },
          py::arg("indent") = 2);
  m.def("builtin_profile", &hw::builtin_profile, py::arg("name"), "A shipped profile: 'loihi1' or 'loihi2'");
  m.def("load_profile", &hw::load_profile, py::arg("file"));
  m.def("builtin_profile_directory", &hw::builtin_profile_directory);

  py::class_<hw::HardwareReport>(m, "HardwareReport", "Compiled experts: every form of each, and their allocation")
      .def_readonly("profile", &hw::HardwareReport::profile)
      .def_property_readonly("experts", [](const hw::HardwareReport& r) { return r.experts.size(); })
      .def(
          "to_dict", [](const hw::HardwareReport& r) { return to_python(r.to_json()); },
          "The report as the command line's hardware_report.json holds it")
      .def(
          "to_json", [](const hw::HardwareReport& r, int indent) { return r.to_json().dump(indent); },
          py::arg("indent") = 2)
      .def("to_table", &hw::HardwareReport::to_table);

  m.def(
      "compile",
      [](const std::vector<ensemble::ExpertModel>& experts, const ensemble::ExpertConfig& config,
         const std::string& profile, int weight_bits, const std::string& thresholds, const std::string& placement) {
        if (experts.empty()) fail_parameter("compile: experts is empty, expected at least one trained expert");
        std::vector<hw::NamedExpert> networks;
        for (const auto& expert : experts) networks.push_back(hardware_expert(config, expert));
        const hw::ResourceProfile chip = resolve_profile(profile);
        const hw::CompileOptions options = compile_options(weight_bits, thresholds, placement);
        py::gil_scoped_release unlocked;
        return hw::compile(networks, chip, options);
      },
      py::arg("experts"), py::arg("config"), py::arg("profile") = "loihi1", py::arg("weight_bits") = 8,
      py::arg("thresholds") = "cluster", py::arg("placement") = "greedy",
      "Maps, quantises and allocates trained experts (ExpertModel, made with `config`) on a chip profile (a "
      "built-in name or a profile file)");

  m.def(
      "measure_queries",
      [](hw::HardwareReport& report, const std::vector<std::vector<float>>& query_rates, std::uint64_t seed,
         const std::string& backend, double initial_rest_ms, double image_ms, double rest_ms) {
        const hw::Backend chosen = backend_from(backend);
        Interruptible run;
        run.run([&] { hw::measure_queries(report, query_rates, {initial_rest_ms, image_ms, rest_ms}, seed, chosen); });
        return to_python(report.queries->to_json());
      },
      py::arg("report"), py::arg("query_rates"), py::arg("seed") = 1, py::arg("backend") = "fixed_current",
      py::arg("initial_rest_ms") = 500.0, py::arg("image_ms") = 350.0, py::arg("rest_ms") = 150.0,
      "Presents every query (input rates, Hz) to every compiled expert's fixed-point model, counts the operations and "
      "returns their price (energy, time) as a dict; the report keeps it");
}

}  // namespace neuroshard::python
