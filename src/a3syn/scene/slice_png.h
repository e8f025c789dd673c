#pragma once
// A picture of one axis-aligned slice of the SDF for a person to check the sign and the
// contours: a diverging colour map (blue inside, psi < 0; white at the surface; red outside;
// each sign spans its half of the map up to the slice's extreme value) with darker bands every
// sixth of each half and a black zero contour, a colour bar with its values, the slice's
// position in the title and the two in-plane axes with their ranges.
// Private to the sdf command's --slice-png.
#include <filesystem>

#include "a3syn/core/image.h"
#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

//! Slice at coordinate `at` along axis (0 = x, 1 = y, 2 = z), one grid sample per `scale`
//! pixels (at least 2, raised so the slice is at least 256 px on its longer side); the
//! picture's up is +y (or +z for a y slice). RGB. InvalidInput for a bad axis.
Image sdf_slice_image(const SceneSdf& sdf, int axis, double at, int scale = 2);

//! 8-bit RGB PNG, written atomically; IoError naming the file.
void write_slice_png(const std::filesystem::path& path, const Image& image);

}  // namespace a3syn
