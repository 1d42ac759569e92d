// The place-recognition layer: protocol configurations, the staged pipeline, trained experts and
// what makes and answers them (training, the record and query passes, pre-processing).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "interruptible.hpp"
#include "json.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "neuroshard/ensemble/report.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/training.hpp"
#include "parameters.hpp"

namespace neuroshard::python {

using namespace neuroshard::ensemble;
namespace fs = std::filesystem;

namespace {

using ImageArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
constexpr std::size_t kPixels = std::size_t(kPlaceSide) * kPlaceSide;

// Place images from an array of 28 x 28 images (any shape whose size is a multiple of 784:
// (n, 28, 28), (n, 784), one (28, 28) image); `what` names the argument in errors.
std::vector<PlaceImage> images_from(const ImageArray& array, const char* what) {
  const auto size = static_cast<std::size_t>(array.size());
  if (size == 0 || size % kPixels != 0 ||
      (array.ndim() >= 1 && array.shape(array.ndim() - 1) != kPlaceSide &&
       array.shape(array.ndim() - 1) != py::ssize_t(kPixels)))
    fail_parameter("{} must hold {} x {} images (shape (n, {}, {}) or (n, {})), got an array of shape {}", what,
                   kPlaceSide, kPlaceSide, kPlaceSide, kPlaceSide, kPixels, std::string(py::str(array.attr("shape"))));
  std::vector<PlaceImage> images(size / kPixels);
  for (std::size_t i = 0; i < images.size(); ++i) std::copy_n(array.data() + i * kPixels, kPixels, images[i].begin());
  return images;
}

PlaceImage image_from(const ImageArray& array) {
  if (array.size() != py::ssize_t(kPixels))
    fail_parameter("image must be {} x {} pixels, got an array of shape {}", kPlaceSide, kPlaceSide,
                   std::string(py::str(array.attr("shape"))));
  return images_from(array, "image").front();
}

py::array_t<std::uint8_t> image_array(const PlaceImage& image) {
  py::array_t<std::uint8_t> array({kPlaceSide, kPlaceSide});
  std::copy(image.begin(), image.end(), array.mutable_data());
  return array;
}

template <class Matrix>
py::array_t<typename Matrix::Scalar> matrix_copy(const Matrix& m) {
  py::array_t<typename Matrix::Scalar> array({m.rows(), m.cols()});
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) array.mutable_at(r, c) = m(r, c);
  return array;
}

// The pipeline with its progress callable and a way to stop it (interruptible.hpp).
class Pipeline {
 public:
  Pipeline(ProtocolConfig config, fs::path out, py::object progress, std::optional<fs::path> experts)
      : run_(std::move(progress)),
        pipeline_(
            std::move(config), std::move(out),
            [run = run_](const std::string& stage, std::size_t done, std::size_t total) {
              run.report(stage, done, total);
            },
            experts.value_or(fs::path())) {}

  void stage(void (VprPipeline::*call)()) {
    run_.run([&] { (pipeline_.*call)(); });
  }
  VprPipeline& pipeline() { return pipeline_; }

