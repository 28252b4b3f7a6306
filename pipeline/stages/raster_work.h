// The rasterizer's work on one frame, counted on the CPU: the pixel tests each lane of the
// flattened loop makes (with its column exit), in the lane order of a segment list, and
// what a warp's lanes wait for one another (a warp steps until its busiest lane is done).
// `strandlab bench raster` prints it beside the times.
#pragma once
#include <vector>

#include "pipeline/stages/cpu_raster.h"

namespace strandlab {

struct RasterWork {
    uint64_t segments = 0;     // drawn segments (a box on the model's rectangle)
    uint64_t tests = 0;        // pixel tests, summed over the lanes
    uint64_t hits = 0;         // of which hits (before the depth test)
    uint64_t lane_steps = 0;   // warps x lanes x their busiest lane's tests: the steps the lanes take
    uint64_t max_tests = 0;    // the busiest lane's
    double busy() const { return lane_steps ? double(tests) / double(lane_steps) : 0.0; }
};

// `lists[m]`: model m's segments in lane order (the raster's dispatch: lane i of model m
// draws lists[m][i]; warps of `warp` consecutive lanes). column_exit as RasterVariant's
// (0: every pixel of the box, 1: a column ends at its first miss after a hit, 2: and starts
// below the rows rule32_lead_rows rules out, 3: a step a hit and one for a column without,
// `tests` counting its steps). Needs in.rule32 when column_exit > 0.
RasterWork raster_work(const CpuRasterInput& in, const std::vector<std::vector<uint32_t>>& lists, uint32_t column_exit,
                       uint32_t warp);

}  // namespace strandlab
