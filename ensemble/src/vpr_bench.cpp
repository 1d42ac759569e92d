#include "neuroshard/ensemble/vpr_bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string>

#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/ground_truth.hpp"

namespace neuroshard::ensemble {

namespace fs = std::filesystem;

namespace {

bool is_image_name(const fs::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"})
    if (extension == known) return true;
  return false;
}

// The images of one folder in integer order; other files (a ReadMe) are left out.
std::vector<fs::path> integer_named_images(const fs::path& folder) {
  if (!fs::is_directory(folder))
    fail_data("{} is missing: a VPR-Bench folder holds ref/, query/ and {}", folder.string(), kVprBenchTruthFile);
  std::map<unsigned long long, fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || !is_image_name(entry.path())) continue;
    const std::string stem = entry.path().stem().string();
    if (stem.empty() || stem.size() > 18 || !std::all_of(stem.begin(), stem.end(), [](unsigned char c) { return std::isdigit(c); }))
      fail_data("{}: image {} is not named by an integer (VPR-Bench orders a folder's images by the integers of their "
                "names)",
                folder.string(), entry.path().filename().string());
    const auto [at, added] = images.emplace(std::stoull(stem), entry.path());
    if (!added) {
      const auto names = std::minmax(at->second.filename().string(), entry.path().filename().string());
      fail_data("{}: images {} and {} are named by the same integer", folder.string(), names.first, names.second);
    }
  }
  if (images.empty()) fail_data("{} holds no image named by an integer", folder.string());
  std::vector<fs::path> files;
  for (auto& [number, file] : images) files.push_back(std::move(file));
  return files;
}

std::string list_text(const std::vector<fs::path>& files) {
  std::string text = "# written by neuroshard from a VPR-Bench folder: its images in integer order\n";
  for (const fs::path& file : files) text += fs::absolute(file).string() + "\n";
  return text;
}

}  // namespace

VprBenchFolder open_vpr_bench(const fs::path& folder) {
  if (!fs::is_directory(folder)) fail_data("VPR-Bench folder {} does not exist", folder.string());
  VprBenchFolder data{folder, integer_named_images(folder / "ref"), integer_named_images(folder / "query"),
                      folder / kVprBenchTruthFile};
  if (data.references.size() != data.queries.size())
    fail_data("{}: ref/ holds {} images and query/ {}; the protocol needs the reference and the query image of every "
              "place (the same names in both)",
              folder.string(), data.references.size(), data.queries.size());
  for (std::size_t i = 0; i < data.references.size(); ++i)
    if (data.references[i].filename() != data.queries[i].filename())
      fail_data("{}: image {} is {} in ref/ but {} in query/; the protocol needs the same names in both", folder.string(),
                i, data.references[i].filename().string(), data.queries[i].filename().string());
  if (!fs::exists(data.ground_truth))
    fail_data("{} is missing: a VPR-Bench folder holds ref/, query/ and {}", data.ground_truth.string(),
              kVprBenchTruthFile);
  vpr_bench_calibration_places(data.references.size());
  GroundTruth::from_npy(data.ground_truth, data.queries.size(), data.references.size());
  return data;
}

std::size_t vpr_bench_calibration_places(std::size_t places) {
  const auto blocks = static_cast<std::size_t>(std::llround(0.2 * static_cast<double>(places) / 25.0));
  const std::size_t calibration = 25 * std::max<std::size_t>(1, blocks);
  if (places <= calibration)
    fail_data("a VPR-Bench protocol calibrates on its first {} places and tests on the rest; the folder holds {} places",
              calibration, places);
  return calibration;
}

std::string vpr_bench_protocol_name(const VprBenchFolder& data) {
  const fs::path folder = fs::absolute(data.folder).lexically_normal();
  std::string name = folder.has_filename() ? folder.filename().string() : folder.parent_path().filename().string();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') ch = '-';
  return "vpr-bench-" + name;
}

ProtocolConfig vpr_bench_protocol(const VprBenchFolder& data, ProtocolConfig method, const fs::path& lists_folder) {
  ProtocolConfig c = std::move(method);
  c.protocol = vpr_bench_protocol_name(data);
  c.file = data.folder;
  c.data_root = data.folder;
  // With one extension, the folders themselves (every image of it has an integer name, so the
  // place order is the integer order); otherwise lists of the images, written to lists_folder.
  std::string extension = data.references.front().extension().string();
  for (const auto* files : {&data.references, &data.queries})
    for (const fs::path& file : *files)
      if (file.extension().string() != extension) extension.clear();
  if (!extension.empty()) {
    c.references = {TraverseSpec{"ref", "*" + extension, {}}};
    c.query = TraverseSpec{"query", "*" + extension, {}};
  } else {
    fs::create_directories(lists_folder);
    write_file_atomically(lists_folder / "reference.txt", list_text(data.references));
    write_file_atomically(lists_folder / "query.txt", list_text(data.queries));
    c.references = {TraverseSpec{{}, "*", fs::absolute(lists_folder / "reference.txt")}};
    c.query = TraverseSpec{{}, "*", fs::absolute(lists_folder / "query.txt")};
  }
  c.frame_filter.reset();
  const std::size_t places = data.references.size();
  const std::size_t calibration = vpr_bench_calibration_places(places);
  c.calibration = {0, calibration};
  c.test = {calibration, places};
  c.tolerance = 0;
  c.also_tolerance.reset();
  c.truth_file = fs::absolute(data.ground_truth);
  return c;
}

}  // namespace neuroshard::ensemble
