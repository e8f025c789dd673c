#include "a3syn/scene/slice_png.h"

#include <algorithm>
#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/png_codec.h"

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

void write_slice_png(const std::filesystem::path& path, const SliceImage& image) {
  const std::vector<std::uint8_t> png =
      encode_png_bytes(image.width, image.height, 3, image.rgb.data(), image.rgb.size());
  write_file_atomic(path, png.data(), png.size());
}

}  // namespace a3syn
