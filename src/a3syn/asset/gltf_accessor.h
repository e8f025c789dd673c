#pragma once
// glTF accessors (every componentType and type, byteStride, normalised integers, sparse
// substitution) decoded to doubles, with every offset checked against its bufferView and
// buffer before a byte is read.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "a3syn/asset/gltf_json.h"

namespace a3syn::gltf {

struct AccessorValues {
  std::size_t count = 0;       //!< elements
  int width = 0;               //!< components per element: 1..4, 4 (MAT2), 9 (MAT3), 16 (MAT4)
  int component_type = 0;      //!< 5120..5126
  bool normalized = false;     //!< integers were mapped to [0,1] / [-1,1]
  std::vector<double> values;  //!< count * width, matrices column-major
};

//! Decodes accessors of one document and remembers them (attributes and key times are
//! often shared between primitives and samplers).
class AccessorReader {
 public:
  //! \param buffers the bytes of every glTF buffer, in order
  AccessorReader(const Context& ctx, const json& doc,
                 const std::vector<std::vector<std::uint8_t>>& buffers);

  //! Accessor `index` (bounds-checked against the document) as doubles. `usage` says what
  //! it is for, for messages ("POSITION of mesh 0 primitive 2"). With force_normalized,
  //! integer components are mapped to [0,1]/[-1,1] even when the accessor forgets the flag.
  std::shared_ptr<const AccessorValues> read(int index, const std::string& usage,
                                             bool force_normalized = false);

  std::size_t accessor_count() const { return accessors_->size(); }

 private:
  AccessorValues decode(int index, const std::string& usage, bool force_normalized) const;

  const Context& ctx_;
  const json* accessors_;
  const json* buffer_views_;
  const std::vector<std::vector<std::uint8_t>>& buffers_;
  std::vector<std::shared_ptr<const AccessorValues>> cache_;
};

}  // namespace a3syn::gltf
