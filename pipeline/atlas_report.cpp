#include "pipeline/atlas_report.h"

#include <algorithm>

#include <fmt/format.h>

#include "pipeline/core/error.h"

namespace strandlab {

const char* atlas_fit_name(AtlasFit f) {
    switch (f) {
        case AtlasFit::OffScreen: return "off_screen";
        case AtlasFit::Full: return "full";
        case AtlasFit::Downscaled: return "downscaled";
        case AtlasFit::Dropped: return "dropped";
    }
    return "?";
}

AtlasFrame atlas_frame(const std::vector<shader::ModelAtlasGpu>& models, const std::vector<uint32_t>& slot_groom,
                       const Scene& scene, uint32_t capacity_tiles) {
    if (models.size() != slot_groom.size() || models.size() != scene.grooms.size())
        fail("atlas report: {} models read back, {} slots, {} grooms in the scene", models.size(), slot_groom.size(),
             scene.grooms.size());
    AtlasFrame f;
    f.capacity_tiles = capacity_tiles;
    f.models.resize(models.size());
    for (size_t slot = 0; slot < models.size(); ++slot) {
        const shader::ModelAtlasGpu& m = models[slot];
        const uint32_t g = slot_groom[slot];
        if (g >= f.models.size()) fail("atlas report: slot {} names groom {} of {}", slot, g, f.models.size());
        ModelAtlasFit& r = f.models[g];
        r.groom = g;
        r.name = scene.grooms[g].name;
        r.tiles_full = m.atlas.w;
        // atlas.y is the frame's shift, written for every model; it is the model's factor
        // only where the model has space or asked for it.
        r.downscale = m.atlas.w > 0 ? 1u << m.atlas.y : 1u;
        if (m.atlas.z) {
            r.fit = m.atlas.y > 0 ? AtlasFit::Downscaled : AtlasFit::Full;
            r.tiles = m.tile_rect.z * m.tile_rect.w;
        } else {
            r.fit = m.atlas.w > 0 ? AtlasFit::Dropped : AtlasFit::OffScreen;
        }
    }
    return f;
}

namespace {
nlohmann::json model_json(const ModelAtlasFit& m) {
    return {{"groom", m.groom},
            {"name", m.name},
            {"status", atlas_fit_name(m.fit)},
            {"downscale", m.downscale},
            {"dropped", m.fit == AtlasFit::Dropped},
            {"tiles_full", m.tiles_full},
            {"tiles", m.tiles}};
}

// Dropped is worse than any downscale; then the larger factor; off screen is the least.
bool worse(const ModelAtlasFit& a, const ModelAtlasFit& b) {
    if (a.fit != b.fit) return int(a.fit) > int(b.fit);
    return a.downscale > b.downscale;
}
}  // namespace

nlohmann::json to_json(const AtlasFrame& f) {
    nlohmann::json j{{"capacity_tiles", f.capacity_tiles}, {"models", nlohmann::json::array()}};
    for (auto& m : f.models) j["models"].push_back(model_json(m));
    return j;
}

void AtlasReport::add(const AtlasFrame& f) {
    if (frames_ == 0) {
        capacity_tiles_ = f.capacity_tiles;
        models_.resize(f.models.size());
        for (size_t i = 0; i < f.models.size(); ++i) models_[i].worst = f.models[i];
    }
    if (f.models.size() != models_.size())
        fail("atlas report: a frame of {} models after frames of {}", f.models.size(), models_.size());
    ++frames_;
    uint32_t need = 0;
    for (auto& m : f.models) need += m.tiles_full;
    tiles_full_ = std::max(tiles_full_, need);
    for (size_t i = 0; i < f.models.size(); ++i) {
        PerModel& p = models_[i];
        if (worse(f.models[i], p.worst)) p.worst = f.models[i];
        p.frames_downscaled += f.models[i].fit == AtlasFit::Downscaled;
        p.frames_dropped += f.models[i].fit == AtlasFit::Dropped;
    }
}

bool AtlasReport::overflowed() const {
    for (auto& p : models_)
        if (p.frames_downscaled || p.frames_dropped) return true;
    return false;
}

nlohmann::json AtlasReport::json() const {
    nlohmann::json j{{"capacity_tiles", capacity_tiles_},
                     {"tile_px", shader::ATLAS_TILE},
                     {"max_downscale", 1u << shader::MAX_ATLAS_SHIFT},
                     {"frames", frames_},
                     {"tiles_full", tiles_full_},
                     {"overflowed", overflowed()},
                     {"models", nlohmann::json::array()},
                     {"warnings", warnings()}};
    for (auto& p : models_) {
        nlohmann::json m = model_json(p.worst);
        m["frames_downscaled"] = p.frames_downscaled;
        m["frames_dropped"] = p.frames_dropped;
        j["models"].push_back(m);
    }
    return j;
}

std::vector<std::string> AtlasReport::warnings() const {
    std::vector<std::string> out;
    for (auto& p : models_) {
        const ModelAtlasFit& w = p.worst;
        if (w.fit != AtlasFit::Downscaled && w.fit != AtlasFit::Dropped) continue;
        std::string who = fmt::format("groom '{}' (grooms[{}])", w.name, w.groom);
        std::string when;
        if (frames_ > 1)
            when = fmt::format(" in {} of {} frames (dropped in {}, downscaled in {}; numbers of the worst frame)",
                               p.frames_dropped + p.frames_downscaled, frames_, p.frames_dropped, p.frames_downscaled);
        if (w.fit == AtlasFit::Dropped)
            out.push_back(fmt::format("atlas overflow: {} was dropped (not drawn){}: even downscaled {}x it did not fit "
                                      "the {}-tile atlas (it needs {} tiles at full resolution); raise pipeline.atlas_tiles",
                                      who, when, w.downscale, capacity_tiles_, w.tiles_full));
        else
            out.push_back(fmt::format("atlas overflow: {} was downscaled {}x{} (it needs {} tiles at full resolution, "
                                      "all models {}, the atlas holds {}); raise pipeline.atlas_tiles for full resolution",
                                      who, w.downscale, when, w.tiles_full, tiles_full_, capacity_tiles_));
    }
    return out;
}

std::string AtlasReport::summary() const {
    std::string s = fmt::format("atlas: {} tiles of {}px", capacity_tiles_, shader::ATLAS_TILE);
    const char* sep = ": ";
    for (auto& p : models_) {
        const ModelAtlasFit& w = p.worst;
        std::string what = w.fit == AtlasFit::Downscaled ? fmt::format("downscaled {}x", w.downscale)
                                                         : std::string(atlas_fit_name(w.fit));
        if (w.fit == AtlasFit::Full) what = "full resolution";
        if (w.fit == AtlasFit::OffScreen) what = "off screen";
        s += fmt::format("{}'{}' {}", sep, w.name, what);
        sep = ", ";
    }
    if (frames_ > 1) s += fmt::format(" (worst of {} frames)", frames_);
    return s;
}

}  // namespace strandlab
