#pragma once
// A case's contact sheet: the target (as the oracle renders it) beside the result, in two
// views (rows): from the object's side and from its front quarter, a little above.
#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/image.h"
#include "a3syn/pipeline/proposal_source.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

//! \param target_source renders the target into given views (the oracle)
//! \param target_vertices the target's world-space vertices (framing only)
//! \param target_placement its similarity (the views turn with its yaw)
//! \return RGB, 2 size wide x 2 size high: left column target, right column result
Image contact_sheet(ProposalSource& target_source, const TriangleMesh& result,
                    const TriangleMesh& scene, const std::vector<Vec3>& target_vertices,
                    const Similarity& target_placement, int size = 384);

}  // namespace a3syn
