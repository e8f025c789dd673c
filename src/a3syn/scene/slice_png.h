#pragma once
// A picture of one axis-aligned slice of the SDF, for a person to check the sign and the
// contours: blue inside (psi < 0), red outside, darker bands every `band` units, black zero
// contour. Private to the sdf command's --slice-png; the general image I/O lives in render/.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

struct SliceImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  //!< width * height * 3, rows top to bottom
};

//! Slice at coordinate `at` along axis (0 = x, 1 = y, 2 = z), one pixel per grid sample
//! times `scale`; the image's up is +y (or +z for a y slice). InvalidInput for a bad axis.
SliceImage sdf_slice_image(const SceneSdf& sdf, int axis, double at, int scale = 2);

//! 8-bit RGB PNG, written atomically; IoError naming the file.
void write_slice_png(const std::filesystem::path& path, const SliceImage& image);

}  // namespace a3syn
