#include "neuroshard/ensemble/model_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <type_traits>

#include "crc32.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"

namespace neuroshard::ensemble {

namespace {

static_assert(std::endian::native == std::endian::little, "model files are written little-endian");

constexpr char kMagic[8] = {'N', 'S', 'H', 'A', 'R', 'D', '0', '1'};
enum class Kind : std::uint32_t { Expert = 1, Counts = 2 };

const char* kind_name(Kind kind) { return kind == Kind::Expert ? "trained expert" : "spike counts"; }

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
void put_bytes(std::string& out, const void* data, std::size_t size) {
  out.append(static_cast<const char*>(data), size);
}

void write_container(const std::filesystem::path& file, Kind kind, const nlohmann::json& metadata,
                     const std::string& payload) {
  std::string out(kMagic, sizeof kMagic);
  put(out, static_cast<std::uint32_t>(kind));
  put(out, kModelFormatVersion);
  const std::string meta = metadata.dump();
  put(out, static_cast<std::uint64_t>(meta.size()));
  out += meta;
  put(out, static_cast<std::uint64_t>(payload.size()));
  out += payload;
  put(out, crc32(out));
  write_file_atomically(file, out);
}

// Reads a container and checks everything that does not depend on the kind's content.
struct Container {
  nlohmann::json metadata;
  std::string payload;
};

Container read_container(const std::filesystem::path& file, Kind kind) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ModelFileError(fmt::format("cannot open {} file {}", kind_name(kind), file.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0;
  auto need = [&](std::size_t n, const char* what) {
    if (bytes.size() - at < n)
      throw ModelFileError(fmt::format("{} file {} is truncated: {} bytes, it ends inside its {}", kind_name(kind),
                                       file.string(), bytes.size(), what));
  };
  auto get = [&]<class T>(T& value, const char* what) {
    need(sizeof(T), what);
    std::memcpy(&value, bytes.data() + at, sizeof(T));
    at += sizeof(T);
  };
  need(sizeof kMagic, "header");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw ModelFileError(fmt::format("{} is not a neuroshard model file (no NSHARD01 header)", file.string()));
  at = sizeof kMagic;
  std::uint32_t file_kind = 0, version = 0;
  get(file_kind, "header");
  get(version, "header");
  if (version != kModelFormatVersion)
    throw ModelFileError(fmt::format("{} has format version {}; this build reads version {}", file.string(), version,
                                     kModelFormatVersion));
  if (file_kind != static_cast<std::uint32_t>(kind))
    throw ModelFileError(fmt::format("{} holds {}, expected {}", file.string(),
                                     file_kind == 1 || file_kind == 2 ? kind_name(Kind(file_kind)) : "an unknown kind",
                                     kind_name(kind)));
  std::uint64_t meta_size = 0, payload_size = 0;
  get(meta_size, "metadata length");
  need(meta_size, "metadata");
  const std::string meta = bytes.substr(at, meta_size);
  at += meta_size;
  get(payload_size, "payload length");
  need(payload_size, "payload");
  Container c;
  c.payload = bytes.substr(at, payload_size);
  at += payload_size;
  std::uint32_t stored_crc = 0;
  get(stored_crc, "checksum");
  if (at != bytes.size())
    throw ModelFileError(fmt::format("{} file {} has {} unexpected bytes after its checksum", kind_name(kind),
                                     file.string(), bytes.size() - at));
  if (crc32(bytes.substr(0, at - sizeof stored_crc)) != stored_crc)
    throw ModelFileError(fmt::format("{} file {} is corrupted: its checksum does not match", kind_name(kind),
                                     file.string()));
  try {
    c.metadata = nlohmann::json::parse(meta);
  } catch (const nlohmann::json::exception& e) {
    throw ModelFileError(fmt::format("{} file {}: unreadable metadata ({})", kind_name(kind), file.string(), e.what()));
  }
  return c;
}

template <class T>
T field(const nlohmann::json& metadata, const char* name, const std::filesystem::path& file) {
  // A negative or fractional number must not be converted into a size.
  const bool fits = metadata.is_object() && metadata.contains(name) &&
                    (!std::is_unsigned_v<T> || metadata.at(name).is_number_unsigned());
  try {
    if (fits) return metadata.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
  }
  throw ModelFileError(fmt::format("{}: metadata field '{}' is missing or of the wrong type", file.string(), name));
}

// The bytes of rows x columns elements of `element` bytes, or nothing when that overflows: sizes
// read from a file are checked against its payload before anything is allocated.
std::optional<std::size_t> byte_count(std::size_t rows, std::size_t columns, std::size_t element) {
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max() / 4;  // leaves room to add three of them
  if (rows != 0 && columns > kMax / element / rows) return std::nullopt;
  return rows * columns * element;
}

std::string hex(std::uint64_t value) { return fmt::format("{:016x}", value); }
std::uint64_t from_hex(const std::string& text, const std::filesystem::path& file) {
  try {
    return std::stoull(text, nullptr, 16);
  } catch (const std::exception&) {
    throw ModelFileError(fmt::format("{}: '{}' is not a hexadecimal hash", file.string(), text));
  }
}

}  // namespace

std::string expert_name(std::size_t block) { return fmt::format("expert-{:04d}", block); }

void save_expert(const std::filesystem::path& file, const ExpertModel& model) {
  const auto n_in = static_cast<std::size_t>(model.weights.rows()), n_e = static_cast<std::size_t>(model.weights.cols());
  if (static_cast<std::size_t>(model.delays_ms.size()) != n_in * n_e || model.theta_mv.size() != n_e ||
      model.assignment.size() != n_e)
    fail_parameter("expert {}: weights, delays, theta and assignment sizes disagree", model.block);
  const nlohmann::json metadata = {{"block", model.block},       {"first_place", model.first_place},
                                   {"places", model.places},     {"seed", model.seed},
                                   {"config_hash", hex(model.config_hash)}, {"inputs", n_in},
                                   {"excitatory", n_e}};
  std::string payload;
  put_bytes(payload, model.weights.data(), n_in * n_e * sizeof(float));
  put_bytes(payload, model.delays_ms.data(), n_in * n_e * sizeof(float));
  put_bytes(payload, model.theta_mv.data(), n_e * sizeof(float));
  put_bytes(payload, model.assignment.data(), n_e * sizeof(std::int32_t));
  write_container(file, Kind::Expert, metadata, payload);
}

ExpertModel load_expert(const std::filesystem::path& file, std::uint64_t config_hash) {
  const Container c = read_container(file, Kind::Expert);
  ExpertModel model;
  model.block = field<std::size_t>(c.metadata, "block", file);
  model.first_place = field<std::size_t>(c.metadata, "first_place", file);
  model.places = field<std::size_t>(c.metadata, "places", file);
  model.seed = field<std::uint64_t>(c.metadata, "seed", file);
  model.config_hash = from_hex(field<std::string>(c.metadata, "config_hash", file), file);
  const auto n_in = field<std::size_t>(c.metadata, "inputs", file), n_e = field<std::size_t>(c.metadata, "excitatory", file);
  if (config_hash != 0 && model.config_hash != config_hash)
    throw ModelFileError(fmt::format("{} was trained with configuration hash {}, the configuration gives {}: "
                                     "it does not match this configuration (remove it to retrain)",
                                     file.string(), hex(model.config_hash), hex(config_hash)));
  const auto matrix = byte_count(n_in, n_e, sizeof(float));
  const auto vectors = byte_count(n_e, 1, sizeof(float) + sizeof(std::int32_t));
  const auto expected = matrix && vectors ? std::optional<std::size_t>(2 * *matrix + *vectors) : std::nullopt;
  if (!expected || c.payload.size() != *expected)
    throw ModelFileError(fmt::format("{}: payload holds {} bytes, {} inputs x {} neurons need {}", file.string(),
                                     c.payload.size(), n_in, n_e,
                                     expected ? fmt::format("{}", *expected) : std::string("more than it holds")));
  model.weights.resize(static_cast<Eigen::Index>(n_in), static_cast<Eigen::Index>(n_e));
  model.delays_ms.resize(static_cast<Eigen::Index>(n_in), static_cast<Eigen::Index>(n_e));
  model.theta_mv.resize(n_e);
  model.assignment.resize(n_e);
  const char* at = c.payload.data();
  auto take = [&](void* out, std::size_t size) {
    std::memcpy(out, at, size);
    at += size;
  };
  take(model.weights.data(), n_in * n_e * sizeof(float));
  take(model.delays_ms.data(), n_in * n_e * sizeof(float));
  take(model.theta_mv.data(), n_e * sizeof(float));
  take(model.assignment.data(), n_e * sizeof(std::int32_t));
  for (std::int32_t a : model.assignment)
    if (a != kUnassigned && (a < 0 || static_cast<std::size_t>(a) >= model.places))
      throw ModelFileError(fmt::format("{}: a neuron is assigned to place {}, the expert covers {} places",
                                       file.string(), a, model.places));
  return model;
}

void save_counts(const std::filesystem::path& file, const RecordedCounts& counts) {
  const nlohmann::json metadata = {{"block", counts.block},
                                   {"pass", counts.pass},
                                   {"inputs_hash", hex(counts.inputs_hash)},
                                   {"images", counts.counts.rows()},
                                   {"neurons", counts.counts.cols()}};
  std::string payload;
  put_bytes(payload, counts.counts.data(), static_cast<std::size_t>(counts.counts.size()) * sizeof(std::uint16_t));
  write_container(file, Kind::Counts, metadata, payload);
}

RecordedCounts load_counts(const std::filesystem::path& file, std::uint64_t inputs_hash) {
  const Container c = read_container(file, Kind::Counts);
  RecordedCounts counts;
  counts.block = field<std::size_t>(c.metadata, "block", file);
  counts.pass = field<std::string>(c.metadata, "pass", file);
  counts.inputs_hash = from_hex(field<std::string>(c.metadata, "inputs_hash", file), file);
  if (inputs_hash != 0 && counts.inputs_hash != inputs_hash)
    throw ModelFileError(fmt::format("{} was recorded from other images or another expert, or under other test-time "
                                     "settings (inputs hash {}, expected {}); remove it to record again, or give "
                                     "this variant its own --out",
                                     file.string(), hex(counts.inputs_hash), hex(inputs_hash)));
  const auto rows = field<std::size_t>(c.metadata, "images", file), cols = field<std::size_t>(c.metadata, "neurons", file);
  const auto bytes = byte_count(rows, cols, sizeof(std::uint16_t));
  if (!bytes || c.payload.size() != *bytes)
    throw ModelFileError(fmt::format("{}: payload holds {} bytes, {} x {} counts need {}", file.string(),
                                     c.payload.size(), rows, cols,
                                     bytes ? fmt::format("{}", *bytes) : std::string("more than it holds")));
  counts.counts.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  std::memcpy(counts.counts.data(), c.payload.data(), c.payload.size());
  return counts;
}

}  // namespace neuroshard::ensemble
