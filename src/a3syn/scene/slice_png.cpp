#include "a3syn/scene/slice_png.h"

#include <png.h>

#include <algorithm>
#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {

SliceImage sdf_slice_image(const SceneSdf& sdf, int axis, double at, int scale) {
  if (axis < 0 || axis > 2) throw InvalidInput("slice axis must be x, y or z");
  scale = std::max(1, scale);
  const SdfGrid& g = sdf.grid();
  // Image axes (u to the right, v up): x slice -> (z, y), y slice -> (x, z), z slice -> (x, y).
  const int ua = axis == 0 ? 2 : 0;
  const int va = axis == 1 ? 2 : 1;
  SliceImage img;
  img.width = g.dims[ua] * scale;
  img.height = g.dims[va] * scale;
  img.rgb.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  // Colour saturates at a third of the grid's longest side; bands every 1/20 of it.
  const double range = std::max(1e-300, (g.max_corner() - g.origin).maxCoeff() / 3.0);
  const double band = range / 6.0;
  const double step = g.voxel / scale;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      Vec3 p;
      p[axis] = at;
      p[ua] = g.origin[ua] + (x + 0.5) * step - 0.5 * g.voxel;
      p[va] = g.origin[va] + (img.height - 1 - y + 0.5) * step - 0.5 * g.voxel;
      const double s = sdf.sample(p);
      const double t = std::min(1.0, std::abs(s) / range);
      const double shade = 0.75 + 0.25 * std::cos(2.0 * 3.14159265358979 * std::abs(s) / band);
      // White at the surface, towards red outside and blue inside.
      double r = s < 0 ? 1.0 - t : 1.0, gr = 1.0 - t, b = s < 0 ? 1.0 : 1.0 - t;
      if (std::abs(s) < 0.5 * step) r = gr = b = 0;
      std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3];
      px[0] = static_cast<std::uint8_t>(std::clamp(255.0 * r * shade, 0.0, 255.0));
      px[1] = static_cast<std::uint8_t>(std::clamp(255.0 * gr * shade, 0.0, 255.0));
      px[2] = static_cast<std::uint8_t>(std::clamp(255.0 * b * shade, 0.0, 255.0));
    }
  return img;
}

namespace {
void png_append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void png_no_flush(png_structp) {}
}  // namespace

void write_slice_png(const std::filesystem::path& path, const SliceImage& image) {
  if (image.width <= 0 || image.height <= 0) throw InvalidInput(path.string() + ": empty slice image");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw IoError(path.string() + ": cannot start the PNG encoder");
  }
  std::vector<std::uint8_t> encoded;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(
        image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw IoError(path.string() + ": PNG encoding failed");
  }
  png_set_write_fn(png, &encoded, png_append, png_no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height),
               8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  write_file_atomic(path, encoded.data(), encoded.size());
}

}  // namespace a3syn
