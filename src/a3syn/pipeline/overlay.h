#pragma once
// Pictures of a correspondence for people: our render (left) beside the proposal (right);
// each bone in its own colour, its matched vertices as dots, its source mean u_b on the left
// and its target u*_b on the right as discs joined by a line.
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/corr/bone_correspondence.h"

namespace a3syn {

//! A distinct colour per bone index (golden-ratio hues).
std::array<std::uint8_t, 3> bone_color(int bone);

//! \param pixels #V vertex pixels of the current pose in the render
//! \param matches the view's vertex matches (their pixels are in the proposal)
Image correspondence_overlay(const Image& render, const Image& proposal,
                             const std::vector<BoneCluster>& clusters,
                             const std::vector<Vec2>& pixels);

}  // namespace a3syn
