#pragma once
// A place-recognition protocol as the user writes it (TOML or JSON): data, place blocks, ground
// truth, the expert configuration, regularisation and evaluation. Every field is validated on
// load and every error names the file and the field.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/expert_config.hpp"
#include "neuroshard/ensemble/fusion.hpp"

namespace neuroshard::ensemble {

class ConfigError : public DataError {
 public:
  using DataError::DataError;
};

// A traverse is a folder of images matching a pattern, or a list file.
struct TraverseSpec {
  std::filesystem::path folder;  // resolved against the data root
  std::string pattern = "*";
  std::filesystem::path list;    // alternative to folder
};

struct PlaceRange {
  std::size_t first = 0, last = 0;  // [first, last) into the protocol's place list
  std::size_t size() const { return last - first; }
};

struct ProtocolConfig {
  std::filesystem::path file;  // where it was read from ("" for built-in ones)
  std::string protocol;
  std::uint64_t seed = 0;
  unsigned threads = 0;  // 0: all hardware threads

  std::filesystem::path data_root;
  std::vector<TraverseSpec> references;  // one or more reference traverses
  TraverseSpec query;
  std::optional<std::filesystem::path> frame_filter;

  PlaceRange calibration, test;
  std::size_t block_size = 25;

  std::size_t tolerance = 0;                  // ground truth: |query - place| <= tolerance
  std::optional<std::size_t> also_tolerance;  // a second tolerance to report (e.g. 0)
  // Instead of a tolerance: a 0/1 CSV matrix, one row per query place and one column per
  // reference place, or a .npy file (GroundTruth::from_npy: VPR-Bench's lists of correct places,
  // or a bool places x queries matrix), over every place of the data (resolved against the data root).
  std::optional<std::filesystem::path> truth_file;

  ExpertConfig expert;
  std::vector<std::uint32_t> theta_h_grid{0, 5, 10, 20, 40, 60, 80, 100, 120, 140, 160, 180, 200};
  FusionRule fusion = FusionRule::MeanCount;
  // How the theta_h chosen on the calibration block is applied to the test block. A neuron's h_e
  // counts the places of its record pass, and the two blocks record different numbers of places.
  enum class ThetaHTransfer {
    Unchanged,          // the reference: the same number of places
    PerRecordedPlace,   // the same fraction of the recorded places: theta_h x test places / calibration places
  } theta_h_transfer = ThetaHTransfer::Unchanged;
  // The theta_h the test block uses for one chosen on the calibration block.
  std::uint32_t test_theta_h(std::uint32_t calibrated) const;
  // With theta_at_test = "uniform": the thetas (mV) the calibrate stage chooses the uniform one
  // from, together with theta_h (best calibration P@100R over both grids); empty: theta_test_mv as
  // configured.
  std::vector<int> theta_test_grid_mv;
  std::vector<int> sequence_lengths{2, 4, 6, 10};
  bool sad = true;         // the SAD baseline on identical input
  bool single_snn = false;  // the single non-modular SNN baseline (one neuron per place)
  bool templates = true;    // the experts' weights read as templates, without spikes (template_readout.hpp)
  bool recommended = false;  // the project's recommended method (configs/recommended/): marks its ensemble entries
};

// Loads a .toml or .json file. data_root_override replaces [data].root when given.
ProtocolConfig load_protocol_config(const std::filesystem::path& file,
                                    const std::optional<std::filesystem::path>& data_root_override = {});

// Parses configuration text (format "toml" or "json"); `origin` names it in errors and relative
// data roots are resolved against `base_folder`.
ProtocolConfig parse_protocol_config(const std::string& text, const std::string& format, const std::string& origin,
                                     const std::filesystem::path& base_folder,
                                     const std::optional<std::filesystem::path>& data_root_override = {});

}  // namespace neuroshard::ensemble
