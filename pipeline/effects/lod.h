// Effect `lod` (the talk, "LOD"): strands are shuffled at import, so a model draws a prefix
// of its strands, thicker by sqrt(total / kept) so that the groom keeps its look. Three
// phases: a quality cap on the strands of a model (models of at most `min_strands` are
// never reduced), a per-frame budget of segments per 64x64-pixel tile of the model's
// projected bounds, and a global cap on all models' segments, reduced proportionally.
// Far models (beyond `skip_distance`) draw and shade every other vertex.
#pragma once
#include <vector>

#include "pipeline/core/groom.h"
#include "pipeline/core/scene.h"
#include "pipeline/effect.h"

namespace strandlab {

struct LodModelInput {
    const std::vector<uint32_t>* strand_offsets;  // the groom's, strand_count() + 1 entries
    double screen_area_px = 0;                     // projected bounds, clipped to the screen
    float distance = 0;                            // camera to the bounds' centre
};

struct LodModelResult {
    uint32_t strands_total = 0, strands = 0;
    uint32_t vertices = 0;           // strand_offsets[strands]: the prefix drawn
    uint64_t segments = 0;           // segments of the prefix
    uint64_t drawn_segments = 0;     // after the vertex stride
    uint32_t stride = 1;
    float radius_scale = 1.f;        // sqrt(strands_total / strands)
    bool reduced_by_cap = false;     // the global cap cut it
};

// Pure budget arithmetic (tested on its own).
std::vector<LodModelResult> compute_lod(const LodSettings& s, const std::vector<LodModelInput>& models);

// The most vertices compute_lod can draw in any frame: models of at most `min_strands`
// strands are drawn whole; the global cap bounds the others' segments by what those leave,
// and a strand of k segments holds k + 1 vertices. At most all the grooms' vertices.
uint64_t lod_vertex_bound(const LodSettings& s, const std::vector<const std::vector<uint32_t>*>& strand_offsets);

// Pixel area of the screen rectangle covering the projected box (the whole screen when a
// corner is behind the camera).
double projected_area(const Bounds& b, const glm::mat4& view_proj, glm::uvec2 resolution);

class LodEffect : public Effect {
public:
    std::string name() const override { return "lod"; }
    std::string description() const override {
        return "the talk's LOD: strands per model from screen area, a quality cap and a global segment cap";
    }
    std::vector<std::string> sections() const override { return {"lod"}; }
    uint64_t drawn_vertex_bound(const Scene& scene, const SceneAssets& assets) const override;
    void update_frame(FrameUpdate& fu) override;
};

}  // namespace strandlab
