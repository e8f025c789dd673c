#pragma once
// The ways real feature matching fails, applied to exact matches (docs/benchmark.md):
// matches moved to random pixels, pixel jitter, left/right limb swaps, views mirrored
// head-to-tail. The recovery experiment (bench/recovery.h) and the cases bench's wrappers
// (bench/corrupted_services.h) share these kernels.
#include <random>
#include <string>
#include <vector>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/pipeline/proposal_source.h"

namespace a3syn {

//! Each match, with probability fraction, moved to a random pixel: one of pool when pool is
//! not empty (object pixels), else uniform over the width x height image. Nothing is drawn
//! when fraction <= 0.
void move_to_random_pixels(std::vector<VertexMatch>& matches, double fraction, int width,
                           int height, const std::vector<Vec2>& pool, std::mt19937& rng);

//! Gaussian noise of sigma pixels on both coordinates of every match (none when sigma <= 0).
void jitter_pixels(std::vector<VertexMatch>& matches, double sigma, std::mt19937& rng);

//! Per bone, its left/right counterpart by name (-1 when none): ".L"/".R", "_L"/"_R",
//! "Left"/"Right" (any case) and a trailing capital L/R after a lower-case letter or digit
//! ("FootL"/"FootR"), after dropping a trailing "_<digits>" joint number.
std::vector<int> left_right_partners(const std::vector<std::string>& bone_names);

//! Each left/right pair, with probability fraction, swapped: the matches of either bone are
//! shifted by the difference of the two bones' mean matched pixels, so the left limb is
//! matched where the right one is and the other way round. Returns the pairs swapped.
//! \param vertex_bone #V argmax-weight bone per vertex  \param partner #B from above
int swap_limbs(std::vector<VertexMatch>& matches, const std::vector<int>& vertex_bone,
               const std::vector<int>& partner, double fraction, std::mt19937& rng);

//! The object in a proposal view turned head-to-tail, in the image: every vertex pixel
//! reflected across the line halfway between the mean pixel of the visible head-end vertices
//! and that of the tail-end ones (the quarter of each end along `along`), perpendicular to
//! the line joining them. False (nothing changed) when either end is hidden or both ends
//! project to the same pixel (the body seen end-on).
//! \param along #V each vertex's coordinate along the rest pose's head-to-tail axis
bool mirror_head_to_tail(VertexPixels& view, const std::vector<double>& along);

}  // namespace a3syn
