// Summaries of loaded assets as JSON (for `strandlab inspect`, logs and experiment records).
#pragma once
#include <nlohmann/json.hpp>

#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"

namespace strandlab {

// {kind:"groom", name, format, source, strands, vertices, segments, guides,
//  vertices_per_strand:{min,max,mean}, bounds:{lo:[x,y,z],hi:[x,y,z]}, thickness:bool,
//  thickness_range:[min,max] (only with thickness), follow_per_guide, follow_radius (only if stated)}
nlohmann::json describe_groom(const Groom& g);

// {kind:"mesh", name, format, source, triangles, vertices, bounds:{lo,hi}}
nlohmann::json describe_mesh(const Mesh& m);

}  // namespace strandlab
