#pragma once
// A data set in VPR-Bench's layout, and a protocol on it:
//   DIR/ref/, DIR/query/     images named by integers (0.jpg, 0000001.png, ...); image i of a
//                            folder is the i-th in integer order, as VPR-Bench indexes them
//   DIR/ground_truth_new.npy one row per query listing its correct references (the forms
//                            GroundTruth::from_npy reads)
// The protocol's places are the image indices: the reference and the query image of place i, so
// both folders must hold the same names. The first 20 % of the places, rounded to a multiple of
// 25 (at least 25), are the calibration block; the rest are the test block.
#include <filesystem>
#include <string>
#include <vector>

#include "neuroshard/ensemble/protocol_config.hpp"

namespace neuroshard::ensemble {

inline constexpr const char* kVprBenchTruthFile = "ground_truth_new.npy";

struct VprBenchFolder {
  std::filesystem::path folder;
  std::vector<std::filesystem::path> references, queries;  // in integer order
  std::filesystem::path ground_truth;
};

// Lists the folder's images and reads its ground truth once, so that a bad one fails here.
// Throws DataError naming the folder or the file when ref/ or query/ is missing or holds no
// image, an image's name is not an integer or two names are the same integer, the two folders do
// not hold the same names, the ground truth is missing or cannot be read, or it does not have one
// row per query.
VprBenchFolder open_vpr_bench(const std::filesystem::path& folder);

// The calibration block's size for `places` places: 20 % rounded to a multiple of 25, at least
// 25. Throws DataError when that leaves no test place.
std::size_t vpr_bench_calibration_places(std::size_t places);

// "vpr-bench-<folder name>", the name of its protocol.
std::string vpr_bench_protocol_name(const VprBenchFolder& data);

// The protocol vpr_bench_protocol_name() on the folder with the method of `method` (every section
// but protocol, [data], [places] and [ground_truth]). The folders are read as they are when all
// their images have one extension; otherwise the lists of images it reads are written to
// lists_folder (reference.txt, query.txt).
ProtocolConfig vpr_bench_protocol(const VprBenchFolder& data, ProtocolConfig method,
                                  const std::filesystem::path& lists_folder);

}  // namespace neuroshard::ensemble
