#pragma once
// A PLY file's header checked before assimp sees it. assimp 5.2's PLY reader trusts the header:
// an element count that is not a number made it read past its buffer (SEGV, found by
// fuzz_assimp) and a count far beyond the file's bytes made it allocate that much up front.
#include <cstddef>
#include <cstdint>
#include <string>

namespace a3syn {

//! InvalidInput "<name>: PLY header: ..." unless data starts with a well-formed PLY header
//! (ply, a known format, elements with decimal counts, properties of known types,
//! end_header) whose elements can fit in the bytes after it (at least one byte per ASCII
//! value, the fixed size of each binary one).
void check_ply_header(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace a3syn
