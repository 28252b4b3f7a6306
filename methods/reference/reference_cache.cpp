#include "methods/reference/reference_cache.h"

#include <chrono>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/merge.h"
#include "methods/reference/metrics.h"
#include "methods/reference/path_tracer.h"
#include "pipeline/core/error.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double attr_number(const ExrAttributes& a, const std::string& key, const fs::path& file) {
    auto it = a.find(key);
    if (it == a.end()) fail_file(file.string(), "cached reference lacks the attribute '{}': delete it to re-render", key);
    try {
        return std::stod(it->second);
    } catch (const std::exception&) {
        fail_file(file.string(), "attribute '{}' = '{}' is not a number", key, it->second);
    }
}

// FNV-1a 64 over bytes (the cache keys of bakes).
uint64_t fnv1a(const std::string& s) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
    return h;
}

constexpr char kTableMagic[8] = {'S', 'L', 'V', 'T', 'A', 'B', 'L', 'E'};
constexpr uint32_t kTableVersion = 1;

}  // namespace

PathReference path_reference(const Scene& scene, const SceneAssets& assets, const PathReferenceSettings& s,
                             const fs::path& dir, const std::string& label, bool progress) {
    if (s.batches < 2 || s.batches % 2 != 0)
        fail("path reference of '{}': batches must be even and >= 2 (got {}): the noise estimate compares halves",
             label, s.batches);
    if (s.spp < s.batches || s.spp % s.batches != 0)
        fail("path reference of '{}': spp {} must be a multiple of batches {}", label, s.spp, s.batches);
    PathReference out;
    const std::string hash = scene_hash(scene);
    // The batch plan is part of the key: another split is another estimate.
    out.file = dir / fmt::format("{}-path-{}-{}spp-{}x.exr", label, hash, s.spp, s.batches);
    if (fs::exists(out.file)) {
        ExrAttributes a;
        out.image = read_exr(out.file, &a);
        if (a.count("scene_hash") && a["scene_hash"] != hash)
            fail_file(out.file.string(), "scene hash {} in the file, the scene's is {}", a["scene_hash"], hash);
        out.noise = attr_number(a, "noise_relmse", out.file);
        out.halves_relmse = attr_number(a, "halves_relmse", out.file);
        out.time_s = attr_number(a, "time_s", out.file);
        out.spp = uint32_t(attr_number(a, "spp", out.file));
        out.batches = uint32_t(attr_number(a, "batches", out.file));
        if (out.image.width != int(scene.resolution.x) || out.image.height != int(scene.resolution.y))
            fail_file(out.file.string(), "is {}x{}, the scene renders {}x{}", out.image.width, out.image.height,
                      scene.resolution.x, scene.resolution.y);
        out.cached = true;
        spdlog::info("path reference of '{}': cached {} ({} spp, noise relMSE {:.3g})", label, out.file.string(),
                     out.spp, out.noise);
        return out;
    }
    const uint32_t per = s.spp / s.batches;
    spdlog::info("path reference of '{}': {} batches of {} spp at {}x{} (cached as {})", label, s.batches, per,
                 scene.resolution.x, scene.resolution.y, out.file.string());
    EmbreeScene embree(scene, assets);
    std::vector<std::pair<Image, int>> half[2], all;
    std::string seeds;
    auto t0 = std::chrono::steady_clock::now();
    uint64_t rays = 0;
    for (uint32_t b = 0; b < s.batches; ++b) {
        PathTracerOptions o;
        o.spp = per;
        o.seed = s.seed + b;
        o.max_depth = s.max_depth;
        o.threads = s.threads;
        o.progress = progress;
        PathTracerStats st;
        Image img = render_path_traced(embree, scene, assets, o, &st);
        rays += st.rays();
        half[b < s.batches / 2 ? 0 : 1].emplace_back(img, int(per));
        all.emplace_back(std::move(img), int(per));
        seeds += (seeds.empty() ? "" : ",") + std::to_string(o.seed);
        spdlog::info("  batch {}/{} (seed {}) done", b + 1, s.batches, o.seed);
    }
    out.time_s = seconds_since(t0);
    const Image a = merge_batches(half[0]), b = merge_batches(half[1]);
    out.halves_relmse = compute_metrics(a, b, "first half of the batches", "second half").relmse;
    out.noise = out.halves_relmse / 4.0;
    Image merged = merge_batches(all);
    fs::create_directories(dir);
    write_exr(out.file, merged,
              {{"kind", "path"}, {"scene", scene.name}, {"scene_hash", hash}, {"spp", std::to_string(s.spp)},
               {"batches", std::to_string(s.batches)}, {"seeds", seeds}, {"max_depth", std::to_string(s.max_depth)},
               {"time_s", fmt::format("{:.3f}", out.time_s)}, {"rays", std::to_string(rays)},
               {"halves_relmse", fmt::format("{:.6g}", out.halves_relmse)},
               {"noise_relmse", fmt::format("{:.6g}", out.noise)}},
              true);
    out.image = read_exr(out.file);  // the stored (half) image, so a rerun sees the same reference
    out.spp = s.spp;
    out.batches = s.batches;
    spdlog::info("path reference of '{}': {:.1f} s, noise relMSE {:.3g} -> {}", label, out.time_s, out.noise,
                 out.file.string());
    return out;
}

