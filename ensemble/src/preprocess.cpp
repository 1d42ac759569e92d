#include "neuroshard/ensemble/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"

// This file is compiled without fused multiply-add (see ensemble/CMakeLists.txt): the sum of
// squared deviations must round like numpy's separate multiply and add, or a pixel whose value
// lies on an 8-bit boundary could truncate the other way.

namespace neuroshard::ensemble {

void validate(const PreprocessConfig& config) {
  if (config.side <= 0) fail_parameter("pre-processing side must be > 0 pixels, got {}", config.side);
  if (config.patch <= 0 || config.patch % 2 == 0) {
    fail_parameter("patch-normalisation patch must be odd and > 0, got {}", config.patch);
  }
}

std::vector<double> patch_normalise(std::span<const std::uint8_t> grey, int rows, int cols, int patch) {
  if (rows <= 0 || cols <= 0) fail_parameter("patch normalisation needs a non-empty image, got {}x{}", rows, cols);
  if (grey.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    fail_parameter("patch normalisation of a {}x{} image needs {} pixels, got {}", rows, cols, rows * cols,
                   grey.size());
  }
  validate(PreprocessConfig{.side = 1, .patch = patch});
  const int half = patch / 2;
  std::vector<double> out(grey.size());
  for (int r = 0; r < rows; ++r) {
    const int top = std::max(0, r - half), bottom = std::min(rows - 1, r + half);
    for (int c = 0; c < cols; ++c) {
      const int left = std::max(0, c - half), right = std::min(cols - 1, c + half);
      // Both sums run over the window in row-major order, the order numpy reduces it in.
      double sum = 0.0;
      for (int y = top; y <= bottom; ++y) {
        for (int x = left; x <= right; ++x) sum += grey[y * cols + x];
      }
      const double count = static_cast<double>((bottom - top + 1) * (right - left + 1));
      const double mean = sum / count;
      double squares = 0.0;
      for (int y = top; y <= bottom; ++y) {
        for (int x = left; x <= right; ++x) {
          const double deviation = grey[y * cols + x] - mean;
          squares += deviation * deviation;
        }
      }
      const double std_dev = std::sqrt(squares / count);
      // Integer pixels make a constant window's mean exact, so its std is exactly 0 (numpy: 0/0).
      const double value = std_dev == 0.0 ? 0.0 : (grey[r * cols + c] - mean) / std_dev;
      out[r * cols + c] = std::clamp(value, -1.0, 1.0);
    }
  }
  return out;
}

std::uint8_t to_8bit(double normalised) {
  const double value = normalised >= -1.0 ? std::min(normalised, 1.0) : -1.0;  // NaN reads as -1
  return static_cast<std::uint8_t>(255.0 * (1.0 + value) / 2.0);
}

std::vector<std::uint8_t> patch_normalise_8bit(std::span<const std::uint8_t> grey, int rows, int cols,
                                               int patch) {
  const std::vector<double> normalised = patch_normalise(grey, rows, cols, patch);
  std::vector<std::uint8_t> out(normalised.size());
  std::transform(normalised.begin(), normalised.end(), out.begin(), to_8bit);
  return out;
}

namespace {

// A JPEG cut short still decodes (the decoder only warns and fills the rest with grey), so its
// end is checked: the entropy-coded data after the last start-of-scan marker (FF DA) cannot hold
// an FF D9 other than the end-of-image marker, which a complete file has.
bool is_truncated_jpeg(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 3 || bytes[0] != 0xFF || bytes[1] != 0xD8 || bytes[2] != 0xFF) return false;  // not a JPEG
  std::size_t last_scan = std::string::npos;
  for (std::size_t i = 0; i + 1 < bytes.size(); ++i)
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xDA) last_scan = i;
  if (last_scan == std::string::npos) return true;
  for (std::size_t i = last_scan + 2; i + 1 < bytes.size(); ++i)
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xD9) return false;
  return true;
}

// A PNG ends with its IEND chunk (type "IEND" and that chunk's fixed CRC AE 42 60 82). Checking
// for it first also keeps the decoder from printing its own complaint about a short file.
bool is_truncated_png(const std::vector<std::uint8_t>& bytes) {
  constexpr std::uint8_t kSignature[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  constexpr std::uint8_t kEnd[] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  if (bytes.size() < sizeof kSignature || !std::equal(std::begin(kSignature), std::end(kSignature), bytes.begin()))
    return false;  // not a PNG
  return std::search(bytes.begin(), bytes.end(), std::begin(kEnd), std::end(kEnd)) == bytes.end();
}

cv::Mat read_colour_image(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) fail_data("image file {} does not exist", file.string());
  if (std::filesystem::is_directory(file, error)) fail_data("{} is a folder, expected an image file", file.string());
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_data("image file {} cannot be opened for reading", file.string());
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail_data("image file {} cannot be read", file.string());
  if (bytes.empty()) fail_data("image file {} is empty", file.string());
  if (is_truncated_jpeg(bytes)) fail_data("JPEG image {} is truncated or corrupt: it has no end-of-image marker", file.string());
  if (is_truncated_png(bytes)) fail_data("PNG image {} is truncated or corrupt: it has no IEND chunk", file.string());
  cv::Mat colour = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (colour.empty()) fail_data("{} is not an image OpenCV can decode", file.string());
  return colour;
}

}  // namespace

PreprocessedImage preprocess_image_file(const std::filesystem::path& file, const PreprocessConfig& config) {
  validate(config);
  if (config.side != kPlaceSide) {
    fail_parameter("place images are {}x{} pixels, got pre-processing side {}", kPlaceSide, kPlaceSide,
                   config.side);
  }
  const cv::Mat colour = read_colour_image(file);
  cv::Mat small, grey;
  cv::resize(colour, small, cv::Size(config.side, config.side), 0.0, 0.0, cv::INTER_LINEAR);
  cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
  const std::span<const std::uint8_t> pixels(grey.ptr<std::uint8_t>(), grey.total());

  PreprocessedImage result;
  result.source = SourceSize{colour.cols, colour.rows};
  const std::vector<std::uint8_t> normalised = patch_normalise_8bit(pixels, grey.rows, grey.cols, config.patch);
  std::copy(normalised.begin(), normalised.end(), result.pixels.begin());
  return result;
}

std::vector<float> rates_hz(const PlaceImage& image, double intensity) {
  require_positive("input intensity", intensity);
  std::vector<float> rates(image.size());
  std::transform(image.begin(), image.end(), rates.begin(),
                 [intensity](std::uint8_t pixel) { return static_cast<float>(pixel / intensity); });
  return rates;
}

}  // namespace neuroshard::ensemble
