#pragma once
// Base-colour textures of assimp materials: embedded (FBX, "*N" references) or files beside
// the model. Failures are warnings, not errors: a model without its texture still poses.
#include <assimp/texture.h>

#include <filesystem>
#include <string>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! Decodes an embedded aiTexture (compressed bytes, or raw ARGB8888 texels) into out.
//! Returns false with warning set when it cannot.
bool decode_embedded_texture(const aiTexture& tex, const std::string& ref, Texture& out,
                             std::string& warning);

//! Reads and decodes an image file named by a material, relative to the model's folder.
bool load_texture_file(const std::filesystem::path& model_dir, const std::string& ref, Texture& out,
                       std::string& warning);

}  // namespace a3syn
