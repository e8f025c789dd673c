#include "a3syn/asset/assimp_textures.h"

#include <algorithm>

#include "a3syn/asset/image_decode.h"
#include "a3syn/core/file_io.h"

namespace a3syn {

namespace {

bool decode_bytes(const std::uint8_t* data, std::size_t size, const std::string& ref, Texture& out,
                  std::string& warning) {
  std::string error;
  if (!decode_image_rgba(data, size, out, error)) {
    warning = "texture '" + ref + "' cannot be decoded: " + error;
    return false;
  }
  out.mime_type = sniff_image_mime(data, size);
  // Only PNG and JPEG bytes can be reused by a glTF writer; others are re-encoded there.
  if (out.mime_type == "image/png" || out.mime_type == "image/jpeg")
    out.encoded = share_bytes({data, data + size});
  return true;
}

}  // namespace

bool decode_embedded_texture(const aiTexture& tex, const std::string& ref, Texture& out,
                             std::string& warning) {
  out.name = tex.mFilename.length ? tex.mFilename.C_Str() : ref;
  if (tex.mHeight == 0) {
    return decode_bytes(reinterpret_cast<const std::uint8_t*>(tex.pcData), tex.mWidth, ref, out,
                        warning);
  }
  // Raw texels, aiTexel is B, G, R, A.
  out.width = static_cast<int>(tex.mWidth);
  out.height = static_cast<int>(tex.mHeight);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(out.width) * out.height * 4);
  for (std::size_t i = 0; i < static_cast<std::size_t>(out.width) * out.height; ++i) {
    const aiTexel& t = tex.pcData[i];
    rgba[i * 4 + 0] = t.r;
    rgba[i * 4 + 1] = t.g;
    rgba[i * 4 + 2] = t.b;
    rgba[i * 4 + 3] = t.a;
  }
  out.rgba = share_bytes(std::move(rgba));
  return true;
}

bool load_texture_file(const std::filesystem::path& model_dir, const std::string& ref, Texture& out,
                       std::string& warning) {
  std::string rel = ref;
  std::replace(rel.begin(), rel.end(), '\\', '/');  // paths written on Windows
  std::filesystem::path file = model_dir / rel;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    // Exporters often store absolute paths of the artist's machine: try the bare name.
    const std::filesystem::path beside = model_dir / std::filesystem::path(rel).filename();
    if (!std::filesystem::exists(beside, ec)) {
      warning = "texture file '" + ref + "' not found beside the model";
      return false;
    }
    file = beside;
  }
  std::vector<std::uint8_t> bytes;
  try {
    bytes = read_file_bytes(file);
  } catch (const std::exception& e) {
    warning = e.what();
    return false;
  }
  out.name = file.stem().string();
  return decode_bytes(bytes.data(), bytes.size(), ref, out, warning);
}

}  // namespace a3syn