 private:
  Interruptible run_;
  VprPipeline pipeline_;
};

ExpertModel trained(const ExpertConfig& config, ExpertModel initial, const std::vector<ImageArray>& references,
                    py::object progress) {
  std::vector<std::vector<PlaceImage>> storage;
  for (std::size_t t = 0; t < references.size(); ++t)
    storage.push_back(images_from(references[t], fmt::format("references[{}]", t).c_str()));
  PlaceImages spans(storage.begin(), storage.end());
  Interruptible run(std::move(progress));
  ExpertModel model;
  run.run([&] {
    model = train_expert(config, std::move(initial), spans,
                         [&](std::size_t done, std::size_t total) { run.report("train", done, total); });
  });
  return model;
}

py::tuple responded(const ExpertConfig& config, const ExpertModel& model, const ImageArray& images, Pass pass,
                    py::object progress) {
  const std::vector<PlaceImage> shown = images_from(images, "images");
  Interruptible run(std::move(progress));
  Responses responses;
  run.run([&] {
    responses = respond(config, model, shown, pass,
                        [&](std::size_t done, std::size_t total) { run.report("respond", done, total); });
  });
  return py::make_tuple(matrix_copy(responses.counts), matrix_copy(responses.first_spikes));
}

// The nested parameter structs of an expert configuration, read as dicts and assigned from dicts
// (the keys given change, the others keep their values).
template <class P>
auto parameters_property(P ExpertConfig::*member, const char* owner) {
  return std::make_pair([member](const ExpertConfig& c) { return as_dict(c.*member); },
                        [member, owner](ExpertConfig& c, const py::dict& values) { apply(c.*member, values, owner); });
}

void bind_configs(py::module_& m) {
  py::class_<ExpertConfig> expert(m, "ExpertConfig", "Everything that defines one expert module");
  expert.def(py::init<>(), "The reference expert")
      .def_readwrite("inputs", &ExpertConfig::inputs)
      .def_readwrite("excitatory", &ExpertConfig::excitatory)
      .def_readwrite("dt_ms", &ExpertConfig::dt_ms)
      .def_readwrite("w_exc_to_inh", &ExpertConfig::w_exc_to_inh)
      .def_readwrite("w_inh_to_exc", &ExpertConfig::w_inh_to_exc)
      .def_readwrite("initial_weight_scale", &ExpertConfig::initial_weight_scale)
      .def_readwrite("max_delay_ms", &ExpertConfig::max_delay_ms)
      .def_readwrite("stimulus_ms", &ExpertConfig::stimulus_ms)
      .def_readwrite("rest_ms", &ExpertConfig::rest_ms)
      .def_readwrite("initial_rest_ms", &ExpertConfig::initial_rest_ms)
      .def_readwrite("intensity", &ExpertConfig::intensity)
      .def_readwrite("epochs", &ExpertConfig::epochs)
      .def_readwrite("assignment_epochs", &ExpertConfig::assignment_epochs)
      .def_readwrite("normalisation_total", &ExpertConfig::normalisation_total)
      .def_readwrite("theta_test_mv", &ExpertConfig::theta_test_mv)
      .def_property_readonly("input_coding",
                             [](const ExpertConfig& c) { return std::string(to_string(c.input_coding)); })
      .def_property_readonly("input_delays",
                             [](const ExpertConfig& c) { return std::string(to_string(c.input_delays)); })
      .def_property_readonly("training_rule",
                             [](const ExpertConfig& c) { return std::string(to_string(c.training_rule)); })
      .def_property_readonly("rest_integration",
                             [](const ExpertConfig& c) { return std::string(to_string(c.rest_integration)); })
      .def_property_readonly("query_mode", [](const ExpertConfig& c) { return std::string(to_string(c.query.mode)); })
      .def_property_readonly("theta_at_test",
                             [](const ExpertConfig& c) { return std::string(to_string(c.theta_at_test)); })
      .def_property_readonly("input_gain", [](const ExpertConfig& c) { return copy<float>(c.input_gain); })
      .def("training_hash", &ExpertConfig::training_hash)
      .def("hash", &ExpertConfig::hash)
      .def("describe", &ExpertConfig::describe)
      .def("describe_training", &ExpertConfig::describe_training);
  {
    auto [get, set] = parameters_property(&ExpertConfig::exc, "lif_cond_adaptive");
    expert.def_property("exc", get, set, "The excitatory neurons' parameters, a dict");
  }
  {
    auto [get, set] = parameters_property(&ExpertConfig::inh, "lif_cond");
    expert.def_property("inh", get, set, "The inhibitory neurons' parameters, a dict");
  }
  {
    auto [get, set] = parameters_property(&ExpertConfig::stdp, "trace STDP");
    expert.def_property("stdp", get, set, "The input synapses' trace STDP parameters, a dict");
  }

  py::class_<ProtocolConfig>(m, "ProtocolConfig", "A place-recognition protocol as its configuration file gives it")
      .def_property_readonly("file", [](const ProtocolConfig& c) { return c.file; })
      .def_readonly("protocol", &ProtocolConfig::protocol)
      .def_readwrite("seed", &ProtocolConfig::seed)
      .def_readwrite("threads", &ProtocolConfig::threads, "Worker threads (0: every hardware thread)")
      .def_property_readonly("data_root", [](const ProtocolConfig& c) { return c.data_root; })
      .def_property_readonly(
          "calibration",
          [](const ProtocolConfig& c) { return py::make_tuple(c.calibration.first, c.calibration.last); },
          "(first, last): the calibration block's places [first, last)")
      .def_property_readonly(
          "test", [](const ProtocolConfig& c) { return py::make_tuple(c.test.first, c.test.last); },
          "(first, last): the test block's places [first, last)")
      .def_readonly("block_size", &ProtocolConfig::block_size)
      .def_readonly("tolerance", &ProtocolConfig::tolerance)
      .def_readwrite("expert", &ProtocolConfig::expert)
      .def_readonly("theta_h_grid", &ProtocolConfig::theta_h_grid)
      .def_readonly("sequence_lengths", &ProtocolConfig::sequence_lengths)
      .def_readonly("recommended", &ProtocolConfig::recommended)
      .def_property_readonly("fusion", [](const ProtocolConfig& c) { return std::string(to_string(c.fusion)); });

  m.def("load_protocol_config", &load_protocol_config, py::arg("file"), py::arg("data_root") = py::none(),
        "Loads a .toml or .json protocol configuration; data_root replaces its [data].root");
  m.def("parse_protocol_config", &parse_protocol_config, py::arg("text"), py::arg("format"),
        py::arg("origin") = "<string>", py::arg("base_folder") = fs::path("."), py::arg("data_root") = py::none(),
        "Parses configuration text (format 'toml' or 'json'); origin names it in errors");
}

void bind_experts(py::module_& m) {
  py::enum_<Pass>(m, "Pass", "One pass of an expert (its random stream is keyed by it)")
      .value("Train", Pass::Train)
      .value("Record", Pass::Record)
      .value("Query", Pass::Query);
  m.attr("UNASSIGNED") = kUnassigned;
  m.attr("NO_FIRST_SPIKE") = kNoFirstSpike;

  py::class_<ExpertModel>(m, "ExpertModel", "A trained (or initial) expert: weights, delays, theta, assignment")
      .def(py::init<>())
      .def_readwrite("block", &ExpertModel::block)
      .def_readwrite("first_place", &ExpertModel::first_place)
      .def_readwrite("places", &ExpertModel::places)
      .def_readwrite("seed", &ExpertModel::seed)
      .def_readwrite("config_hash", &ExpertModel::config_hash)
      .def_readwrite("weights", &ExpertModel::weights,
                     "inputs x excitatory (float32), a read-only view; assign an array to change it")
      .def_readwrite("delays_ms", &ExpertModel::delays_ms,
                     "inputs x excitatory (float32), a read-only view; assign an array to change it")
      .def_property(
          "theta_mv", [](const ExpertModel& e) { return copy<float>(e.theta_mv); },
          [](ExpertModel& e, const std::vector<float>& theta) { e.theta_mv = theta; }, "Per excitatory neuron, a copy")
      .def_property(
          "assignment", [](const ExpertModel& e) { return copy<std::int32_t>(e.assignment); },
          [](ExpertModel& e, const std::vector<std::int32_t>& a) { e.assignment = a; },
          "Per excitatory neuron: its place offset in the block, or UNASSIGNED; a copy");

  m.def("load_expert", &load_expert, py::arg("file"), py::arg("config_hash") = 0,
        "Loads a trained expert (.nsx); a non-zero config_hash must match the one it was trained with");
  m.def("save_expert", &save_expert, py::arg("file"), py::arg("model"));
  m.def("initial_expert", &initial_expert, py::arg("config"), py::arg("seed"), py::arg("block"), py::arg("first_place"),
        py::arg("places"), "Random initial weights and delays, keyed by (seed, block)");
  m.def("test_time_model", &test_time_model, py::arg("config"), py::arg("model"),
        "The model as it answers queries under the configuration's test-time variant");
  m.def("train_expert", &trained, py::arg("config"), py::arg("initial"), py::arg("references"),
        py::arg("progress") = py::none(),
        "Trains an expert on its places: references holds one (places, 28, 28) uint8 array per reference traverse; "
        "progress(stage, done, total) is called after every presentation");
  m.def(
      "respond", &responded, py::arg("config"), py::arg("model"), py::arg("images"), py::arg("pass_") = Pass::Query,
      py::arg("progress") = py::none(),
      "Shows an expert the images (n, 28, 28) in turn, learning off; returns (counts, first_spikes), images x neurons");
  m.def("presentation_steps", &presentation_steps, py::arg("config"), py::arg("pass_"));

  m.def(
      "preprocess_image", [](const fs::path& file) { return image_array(preprocess_image(file)); }, py::arg("file"),
      "Reads an image file as the pipeline does: 28 x 28 grey, patch-normalised, 8 bits");
  m.def(
      "rates_hz",
      [](const ImageArray& image, double intensity) { return copy<float>(rates_hz(image_from(image), intensity)); },
      py::arg("image"), py::arg("intensity") = 4.0, "Poisson rate of every input: pixel / intensity Hz");
  m.def(
      "input_rates",
      [](const ImageArray& image, const ExpertConfig& config) {
        return copy<float>(input_rates(image_from(image), config));
      },
      py::arg("image"), py::arg("config"),
      "The input rates (Hz) of an image under the configuration's input coding and gain");
}

void bind_pipeline(py::module_& m) {
  py::class_<Pipeline>(m, "VprPipeline",
                       "The place-recognition protocol as stages (train, record, calibrate, evaluate) that read and "
                       "write files in one output folder; an interrupted run resumes")
      .def(py::init<ProtocolConfig, fs::path, py::object, std::optional<fs::path>>(), py::arg("config"), py::arg("out"),
           py::arg("progress") = py::none(), py::arg("experts") = py::none(),
           "progress(stage, done, total) is called as long stages go on; experts: the folder of trained experts "
           "(default OUT/experts)")
      .def("train", [](Pipeline& p) { p.stage(&VprPipeline::train); })
      .def("record", [](Pipeline& p) { p.stage(&VprPipeline::record); })
      .def("calibrate", [](Pipeline& p) { p.stage(&VprPipeline::calibrate); })
      .def("evaluate", [](Pipeline& p) { p.stage(&VprPipeline::evaluate); })
      .def(
          "run", [](Pipeline& p) { p.stage(&VprPipeline::run); }, "Every stage in order")
      .def_property_readonly(
          "config", [](Pipeline& p) { return p.pipeline().config(); }, "A copy of the protocol configuration")
      .def_property_readonly("theta_h", [](Pipeline& p) { return p.pipeline().theta_h(); })
      .def(
          "results", [](Pipeline& p) { return to_python(results_to_json(p.pipeline().results())["results"]); },
          "The evaluation's entries as results.json holds them (a list of dicts); filled by evaluate()")
      .def(
          "results_table", [](Pipeline& p) { return comparison_table(p.pipeline().results()); },
          "The evaluation as the text table the command line prints");
}

}  // namespace

void bind_ensemble(py::module_& m) {
  bind_configs(m);
  bind_experts(m);
  bind_pipeline(m);
}

}  // namespace neuroshard::python
