#pragma once
// Dense features and the extractor interface (DESIGN.md 2: "a FeatureExtractor: image ->
// dense feature map"). A map is a grid of cells over the image, one unit descriptor per cell:
// cells of one pixel for a per-pixel extractor (classical), of a patch for a ViT (DINOv2's
// 14 px patches). The matcher (feature_matching.h) reads maps only, so a learned extractor
// plugs in behind FeatureExtractor without touching it.
#include <string>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/core/math.h"

namespace a3syn {

struct FeatureMap {
  int width = 0;   //!< cells across
  int height = 0;  //!< cells down
  int dim = 0;     //!< descriptor length
  //! Pixels per cell along x and y: cell (i, j) covers [i * cell_x, (i + 1) * cell_x) x
  //! [j * cell_y, (j + 1) * cell_y) of the image (not integral for a resized ViT input).
  double cell_x = 1;
  double cell_y = 1;
  std::vector<float> data;  //!< width * height * dim, row-major cells, each of unit length

  std::size_t cell_count() const { return static_cast<std::size_t>(width) * height; }
  const float* at(int i, int j) const {
    return data.data() + (static_cast<std::size_t>(j) * width + i) * dim;
  }
  float* at(int i, int j) { return data.data() + (static_cast<std::size_t>(j) * width + i) * dim; }
};

//! Pixel point of a cell's centre (pixel centres at half-integers, core/camera.h).
Vec2 cell_center(const FeatureMap& map, int i, int j);

//! The cell holding a pixel point, clamped to the grid.
void cell_of(const FeatureMap& map, const Vec2& pixel, int& i, int& j);

class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  virtual std::string name() const = 0;
  //! \param image RGB (grey and RGBA are converted)
  //! \param mask null, or one channel of the image's size, 255 = the object's region: an
  //!   extractor may use it for statistics (normalisation); cells outside still get features.
  //! InvalidInput for an empty image or a mask of another size.
  virtual FeatureMap extract(const Image& image, const Image* mask) = 0;
  //! The maps of several images, in order (masks: one per image, each may be null). A learned
  //! extractor runs them through its model as one batch (issue 13: the stage-2 views at once);
  //! this default extracts them one by one. InvalidInput when the list sizes differ.
  virtual std::vector<FeatureMap> extract_batch(const std::vector<const Image*>& images,
                                                const std::vector<const Image*>& masks);
};

}  // namespace a3syn
