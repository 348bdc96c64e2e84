// meshes/prescan.hpp: a light, bounded scan of a mesh file before OpenMesh reads it.
//
// OpenMesh's readers trust the file: a declared count of 4e9 faces on a 100-byte file
// loops 4e9 times, a NaN stops an ASCII stream silently, and a face line with colour
// values becomes the next face. The pre-scan reads the file once with a fixed buffer,
// checks what it can (header counts against the file size, numbers, index ranges) and
// throws InputError naming the first bad element. Its counts are compared with what
// OpenMesh delivers, so that a reader that drops or re-reads data is detected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace sb {

enum class MeshFormat { off, obj, ply, stl };

struct PreScan {
    size_t file_size = 0;
    size_t vertices = 0;  // declared or counted; see exact
    size_t faces = 0;     // polygons
    size_t corners = 0;   // face corners (exact formats only)
    uint64_t index_sum = 0; // sum of 0-based corner indices (exact formats only)
    bool exact = false;   // vertices, faces, corners and index_sum were all counted
    bool vertex_normals = false; // the file declares per-vertex normals
    bool binary = false;
    bool openmesh_clean = true;  // OFF: OpenMesh's reader parses the file as it is
};

// Throws InputError("PATH: fault") for a malformed file.
PreScan prescan_mesh(const std::string &path, MeshFormat format);

// An ASCII OFF file as canonical text (no comments, no colours, counts on their own
// line) for OpenMesh's reader, when PreScan::openmesh_clean is false.
std::string canonical_off(const std::string &path);

} // namespace sb
