// What atlas_alloc (shaders/stages/atlas_alloc.comp.glsl) did to each model: its downscale
// factor and whether it was dropped, for one frame and over the frames of one render. An
// overflowing atlas changes the image (downscaled tiles are reconstructed by Poisson-disk
// sampling, dropped models vanish), so `strandlab render` puts this in its JSON ("atlas")
// and warns about it instead of letting it pass in silence.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/scene.h"
#include "shared/gpu_types.h"

namespace strandlab {

enum class AtlasFit {
    OffScreen,   // nothing on screen: needs no tiles (not an overflow)
    Full,        // drawn at full resolution
    Downscaled,  // drawn in a space downscaled 2x..16x per axis
    Dropped,     // on screen, but even downscaled 16x it did not fit: not drawn
};
const char* atlas_fit_name(AtlasFit f);  // "off_screen", "full", "downscaled", "dropped"

struct ModelAtlasFit {
    uint32_t groom = 0;        // index in the scene's `grooms`
    std::string name;          // that groom's `name`
    AtlasFit fit = AtlasFit::OffScreen;
    uint32_t downscale = 1;    // per axis: 1, 2, 4, 8, 16 (a dropped model: the 16x that did not fit)
    uint32_t tiles_full = 0;   // tiles it needs at full resolution
    uint32_t tiles = 0;        // tiles it got (0 when dropped or off screen)
};

struct AtlasFrame {
    uint32_t capacity_tiles = 0;
    std::vector<ModelAtlasFit> models;  // in groom order
};

// From the model table read back after a frame (slot order) and the groom of each slot.
AtlasFrame atlas_frame(const std::vector<shader::ModelAtlasGpu>& models, const std::vector<uint32_t>& slot_groom,
                       const Scene& scene, uint32_t capacity_tiles);
nlohmann::json to_json(const AtlasFrame& f);

// Over the frames of one render. Per model it keeps the worst frame (dropped before any
// downscale, then the largest factor) and counts the frames downscaled and dropped: a
// multi-frame render warns once, with the worst case, rather than once per frame, and the
// counts say whether that case is one frame or all of them (frames[i].atlas has each frame).
class AtlasReport {
public:
    void add(const AtlasFrame& f);
    bool overflowed() const;                 // some model downscaled or dropped in some frame
    nlohmann::json json() const;             // the render JSON's "atlas"
    std::vector<std::string> warnings() const;  // one per model downscaled or dropped
    std::string summary() const;             // one log line: every model's factor

private:
    struct PerModel {
        ModelAtlasFit worst;
        uint32_t frames_downscaled = 0, frames_dropped = 0;
    };
    uint32_t capacity_tiles_ = 0, frames_ = 0;
    uint32_t tiles_full_ = 0;  // all models' tiles at full resolution, the largest over the frames
    std::vector<PerModel> models_;
};

}  // namespace strandlab
