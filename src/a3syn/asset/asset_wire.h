#pragma once
// RiggedAsset as bytes and back: how an import in a child process (assimp_child.h) hands its
// result to the parent. Every field travels, bit for bit (doubles as their bits), so the
// parent's asset is the child's; equal encodings mean equal assets.
#include <cstdint>
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

std::vector<std::uint8_t> encode_asset(const RiggedAsset& asset);

//! The asset encode_asset wrote. InvalidInput "<name>: ..." for bytes it did not write
//! (a wrong tag, a count beyond the bytes left, bytes after the end): the parent trusts no
//! size a child sends before checking it against what arrived.
RiggedAsset decode_asset(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace a3syn
