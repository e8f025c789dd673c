#pragma once
// The camera ring as a contact sheet a person can read (issue 11 item 7): one thumbnail per
// view, rows = elevations, columns = azimuths, both labelled in degrees; the stage-1 view
// framed in red, the stage-2 draw framed in blue with its order, and a legend under it.
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/render/camera_ring.h"

namespace a3syn {

//! \param thumbs one RGB image per view, all one size, in `views` order (row-major: the ring's
//! elevation rings of `columns` azimuths each) \param stage1 index or -1 \param stage2 indices
//! in draw order. InvalidInput when the counts or sizes differ.
Image ring_sheet(const std::vector<Image>& thumbs, const std::vector<RingView>& views, int columns,
                 int stage1, const std::vector<int>& stage2);

}  // namespace a3syn
