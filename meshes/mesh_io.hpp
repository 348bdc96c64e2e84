// meshes/mesh_io.hpp: mesh files through OpenMesh, and the analytic generators.
#pragma once

#include <optional>
#include <string>

#include "scene.hpp"

namespace sb {

struct MeshOptions {
    std::optional<double> crease_deg; // split vertex normals across edges sharper than this
    std::string context;              // the scene file, for messages
};

// OFF, OBJ, PLY, STL. Throws InputError ("FILE: fault") on unreadable or invalid data.
MeshData load_mesh_file(const std::string &path, const MeshOptions &options);

// generator = "icosphere" | "uvsphere" | "torus", at a density level.
// Throws InputError for an unknown generator or level out of range.
MeshData generate_mesh(const std::string &generator, int level, const MeshOptions &options);

} // namespace sb
