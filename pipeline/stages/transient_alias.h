// Transient aliasing: buffers whose contents live only between two passes of a frame (written
// before any pass of the frame reads them, never read after it) share one device-local
// allocation where their lifetimes in the compiled pass order do not overlap. On hero with
// culling, the culled and sorted segment lists (cull_list, segment_bucket, raster_list) are dead
// once the rasterizer has read them, before shade writes `shaded` and the vertex list is
// built: those share memory (the talk's render data budget, issue 9 item 6).
#pragma once
#include <string>
#include <vector>

#include "pipeline/gpu/context.h"

namespace strandlab {

// One transient's size and its first and last pass (indices into the compiled order, inclusive).
struct TransientUse {
    std::string name;
    VkDeviceSize bytes = 0;
    uint32_t first = 0, last = 0;
};

struct TransientPlacement {
    TransientUse use;
    VkDeviceSize offset = 0;
};

struct AliasPlan {
    std::vector<TransientPlacement> placements;
    VkDeviceSize heap_bytes = 0;
};

// Largest first, each at the lowest `alignment`-aligned offset where it shares no byte with a
// placed transient whose lifetime overlaps its own (two lifetimes that meet in one pass overlap:
// that pass may read one and write the other). Ties by name, so the plan is deterministic.
AliasPlan plan_transient_aliasing(std::vector<TransientUse> uses, VkDeviceSize alignment);

}  // namespace strandlab