void write_visibility_table(const fs::path& file, const VisibilityReferenceTable& t) {
    if (t.scene_hash.size() != 16) fail_file(file.string(), "scene hash must be 16 hex digits");
    if (t.packed.size() != size_t(t.vertex_count) * t.stride) fail_file(file.string(), "table size mismatch");
    fs::create_directories(file.parent_path().empty() ? fs::path(".") : file.parent_path());
    const fs::path tmp = file.string() + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary);
        if (!f) fail_file(tmp.string(), "cannot write");
        f.write(kTableMagic, 8);
        const uint32_t head[4] = {kTableVersion, t.vertex_count, t.light_count, t.stride};
        f.write(reinterpret_cast<const char*>(head), sizeof(head));
        f.write(t.scene_hash.data(), 16);
        const double time_s = t.time_s;
        const uint64_t counts[2] = {t.rays, t.stopped};
        f.write(reinterpret_cast<const char*>(&time_s), 8);
        f.write(reinterpret_cast<const char*>(counts), sizeof(counts));
        f.write(reinterpret_cast<const char*>(t.packed.data()), std::streamsize(t.packed.size() * 4));
        if (!f) fail_file(tmp.string(), "write failed (disk full?)");
    }
    fs::rename(tmp, file);  // a crash mid-write never leaves a truncated cache entry
}

VisibilityReferenceTable read_visibility_table(const fs::path& file) {
    std::ifstream f(file, std::ios::binary);
    if (!f) fail_file(file.string(), "cannot open");
    char magic[8];
    uint32_t head[4];
    char hash[16];
    double time_s;
    uint64_t counts[2];
    f.read(magic, 8);
    f.read(reinterpret_cast<char*>(head), sizeof(head));
    f.read(hash, 16);
    f.read(reinterpret_cast<char*>(&time_s), 8);
    f.read(reinterpret_cast<char*>(counts), sizeof(counts));
    if (!f) fail_file(file.string(), "truncated header");
    if (std::memcmp(magic, kTableMagic, 8) != 0) fail_file(file.string(), "not a visibility table (bad magic)");
    if (head[0] != kTableVersion) fail_file(file.string(), "version {} (this build reads {})", head[0], kTableVersion);
    VisibilityReferenceTable t;
    t.vertex_count = head[1], t.light_count = head[2], t.stride = head[3];
    if (t.stride * 4 < t.light_count || t.stride > shader::MAX_LIGHTS)
        fail_file(file.string(), "stride {} cannot hold {} lights", t.stride, t.light_count);
    t.scene_hash.assign(hash, 16);
    t.time_s = time_s, t.rays = counts[0], t.stopped = counts[1];
    const uint64_t words = uint64_t(t.vertex_count) * t.stride;
    const uint64_t header = 8 + sizeof(head) + 16 + 8 + sizeof(counts);
    if (fs::file_size(file) != header + words * 4)
        fail_file(file.string(), "size {} bytes, the header says {}", fs::file_size(file), header + words * 4);
    t.packed.resize(words);
    f.read(reinterpret_cast<char*>(t.packed.data()), std::streamsize(words * 4));
    if (!f) fail_file(file.string(), "truncated table");
    t.cached = true;
    return t;
}

