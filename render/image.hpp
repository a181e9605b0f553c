// RGB8 images: PNG read and write (libpng), and the comparison used by the image tests.
//
// Comparison: a pixel fails when no pixel of the other image within `shift` pixels (a
// (2 shift + 1)^2 window) matches it within `channel_threshold` on every channel, checked both
// ways (so a thin feature that disappeared fails too); the images differ when the fraction of
// failing pixels exceeds `max_fail_fraction`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dronesim {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// Writes a PNG (to path + ".tmp", then renamed). Throws std::runtime_error.
void write_png(const std::string& path, const Image& image);
/// A 16-bit greyscale PNG (depth in mm, segmentation ids), `values` top row first.
void write_png16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& values);
/// Reads one back (tests).
std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height);

/// An image from GL's glReadPixels RGBA rows (bottom row first): flipped, alpha dropped.
Image from_gl_rgba(const std::uint8_t* rgba, int width, int height);
/// Reads an 8-bit RGB or RGBA PNG. Throws std::runtime_error.
Image read_png(const std::string& path);

struct CompareOptions {
  int channel_threshold = 24;        ///< per-channel difference that still matches, 0-255
  int shift = 1;                     ///< pixels of misalignment tolerated
  double max_fail_fraction = 0.002;  ///< fraction of failing pixels allowed
};

struct CompareResult {
  bool same_size = false;
  long failing = 0;  ///< pixels that failed
  double fail_fraction = 1.0;
  bool pass = false;
  Image diff;  ///< failing pixels red over a dimmed copy of expected
};

CompareResult compare_images(const Image& actual, const Image& expected, const CompareOptions& options = {});

}  // namespace dronesim
