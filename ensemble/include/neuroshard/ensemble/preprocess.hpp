#pragma once
// Turning a camera frame into what a place-recognition network sees: a 28x28 grey image,
// patch-normalised and stored in 8 bits, then read as Poisson rates. The arithmetic is the
// reference implementation's (OpenCV for reading, resizing and grey conversion; numpy's float64
// for patch normalisation), so the same file gives the same pixels bit for bit.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace neuroshard::ensemble {

inline constexpr int kPlaceSide = 28;
// One pre-processed place image, row-major kPlaceSide x kPlaceSide.
using PlaceImage = std::array<std::uint8_t, kPlaceSide * kPlaceSide>;

struct PreprocessConfig {
  int side = kPlaceSide;  // output images are side x side pixels
  int patch = 7;          // patch-normalisation window, odd
};
// Throws ParameterError unless side > 0 and patch is odd and > 0.
void validate(const PreprocessConfig& config);

// Width and height of an image as stored in its file, before resizing.
struct SourceSize {
  int width = 0;
  int height = 0;
  friend bool operator==(const SourceSize&, const SourceSize&) = default;
};

// Per pixel, (x - mean) / std over the patch x patch window centred on it; the window is clipped
// at the border (it shrinks, nothing is padded in). std is the population deviation; a constant
// window gives 0; the result is clipped to [-1, 1]. grey is row-major rows x cols.
std::vector<double> patch_normalise(std::span<const std::uint8_t> grey, int rows, int cols, int patch);

// A value in [-1, 1] back to 8 bits as uint8(255 * (1 + value) / 2), truncating.
std::uint8_t to_8bit(double normalised);

// patch_normalise followed by to_8bit on every pixel.
std::vector<std::uint8_t> patch_normalise_8bit(std::span<const std::uint8_t> grey, int rows, int cols,
                                               int patch);

struct PreprocessedImage {
  PlaceImage pixels{};
  SourceSize source;
};

// Reads a colour image file, resizes it (bilinear, on the colour image) to side x side, converts
// it to grey and patch-normalises it. config.side must be kPlaceSide. Throws DataError naming the
// file when it is missing, unreadable or not an image.
PreprocessedImage preprocess_image_file(const std::filesystem::path& file, const PreprocessConfig& config = {});

inline PlaceImage preprocess_image(const std::filesystem::path& file, const PreprocessConfig& config = {}) {
  return preprocess_image_file(file, config).pixels;
}

// Poisson rate of every input neuron: pixel / intensity Hz (0 .. 63.75 Hz at the default 4).
std::vector<float> rates_hz(const PlaceImage& image, double intensity = 4.0);

}  // namespace neuroshard::ensemble