VisibilityTable unpack_visibility(const VisibilityReferenceTable& t) {
    VisibilityTable out;
    out.vertex_count = t.vertex_count;
    out.light_count = t.light_count;
    out.transmittance.resize(size_t(t.vertex_count) * t.light_count);
    for (uint32_t v = 0; v < t.vertex_count; ++v)
        for (uint32_t l = 0; l < t.light_count; ++l)
            out.transmittance[size_t(v) * t.light_count + l] =
                float((t.packed[size_t(v) * t.stride + l / 4] >> (8 * (l % 4))) & 0xffu) / 255.f;
    return out;
}

VisibilityReferenceTable visibility_reference_table(const Scene& scene, const SceneAssets& assets,
                                                    const fs::path& cache_dir, const std::string& label,
                                                    uint32_t threads, bool progress) {
    const std::string hash = scene_hash(scene);
    const fs::path file = cache_dir / fmt::format("{}-visibility-{}.slvt", label, hash);
    const uint32_t lights = uint32_t(frame_lights(scene, 0.f).size());
    uint64_t nv = 0;
    for (auto& g : assets.grooms) nv += g.vertex_count();
    if (fs::exists(file)) {
        VisibilityReferenceTable t = read_visibility_table(file);
        if (t.scene_hash != hash || t.vertex_count != nv || t.light_count != lights)
            fail_file(file.string(), "is for scene hash {} ({} vertices x {} lights); the scene is {} ({} x {})",
                      t.scene_hash, t.vertex_count, t.light_count, hash, nv, lights);
        spdlog::info("exact visibility of '{}': cached {}", label, file.string());
        return t;
    }
    VisibilityOptions vo;
    vo.threads = threads;
    vo.progress = progress;
    VisibilityStats st;
    VisibilityTable table = compute_exact_visibility(scene, assets, vo, &st);
    VisibilityReferenceTable t;
    t.vertex_count = table.vertex_count;
    t.light_count = table.light_count;
    t.stride = (table.light_count + 3) / 4;
    t.packed = pack_visibility(table, t.stride);
    t.scene_hash = hash;
    t.time_s = st.time_s + st.build_s;
    t.rays = st.rays;
    t.stopped = st.stopped;
    write_visibility_table(file, t);
    spdlog::info("exact visibility of '{}': {} rays ({} stopped early) in {:.1f} s -> {}", label, st.rays, st.stopped,
                 t.time_s, file.string());
    return t;
}

BakedSh truncate_baked_sh(const BakedSh& b, uint32_t order) {
    // Only unwindowed SH truncates to its lower-order bake: a window's factors depend on the
    // order, and sg and zonal fits are not per coefficient.
    if (b.basis != shader::BAKED_BASIS_SH || b.window != shader::BAKED_WINDOW_NONE)
        fail("truncate_baked_sh: a {} bake has no lower-order truncation", baked_basis_description(b));
    if (order < 1 || order > b.order) fail("truncate_baked_sh: order {} of a bake of order {}", order, b.order);
    BakedSh t = b;
    t.order = order;
    const uint32_t K = b.coefficient_count(), k = t.coefficient_count();
    const uint64_t n = b.vertex_count();
    t.coeffs.resize(n * k);
    for (uint64_t v = 0; v < n; ++v)
        for (uint32_t c = 0; c < k; ++c) t.coeffs[v * k + c] = b.coeffs[v * K + c];
    return t;
}

