// Durable model files: trained experts and recorded spike counts come back bit for bit; the layout
// is the documented one (checked with an independent CRC-32); and every way a file can be wrong
// (truncated, a changed byte, another format version or kind, another configuration,
// inconsistent metadata) is refused with a ModelFileError that names the file.
#include "neuroshard/ensemble/model_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "../support/crc32.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"

namespace neuroshard::ensemble {
namespace {

namespace fs = std::filesystem;

using neuroshard::testing::reference_crc32;

template <class T>
void append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// A file in the documented layout, made without the library's writer.
std::string container(std::uint32_t kind, std::uint32_t version, const std::string& metadata,
                      const std::string& payload) {
  std::string out = "NSHARD01";
  append(out, kind);
  append(out, version);
  append<std::uint64_t>(out, metadata.size());
  out += metadata;
  append<std::uint64_t>(out, payload.size());
  out += payload;
  append(out, reference_crc32(out));
  return out;
}

ExpertModel sample_expert() {
  ExpertModel model;
  model.block = 3;
  model.first_place = 75;
  model.places = 4;
  model.seed = 0xDEADBEEFCAFEull;
  model.config_hash = 0x0123456789ABCDEFull;
  std::mt19937 random(5);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  model.weights.resize(6, 5);
  model.delays_ms.resize(6, 5);
  for (Eigen::Index i = 0; i < model.weights.size(); ++i) {
    model.weights.data()[i] = uniform(random);
    model.delays_ms.data()[i] = 10.0f * std::abs(uniform(random));
  }
  // Values whose bits a text format could lose.
  model.weights(0, 0) = std::numeric_limits<float>::denorm_min();
  model.weights(1, 0) = -0.0f;
  model.weights(2, 0) = std::nextafter(1.0f, 2.0f);
  model.theta_mv = {0.5f, 21.25f, 1e-7f, 3.0f, 0.0f};
  model.assignment = {0, 3, kUnassigned, 1, 1};
  return model;
}

RecordedCounts sample_counts() {
  RecordedCounts counts;
  counts.block = 7;
  counts.pass = "query";
  counts.inputs_hash = 0xFEDCBA9876543210ull;
  counts.counts.resize(3, 4);
  for (Eigen::Index i = 0; i < counts.counts.size(); ++i) counts.counts.data()[i] = static_cast<std::uint16_t>(i * 4099);
  counts.counts(2, 3) = 65535;
  return counts;
}

bool same_bits(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(float)) == 0;
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

class ModelFile : public ::testing::Test {
 protected:
  std::string read(const fs::path& file) const {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write(const fs::path& file, const std::string& bytes) const {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  }

  // The message of the ModelFileError thrown when loading `file` as an expert.
  std::string expert_error(const fs::path& file, std::uint64_t hash = 0) const {
    try {
      load_expert(file, hash);
    } catch (const ModelFileError& e) {
      return e.what();
    }
    ADD_FAILURE() << file << " loaded";
    return {};
  }
  std::string counts_error(const fs::path& file, std::uint64_t hash = 0) const {
    try {
      load_counts(file, hash);
    } catch (const ModelFileError& e) {
      return e.what();
    }
    ADD_FAILURE() << file << " loaded";
    return {};
  }

  test_support::ScratchFolder scratch_{"model-file"};
  const fs::path folder_ = scratch_.path();
};

TEST_F(ModelFile, ExpertRoundTripIsBitForBit) {
  const ExpertModel saved = sample_expert();
  const fs::path file = folder_ / "expert.nsx";
  save_expert(file, saved);
  const ExpertModel loaded = load_expert(file, saved.config_hash);
  EXPECT_EQ(loaded.block, saved.block);
  EXPECT_EQ(loaded.first_place, saved.first_place);
  EXPECT_EQ(loaded.places, saved.places);
  EXPECT_EQ(loaded.seed, saved.seed);
  EXPECT_EQ(loaded.config_hash, saved.config_hash);
  EXPECT_TRUE(same_bits(loaded.weights, saved.weights));
  EXPECT_TRUE(same_bits(loaded.delays_ms, saved.delays_ms));
  EXPECT_EQ(0, std::memcmp(loaded.theta_mv.data(), saved.theta_mv.data(), saved.theta_mv.size() * sizeof(float)));
  EXPECT_EQ(loaded.assignment, saved.assignment);
  EXPECT_TRUE(std::signbit(loaded.weights(1, 0)));
  // Saving what was loaded gives the same bytes: nothing is lost or reordered.
  save_expert(folder_ / "again.nsx", loaded);
  EXPECT_EQ(read(file), read(folder_ / "again.nsx"));
  EXPECT_FALSE(fs::exists(temporary_path_for(file)));
}

TEST_F(ModelFile, CountsRoundTripIsBitForBit) {
  const RecordedCounts saved = sample_counts();
  const fs::path file = folder_ / "counts.nsc";
  save_counts(file, saved);
  const RecordedCounts loaded = load_counts(file, saved.inputs_hash);
  EXPECT_EQ(loaded.block, saved.block);
  EXPECT_EQ(loaded.pass, saved.pass);
  EXPECT_EQ(loaded.inputs_hash, saved.inputs_hash);
  EXPECT_EQ(loaded.counts, saved.counts);
  EXPECT_EQ(loaded.counts(2, 3), 65535);
  EXPECT_EQ(loaded.counts(0, 1), 4099);  // row-major: element 1 is row 0, column 1
  EXPECT_FALSE(fs::exists(temporary_path_for(file)));
}

TEST_F(ModelFile, LayoutIsTheDocumentedOne) {
  const ExpertModel model = sample_expert();
  const fs::path file = folder_ / "expert.nsx";
  save_expert(file, model);
  const std::string bytes = read(file);
  ASSERT_GT(bytes.size(), 36u);
  EXPECT_EQ(bytes.substr(0, 8), "NSHARD01");
  std::uint32_t kind = 0, version = 0, crc = 0;
  std::uint64_t meta_size = 0, payload_size = 0;
  std::memcpy(&kind, bytes.data() + 8, 4);
  std::memcpy(&version, bytes.data() + 12, 4);
  std::memcpy(&meta_size, bytes.data() + 16, 8);
  EXPECT_EQ(kind, 1u);
  EXPECT_EQ(version, kModelFormatVersion);
  const auto metadata = nlohmann::json::parse(bytes.substr(24, meta_size));
  EXPECT_EQ(metadata.at("block"), 3);
  EXPECT_EQ(metadata.at("inputs"), 6);
  EXPECT_EQ(metadata.at("excitatory"), 5);
  EXPECT_EQ(metadata.at("config_hash"), "0123456789abcdef");
  std::memcpy(&payload_size, bytes.data() + 24 + meta_size, 8);
  EXPECT_EQ(payload_size, 2 * 6 * 5 * 4 + 5 * 4 + 5 * 4);
  EXPECT_EQ(bytes.size(), 24 + meta_size + 8 + payload_size + 4);
  std::memcpy(&crc, bytes.data() + bytes.size() - 4, 4);
  EXPECT_EQ(crc, reference_crc32(std::string_view(bytes).substr(0, bytes.size() - 4)));
  // The weights come first in the payload, column after column.
  float first_weight = 0;
  std::memcpy(&first_weight, bytes.data() + 24 + meta_size + 8 + 4, 4);
  EXPECT_EQ(first_weight, model.weights(1, 0));
}

TEST_F(ModelFile, TruncatedAnywhereIsRefusedWithTheFileName) {
  const fs::path file = folder_ / "expert.nsx";
  save_expert(file, sample_expert());
  const std::string bytes = read(file);
  std::uint64_t meta_size = 0;
  std::memcpy(&meta_size, bytes.data() + 16, 8);
  // Inside the magic, the header, the metadata length, the metadata, the payload length, the
  // payload, the checksum; and the empty file.
  const struct {
    std::size_t length;
    const char* ends_inside;
  } cuts[] = {{0, "header"},
              {5, "header"},
              {14, "header"},
              {20, "metadata length"},
              {24 + meta_size / 2, "metadata"},
              {24 + meta_size + 3, "payload length"},
              {24 + meta_size + 8 + 50, "payload"},
              {bytes.size() - 4, "checksum"},
              {bytes.size() - 1, "checksum"}};
  for (const auto& cut : cuts) {
    SCOPED_TRACE(cut.length);
    write(file, bytes.substr(0, cut.length));
    const std::string message = expert_error(file);
    EXPECT_CONTAINS(message, file.string());
    EXPECT_CONTAINS(message, "is truncated");
    EXPECT_CONTAINS(message, std::string("ends inside its ") + cut.ends_inside);
  }
}

TEST_F(ModelFile, EveryChangedByteIsDetected) {
  const fs::path file = folder_ / "counts.nsc";
  save_counts(file, sample_counts());
  const std::string bytes = read(file);
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    SCOPED_TRACE(at);
    std::string changed = bytes;
    changed[at] = static_cast<char>(changed[at] ^ 0x10);
    write(file, changed);
    EXPECT_CONTAINS(counts_error(file), file.string());
  }
  // A changed payload byte is told as corruption.
  std::string changed = bytes;
  changed[bytes.size() - 6] = static_cast<char>(changed[bytes.size() - 6] ^ 0x01);
  write(file, changed);
  EXPECT_CONTAINS(counts_error(file), "is corrupted: its checksum does not match");
}

TEST_F(ModelFile, BytesAfterTheChecksumAreRefused) {
  const fs::path file = folder_ / "expert.nsx";
  save_expert(file, sample_expert());
  write(file, read(file) + "xyz");
  EXPECT_CONTAINS(expert_error(file), "has 3 unexpected bytes after its checksum");
}

TEST_F(ModelFile, AnotherFormatVersionIsNamed) {
  const fs::path file = folder_ / "expert.nsx";
  save_expert(file, sample_expert());
  std::string bytes = read(file);
  // A well-formed file of version 2: the checksum is right, only the version differs.
  const std::uint32_t version = kModelFormatVersion + 1;
  std::memcpy(bytes.data() + 12, &version, 4);
  const std::uint32_t crc = reference_crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  write(file, bytes);
  const std::string message = expert_error(file);
  EXPECT_CONTAINS(message, file.string());
  EXPECT_CONTAINS(message, "has format version 2; this build reads version 1");
}

TEST_F(ModelFile, AnotherKindIsNamed) {
  save_counts(folder_ / "counts.nsc", sample_counts());
  save_expert(folder_ / "expert.nsx", sample_expert());
  EXPECT_CONTAINS(expert_error(folder_ / "counts.nsc"), "holds spike counts, expected trained expert");
  EXPECT_CONTAINS(counts_error(folder_ / "expert.nsx"), "holds trained expert, expected spike counts");
  write(folder_ / "odd.nsx", container(9, kModelFormatVersion, "{}", ""));
  EXPECT_CONTAINS(expert_error(folder_ / "odd.nsx"), "holds an unknown kind, expected trained expert");
  write(folder_ / "text.nsx", "protocol = \"corridor\"\n");
  EXPECT_CONTAINS(expert_error(folder_ / "text.nsx"), "is not a neuroshard model file (no NSHARD01 header)");
}

TEST_F(ModelFile, AnotherConfigurationIsRefused) {
  const ExpertModel model = sample_expert();
  save_expert(folder_ / "expert.nsx", model);
  const std::string message = expert_error(folder_ / "expert.nsx", 0x1111);
  EXPECT_CONTAINS(message, (folder_ / "expert.nsx").string());
  EXPECT_CONTAINS(message, "trained with configuration hash 0123456789abcdef, the configuration gives 0000000000001111");
  EXPECT_CONTAINS(message, "does not match this configuration");
  EXPECT_NO_THROW(load_expert(folder_ / "expert.nsx", 0));  // 0: no check wanted

  save_counts(folder_ / "counts.nsc", sample_counts());
  const std::string counts = counts_error(folder_ / "counts.nsc", 42);
  EXPECT_CONTAINS(counts, (folder_ / "counts.nsc").string());
  EXPECT_CONTAINS(counts, "was recorded from other images or another expert, or under other test-time settings");
}

TEST_F(ModelFile, MissingFileIsNamed) {
  EXPECT_CONTAINS(expert_error(folder_ / "absent.nsx"), "cannot open trained expert file " + (folder_ / "absent.nsx").string());
  EXPECT_CONTAINS(counts_error(folder_ / "absent.nsc"), "cannot open spike counts file");
}

TEST_F(ModelFile, InconsistentMetadataIsRefused) {
  const fs::path file = folder_ / "crafted.nsx";
  const std::string meta =
      R"({"block":0,"first_place":0,"places":2,"seed":1,"config_hash":"00000000000000ff","inputs":2,"excitatory":1})";
  const std::string payload(2 * 2 * 4 + 4 + 4, '\0');  // all zero: weights, delays, theta 0, assignment place 0
  write(file, container(1, kModelFormatVersion, meta, payload));
  EXPECT_EQ(load_expert(file, 0xff).assignment, std::vector<std::int32_t>{0});

  write(file, container(1, kModelFormatVersion, meta, payload.substr(4)));
  EXPECT_CONTAINS(expert_error(file), "payload holds 20 bytes, 2 inputs x 1 neurons need 24");

  std::string out_of_range = payload;
  const std::int32_t place = 2;  // the expert covers places 0 and 1
  std::memcpy(out_of_range.data() + 20, &place, 4);
  write(file, container(1, kModelFormatVersion, meta, out_of_range));
  EXPECT_CONTAINS(expert_error(file), "a neuron is assigned to place 2, the expert covers 2 places");

  write(file, container(1, kModelFormatVersion, R"({"block":0})", payload));
  EXPECT_CONTAINS(expert_error(file), "metadata field 'first_place' is missing or of the wrong type");

  std::string bad_hash = meta;
  bad_hash.replace(bad_hash.find("00000000000000ff"), 16, "not-hexadecimal!");
  write(file, container(1, kModelFormatVersion, bad_hash, payload));
  EXPECT_CONTAINS(expert_error(file), "'not-hexadecimal!' is not a hexadecimal hash");

  write(file, container(1, kModelFormatVersion, "{not json", payload));
  EXPECT_CONTAINS(expert_error(file), "unreadable metadata");

  // Sizes whose product overflows, or negative ones, are refused before anything is allocated.
  std::string huge = meta;
  huge.replace(huge.find(R"("inputs":2)"), 10, R"("inputs":4611686018427387905)");
  write(file, container(1, kModelFormatVersion, huge, payload));
  EXPECT_CONTAINS(expert_error(file), "need more than it holds");
  std::string negative = meta;
  negative.replace(negative.find(R"("excitatory":1)"), 14, R"("excitatory":-1)");
  write(file, container(1, kModelFormatVersion, negative, payload));
  EXPECT_CONTAINS(expert_error(file), "metadata field 'excitatory' is missing or of the wrong type");

  const fs::path counts = folder_ / "crafted.nsc";
  write(counts, container(2, kModelFormatVersion,
                          R"({"block":0,"pass":"record","inputs_hash":"0000000000000001","images":2,"neurons":3})",
                          std::string(10, '\0')));
  EXPECT_CONTAINS(counts_error(counts), "payload holds 10 bytes, 2 x 3 counts need 12");
  write(counts, container(2, kModelFormatVersion,
                          R"({"block":0,"pass":"record","inputs_hash":"0000000000000001","images":-1,"neurons":-2})",
                          std::string(4, '\0')));
  EXPECT_CONTAINS(counts_error(counts), "metadata field 'images' is missing or of the wrong type");
  write(counts, container(2, kModelFormatVersion,
                          R"({"block":0,"pass":"record","inputs_hash":"0000000000000001","images":4294967296,"neurons":4294967296})",
                          std::string(4, '\0')));
  EXPECT_CONTAINS(counts_error(counts), "counts need more than it holds");
}

TEST_F(ModelFile, SavingRefusesAnInconsistentExpert) {
  ExpertModel model = sample_expert();
  model.theta_mv.pop_back();
  EXPECT_THROW(save_expert(folder_ / "expert.nsx", model), ParameterError);
  EXPECT_FALSE(fs::exists(folder_ / "expert.nsx"));
}

TEST_F(ModelFile, AnInterruptedWriteLeavesTheOldFileAndNothingThatLoads) {
  const fs::path file = folder_ / "expert.nsx";
  ExpertModel model = sample_expert();
  save_expert(file, model);
  const std::string before = read(file);
  // A crash while writing leaves at most a partial temporary file beside the target: the target
  // keeps its old content and the partial file does not load.
  write(temporary_path_for(file), before.substr(0, before.size() / 2));
  EXPECT_EQ(read(file), before);
  EXPECT_CONTAINS(expert_error(temporary_path_for(file)), "is truncated");
  // The next save replaces the stale temporary file and leaves none behind.
  model.block = 4;
  save_expert(file, model);
  EXPECT_EQ(load_expert(file, 0).block, 4u);
  EXPECT_FALSE(fs::exists(temporary_path_for(file)));
}

TEST_F(ModelFile, SavingIntoAMissingFolderFailsAndNamesThePath) {
  const fs::path file = folder_ / "absent" / "expert.nsx";
  try {
    save_expert(file, sample_expert());
    ADD_FAILURE() << "saved into a missing folder";
  } catch (const Error& e) {
    EXPECT_CONTAINS(e.what(), (folder_ / "absent").string());
  }
}

}  // namespace
}  // namespace neuroshard::ensemble
