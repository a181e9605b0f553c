#include "render/image.hpp"

#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>

namespace dronesim {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

namespace {

/// Writes rows of `width` samples (bit_depth, colour type) to path + ".tmp", then renames it.
void write_png_rows(const std::string& path, int width, int height, int bit_depth, int colour_type,
                    const std::function<const std::uint8_t*(int)>& row) {
  const std::string tmp = path + ".tmp";
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw std::runtime_error("cannot write " + tmp);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot encode " + path);
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, colour_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(row(y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0) throw std::runtime_error("cannot write " + tmp);
  f.reset();
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  write_png_rows(path, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, [&](int y) { return image.at(0, y); });
}

void write_png16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& values) {
  // PNG stores 16-bit samples big-endian.
  std::vector<std::uint8_t> row(2 * static_cast<std::size_t>(width));
  write_png_rows(path, width, height, 16, PNG_COLOR_TYPE_GRAY, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const std::uint16_t v = values[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
      row[2 * static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(v >> 8);
      row[2 * static_cast<std::size_t>(x) + 1] = static_cast<std::uint8_t>(v & 0xff);
    }
    return row.data();
  });
}

namespace {

/// Opens `path`, reads its header and hands libpng's structures to `read` (which sets its
/// transformations and reads the rows, throwing std::runtime_error to refuse the file).
void read_png_file(const std::string& path, const std::function<void(png_structp, png_infop)>& read) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error("cannot read " + path);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("cannot decode " + path);
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  try {
    read(png, info);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
}

}  // namespace

std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height) {
  std::vector<std::uint16_t> out;
  read_png_file(path, [&](png_structp png, png_infop info) {
    width = static_cast<int>(png_get_image_width(png, info));
    height = static_cast<int>(png_get_image_height(png, info));
    if (png_get_bit_depth(png, info) != 16 || png_get_color_type(png, info) != PNG_COLOR_TYPE_GRAY) {
      throw std::runtime_error(path + " is not a 16-bit greyscale PNG");
    }
    std::vector<std::uint8_t> row(2 * static_cast<std::size_t>(width));
    out.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) {
      png_read_row(png, row.data(), nullptr);
      for (std::size_t x = 0; x < static_cast<std::size_t>(width); ++x) {
        out.push_back(static_cast<std::uint16_t>((row[2 * x] << 8) | row[2 * x + 1]));
      }
    }
  });
  return out;
}

Image read_png(const std::string& path) {
  Image img;
  read_png_file(path, [&](png_structp png, png_infop info) {
    png_set_strip_16(png);
    png_set_palette_to_rgb(png);
    png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    png_read_update_info(png, info);
    img = Image(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
    if (png_get_rowbytes(png, info) != static_cast<std::size_t>(img.width) * 3)
      throw std::runtime_error("unsupported PNG layout in " + path);
    for (int y = 0; y < img.height; ++y) png_read_row(png, img.at(0, y), nullptr);
  });
  return img;
}

CompareResult compare_images(const Image& actual, const Image& expected, const CompareOptions& o) {
  CompareResult r;
  r.same_size = actual.width == expected.width && actual.height == expected.height;
  if (!r.same_size) return r;
  r.diff = Image(expected.width, expected.height);
  const auto matches = [&](const std::uint8_t* a, const std::uint8_t* b) {
    return std::abs(a[0] - b[0]) <= o.channel_threshold && std::abs(a[1] - b[1]) <= o.channel_threshold &&
           std::abs(a[2] - b[2]) <= o.channel_threshold;
  };
  // Does pixel (x, y) of `from` match something within `shift` pixels in `in`?
  const auto found = [&](const Image& from, const Image& in, int x, int y) {
    const std::uint8_t* a = from.at(x, y);
    for (int dy = -o.shift; dy <= o.shift; ++dy) {
      for (int dx = -o.shift; dx <= o.shift; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < in.width && yy < in.height && matches(a, in.at(xx, yy))) return true;
      }
    }
    return false;
  };
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      // Both ways: a thin feature that vanished from `actual` is caught from the `expected` side.
      const bool ok = found(actual, expected, x, y) && found(expected, actual, x, y);
      std::uint8_t* d = r.diff.at(x, y);
      const std::uint8_t* e = expected.at(x, y);
      if (ok) {
        for (int c = 0; c < 3; ++c) d[c] = static_cast<std::uint8_t>(e[c] / 3);
      } else {
        ++r.failing;
        d[0] = 255;
        d[1] = d[2] = 0;
      }
    }
  }
  r.fail_fraction = static_cast<double>(r.failing) / (static_cast<double>(actual.width) * actual.height);
  r.pass = r.fail_fraction <= o.max_fail_fraction;
  return r;
}

Image from_gl_rgba(const std::uint8_t* rgba, int width, int height) {
  Image img(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = rgba + static_cast<std::size_t>(height - 1 - y) * width * 4;
    std::uint8_t* dst = img.at(0, y);
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return img;
}

}  // namespace dronesim
