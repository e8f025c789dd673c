#pragma once
// Repaint masks: one channel, white (255) = repaint. The paper dilates the object's mask
// generously so the inpainter has room for a new pose.
#include "a3syn/core/image.h"

namespace a3syn {

//! fraction x the shorter image side, in pixels (default: 15% of the side).
double default_dilation_radius(int width, int height, double fraction = 0.15);

//! Pixels within Euclidean distance radius (pixel centres) of a set pixel (value >= 128)
//! become 255, all others 0. radius 0 only binarises. InvalidInput for a mask that is not one
//! channel or a negative radius.
Image dilate_mask(const Image& mask, double radius);

}  // namespace a3syn
