// tinygltf as quatrot sees it: every translation unit that names it
// includes this header, so all of them agree on the macros (they change
// inline member defaults of class TinyGLTF, so disagreeing would break
// the one-definition rule).
//
// The namespace is renamed: Debian's libdraco.so.7 exports its own,
// older copy of tinygltf under the plain name, with the same mangled
// symbols and another ABI.  Ours is qr_tinygltf::..., compiled from the
// system header into gltf_tinygltf.cpp, so the two can never bind to
// each other.  No stb: images are never decoded, never encoded, and
// external image files are never opened by tinygltf.
#ifndef QUATROT_GLTF_TINYGLTF_HPP
#define QUATROT_GLTF_TINYGLTF_HPP

#define tinygltf qr_tinygltf
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE

// Included before tiny_gltf.h, which would otherwise include it under
// "#pragma GCC visibility push(hidden)" in one translation unit only;
// this way every unit sees nlohmann the same way.
#include <nlohmann/json.hpp>

#include <tiny_gltf.h>

#endif // !QUATROT_GLTF_TINYGLTF_HPP