fs::path cached_baked_sh(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s, uint32_t max_order,
                         const fs::path& cache_dir, const std::string& label, double* bake_s) {
    const std::string geometry = fmt::format("{:016x}", baked_sh_geometry_hash(scene, assets));
    const uint32_t frame = baked_sh_bake_frame(scene, s);
    const bool plain_sh = s.basis == shader::BAKED_BASIS_SH && s.window == shader::BAKED_WINDOW_NONE;
    auto key_for = [&](uint32_t order) {
        // Geometry only: a bake sees neither lights nor camera, so scenes that differ in
        // those alone (hero and backlit) share it.
        std::string k = fmt::format("{}|rays={}|order={}|miss={}|mesh={}|seed={}|tracer={}", geometry, s.rays,
                                    order, s.miss_bias, s.mesh_crossings, s.seed, kReferenceRevision);
        // The frame the scene resolves the setting to: a world bake (frame 0, which is also
        // the strand frame of a static scene) keeps the key it had before frames existed, so
        // those cached files stay valid; a moving frame is another bake.
        if (frame != 0) k += fmt::format("|frame={}", frame);
        // Likewise the basis: unwindowed SH keeps the old key; every other basis adds its
        // own parameters (order is already in the key; 0 for sg).
        if (s.basis != shader::BAKED_BASIS_SH) k += fmt::format("|basis={}", baked_basis_name(s.basis));
        if (s.window != shader::BAKED_WINDOW_NONE) k += fmt::format("|window={}", baked_window_name(s.window));
        if (s.basis == shader::BAKED_BASIS_SG) k += fmt::format("|lobes={}|sharpness={}", s.lobes, s.sharpness);
        // Uncapped bakes keep the key they had before saturation existed.
        if (s.saturate > 0.f) k += fmt::format("|saturate={}", s.saturate);
        return cache_dir / fmt::format("bsh-{:016x}.bsh", fnv1a(k));
    };
    const fs::path want = key_for(s.order);
    if (!fs::exists(want)) {
        // Unwindowed SH is baked at the highest SH order asked for and truncated (max_order
        // may come from a sweep that also holds zonal orders: clamped to SH's range).
        const uint32_t bake_order =
            plain_sh ? std::max(s.order, std::min(max_order, kBakedShMaxOrder)) : s.order;
        const fs::path full = key_for(bake_order);
        BakedSh b;
        if (fs::exists(full)) {
            b = read_baked_sh(full);
            if (b.frame != frame)
                fail_file(full.string(), "cached bake is in the {} frame, its key says {}: delete it to re-bake",
                          baked_sh_frame_description(b.frame), baked_sh_frame_description(frame));
            BakedShSettings bs = s;
            bs.order = bake_order;
            if (!same_baked_basis(b, bs))
                fail_file(full.string(), "cached bake is {}, its key says another basis: delete it to re-bake",
                          baked_basis_description(b));
        } else {
            BakedShSettings bs = s;
            bs.order = bake_order;
            BakedSh basis;
            set_baked_basis(basis, bs);
            spdlog::info("baked-sh bake of '{}' ({}, rays {}, miss bias {}) cached as {}", label,
                         baked_basis_description(basis), bs.rays, bs.miss_bias, full.string());
            BakeStats st;
            b = bake_baked_sh(scene, assets, bs, &st);
            fs::create_directories(cache_dir);
            write_baked_sh(full, b);
        }
        if (bake_order != s.order) write_baked_sh(want, truncate_baked_sh(b, s.order));
    }
    if (bake_s) *bake_s = read_baked_sh(want).bake_s;
    return want;
}

Image downsample_box(const Image& img, int width, int height, const std::string& name) {
    if (width <= 0 || height <= 0 || img.width % width != 0 || img.height % height != 0 ||
        img.width / width != img.height / height)
        fail("{} is {}x{}: cannot box-filter it to {}x{} (needs one integer factor)", name, img.width, img.height,
             width, height);
    const int f = img.width / width;
    if (f == 1) return img;
    Image out(width, height, img.channels);
    const float w = 1.f / float(f * f);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < img.channels; ++c) {
                float s = 0.f;
                for (int j = 0; j < f; ++j)
                    for (int i = 0; i < f; ++i) s += img.at(x * f + i, y * f + j, c);
                out.at(x, y, c) = s * w;
            }
    return out;
}

}  // namespace strandlab
