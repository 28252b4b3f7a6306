#include "methods/baked_sh_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <spdlog/spdlog.h>

#include "methods/strand_frame.h"
#include "pipeline/core/error.h"

namespace strandlab {

namespace {

constexpr char kMagic[8] = {'S', 'L', 'B', 'A', 'K', 'S', 'H', '\0'};

constexpr uint64_t kFnvBasis = 14695981039346656037ull, kFnvPrime = 1099511628211ull;

void fnv(uint64_t& h, const void* data, size_t n) {
    auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= kFnvPrime;
    }
}

// Little-endian byte writer / bounds-checked reader (the build targets little-endian x86-64
// and ARM64, so values are copied as they lie in memory).
struct Writer {
    std::vector<char> bytes;
    template <typename T>
    void put(const T& v) {
        const char* p = reinterpret_cast<const char*>(&v);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
};

struct Reader {
    const std::vector<char>& bytes;
    const std::string& where;
    size_t at = 0;
    template <typename T>
    T get(const char* what) {
        if (bytes.size() - at < sizeof(T)) fail_file(where, "truncated: file ends inside the header ({})", what);
        T v;
        std::memcpy(&v, bytes.data() + at, sizeof(T));
        at += sizeof(T);
        return v;
    }
};

}  // namespace

uint64_t BakedSh::vertex_count() const {
    return std::accumulate(groom_vertices.begin(), groom_vertices.end(), uint64_t(0));
}

void sh_basis(uint32_t order, const glm::vec3& d, float* y) {
    // Real SH constants: sqrt((2l+1)/(4 pi) (l-|m|)!/(l+|m|)!) with the usual sqrt(2) for m != 0.
    y[0] = 0.282094792f;
    if (order < 2) return;
    y[1] = 0.488602512f * d.y;
    y[2] = 0.488602512f * d.z;
    y[3] = 0.488602512f * d.x;
    if (order < 3) return;
    y[4] = 1.092548431f * d.x * d.y;
    y[5] = 1.092548431f * d.y * d.z;
    y[6] = 0.315391565f * (3.f * d.z * d.z - 1.f);
    y[7] = 1.092548431f * d.x * d.z;
    y[8] = 0.546274215f * (d.x * d.x - d.y * d.y);
}

float sh_window_factor(uint32_t window, uint32_t order, uint32_t l) {
    using namespace shader;
    if (window == BAKED_WINDOW_NONE || l == 0) return 1.f;
    const double x = M_PI * double(l) / double(order);
    if (window == BAKED_WINDOW_HANNING) return float(0.5 * (1.0 + std::cos(x)));
    if (window == BAKED_WINDOW_LANCZOS) return float(std::sin(x) / x);
    fail("sh_window_factor: unknown window {}", window);
}

float sh_eval_clamped(uint32_t order, const float* c, const glm::vec3& d) {
    float y[kBakedShMaxOrder * kBakedShMaxOrder];
    sh_basis(order, d, y);
    float n = 0.f;
    for (uint32_t k = 0; k < order * order; ++k) n += c[k] * y[k];
    return std::max(n, 0.f);
}

float baked_eval_clamped(const BakedSh& b, uint64_t v, const glm::vec3& d, const glm::vec3& t) {
    const uint32_t count = b.coefficient_count();
    float c[shader::BAKED_MAX_COEFFS] = {};
    for (uint32_t k = 0; k < count; ++k) c[k] = glm::unpackHalf1x16(b.coeffs[v * count + k]);
    return std::max(shader::baked_eval(b.basis, b.basis_size(), b.sharpness, c, d, t), 0.f);
}

const char* baked_basis_name(uint32_t basis) {
    static const char* names[] = {"sh", "sg", "zonal"};
    return basis < shader::BAKED_BASIS_COUNT ? names[basis] : "unknown";
}

const char* baked_window_name(uint32_t window) {
    static const char* names[] = {"none", "hanning", "lanczos"};
    return window < shader::BAKED_WINDOW_COUNT ? names[window] : "unknown";
}

uint32_t baked_basis_from_name(const std::string& name) {
    for (uint32_t b = 0; b < shader::BAKED_BASIS_COUNT; ++b)
        if (name == baked_basis_name(b)) return b;
    return shader::BAKED_BASIS_COUNT;
}

uint32_t baked_window_from_name(const std::string& name) {
    for (uint32_t w = 0; w < shader::BAKED_WINDOW_COUNT; ++w)
        if (name == baked_window_name(w)) return w;
    return shader::BAKED_WINDOW_COUNT;
}

std::string baked_basis_description(const BakedSh& b) {
    if (b.basis == shader::BAKED_BASIS_SG) return fmt::format("sg {} lobes sharpness {}", b.lobes, b.sharpness);
    if (b.basis == shader::BAKED_BASIS_ZONAL) return fmt::format("zonal order {}", b.order);
    std::string s = fmt::format("sh order {}", b.order);
    if (b.window != shader::BAKED_WINDOW_NONE) s += fmt::format(" {}", baked_window_name(b.window));
    return s;
}

// Why a basis description cannot be stored or was not read right; empty when it is valid.
std::string baked_basis_problem(const BakedSh& b) {
    using namespace shader;
    if (b.basis >= BAKED_BASIS_COUNT) return fmt::format("unknown basis {} (0 sh, 1 sg, 2 zonal)", b.basis);
    if (b.window >= BAKED_WINDOW_COUNT) return fmt::format("unknown SH window {} (0 none, 1 hanning, 2 lanczos)", b.window);
    if (b.basis != BAKED_BASIS_SH && b.window != BAKED_WINDOW_NONE)
        return fmt::format("window {} on basis {} (windows are for sh only)", b.window, baked_basis_name(b.basis));
    if (b.basis == BAKED_BASIS_SG) {
        if (b.order != 0) return fmt::format("sg basis with order {} (must be 0)", b.order);
        if (b.lobes < 1 || b.lobes > BAKED_SG_MAX_LOBES)
            return fmt::format("sg basis with {} lobes (supported: 1 to {})", b.lobes, BAKED_SG_MAX_LOBES);
        if (!std::isfinite(b.sharpness) || b.sharpness <= 0.f)
            return fmt::format("sg basis with sharpness {} (must be finite and > 0)", b.sharpness);
        return "";
    }
    if (b.lobes != 0 || b.sharpness != 0.f)
        return fmt::format("{} basis with lobes {} and sharpness {} (both must be 0)", baked_basis_name(b.basis),
                           b.lobes, b.sharpness);
    const uint32_t max = b.basis == BAKED_BASIS_SH ? BAKED_SH_MAX_ORDER : BAKED_ZONAL_MAX_ORDER;
    if (b.order < 1 || b.order > max)
        return fmt::format("{} order {} (supported: 1 to {})", baked_basis_name(b.basis), b.order, max);
    if (b.basis == BAKED_BASIS_ZONAL && b.frame != 0)
        return fmt::format("zonal basis with frame flags {} (zonal follows the tangent: must be 0)", b.frame);
    return "";
}

std::string baked_sh_scene_hash(const Scene& scene) {
    uint64_t h = kFnvBasis;
    const std::string s = scene.json.dump();
    fnv(h, s.data(), s.size());
    return fmt::format("{:016x}", h);
}

uint64_t baked_sh_geometry_hash(const Scene& scene, const SceneAssets& assets) {
    uint64_t h = kFnvBasis;
    for (size_t g = 0; g < assets.grooms.size(); ++g) {
        const Groom& gr = assets.grooms[g];
        const float radius = g < scene.grooms.size() ? scene.grooms[g].material.radius : 0.f;
        uint64_t n = gr.positions.size();
        fnv(h, &n, sizeof n);
        fnv(h, gr.positions.data(), gr.positions.size() * sizeof(glm::vec3));
        fnv(h, gr.strand_offsets.data(), gr.strand_offsets.size() * sizeof(uint32_t));
        if (gr.thickness.empty()) fnv(h, &radius, sizeof radius);
        else fnv(h, gr.thickness.data(), gr.thickness.size() * sizeof(float));
    }
    for (const Mesh& m : assets.meshes) {
        uint64_t n = m.positions.size();
        fnv(h, &n, sizeof n);
        fnv(h, m.positions.data(), m.positions.size() * sizeof(glm::vec3));
        fnv(h, m.indices.data(), m.indices.size() * sizeof(uint32_t));
    }
    return h;
}

void write_baked_sh(const std::filesystem::path& file, const BakedSh& b) {
    const std::string where = file.string();
    if (b.frame & ~shader::FRAME_ALL) fail_file(where, "cannot write frame flags {}", b.frame);
    if (const std::string problem = baked_basis_problem(b); !problem.empty()) fail_file(where, "cannot write: {}", problem);
    if (b.coeffs.size() != b.vertex_count() * b.coefficient_count())
        fail_file(where, "{} coefficients for {} vertices of {}", b.coeffs.size(), b.vertex_count(),
                  baked_basis_description(b));
    Writer w;
    w.bytes.insert(w.bytes.end(), kMagic, kMagic + 8);
    w.put(kBakedShVersion);
    w.put(b.order);
    w.put(b.coefficient_count());
    w.put(b.rays);
    w.put(b.frame);
    w.put(b.basis);
    w.put(b.window);
    w.put(b.lobes);
    w.put(b.sharpness);
    w.put(b.miss_bias);
    w.put(b.mesh_crossings);
    w.put(b.saturate);
    w.put(b.seed);
    w.put(b.vertex_count());
    w.put(b.bake_s);
    char hash[16] = {};
    std::memcpy(hash, b.scene_hash.data(), std::min<size_t>(16, b.scene_hash.size()));
    w.bytes.insert(w.bytes.end(), hash, hash + 16);
    w.put(b.geometry_hash);
    w.put(uint32_t(b.groom_vertices.size()));
    for (uint32_t n : b.groom_vertices) w.put(n);
    const char* c = reinterpret_cast<const char*>(b.coeffs.data());
    w.bytes.insert(w.bytes.end(), c, c + b.coeffs.size() * sizeof(uint16_t));

    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    if (!f) fail_file(where, "cannot open for writing");
    f.write(w.bytes.data(), std::streamsize(w.bytes.size()));
    f.close();
    if (!f) fail_file(where, "write failed");
}

BakedSh read_baked_sh(const std::filesystem::path& file) {
    const std::string where = file.string();
    std::ifstream f(file, std::ios::binary);
    if (!f) fail_file(where, "cannot open the baked SH file (run `strandlab bake SCENE --method baked-sh --out FILE`)");
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
        fail_file(where, "not a baked-sh file (wrong magic)");
    Reader r{bytes, where, 8};
    BakedSh b;
    uint32_t version = r.get<uint32_t>("version");
    if (version < 1 || version > kBakedShVersion)
        fail_file(where, "version {} (this build reads versions 1 to {})", version, kBakedShVersion);
    b.order = r.get<uint32_t>("order");
    uint32_t count = r.get<uint32_t>("coefficient count");
    b.rays = r.get<uint32_t>("rays");
    // Version 1 predates the frame: its directions are world space, which is frame 0.
    b.frame = version >= 2 ? r.get<uint32_t>("frame") : 0u;
    if (b.frame & ~shader::FRAME_ALL)
        fail_file(where, "unknown frame flags {} (known: 1 = skinned root frame, 2 = transport along the strand)",
                  b.frame);
    // Version 3 added the basis; older files are unwindowed SH (the struct's defaults).
    if (version >= 3) {
        b.basis = r.get<uint32_t>("basis");
        b.window = r.get<uint32_t>("window");
        b.lobes = r.get<uint32_t>("lobes");
        b.sharpness = r.get<float>("sharpness");
    }
    b.miss_bias = r.get<float>("miss_bias");
    b.mesh_crossings = r.get<float>("mesh_crossings");
    // Version 4 added the saturation floor; older files are uncapped.
    b.saturate = version >= 4 ? r.get<float>("saturate") : 0.f;
    b.seed = r.get<uint64_t>("seed");
    uint64_t vertices = r.get<uint64_t>("vertex count");
    b.bake_s = r.get<double>("bake seconds");
    if (const std::string problem = baked_basis_problem(b); !problem.empty()) {
        if (version < 3) fail_file(where, "SH order {} (supported: 1 to {})", b.order, kBakedShMaxOrder);
        fail_file(where, "{}", problem);
    }
    if (count != b.coefficient_count())
        fail_file(where, "{} coefficients per vertex for {}", count, baked_basis_description(b));
    if (b.rays == 0) fail_file(where, "baked with 0 rays per vertex");
    if (!std::isfinite(b.miss_bias) || !std::isfinite(b.mesh_crossings))
        fail_file(where, "non-finite miss_bias or mesh_crossings in the header");
    if (!(b.saturate >= 0.f && b.saturate < 1.f))
        fail_file(where, "saturate {} in the header is not a transmittance floor in [0, 1)", b.saturate);
    // Reported as the method's offline_s: NaN would reach the render JSON as null.
    if (!std::isfinite(b.bake_s) || b.bake_s < 0)
        fail_file(where, "bake seconds {} in the header is not a finite duration", b.bake_s);
    if (r.at + 16 > bytes.size()) fail_file(where, "truncated: file ends inside the header (scene hash)");
    b.scene_hash.assign(bytes.data() + r.at, 16);
    r.at += 16;
    b.geometry_hash = r.get<uint64_t>("geometry hash");
    uint32_t grooms = r.get<uint32_t>("groom count");
    if (uint64_t(grooms) * 4 > bytes.size() - r.at)
        fail_file(where, "truncated: {} groom vertex counts announced, {} bytes left", grooms, bytes.size() - r.at);
    for (uint32_t g = 0; g < grooms; ++g) b.groom_vertices.push_back(r.get<uint32_t>("groom vertex counts"));
    if (b.vertex_count() != vertices)
        fail_file(where, "groom vertex counts sum to {}, the header says {} vertices", b.vertex_count(), vertices);
    const uint64_t expect = uint64_t(r.at) + vertices * count * 2;
    if (vertices > (uint64_t(1) << 40) || bytes.size() != expect)
        fail_file(where, "{} bytes, expected {} for {} vertices x {} coefficients ({})", bytes.size(), expect, vertices,
                  count, bytes.size() < expect ? "truncated" : "trailing data");
    b.coeffs.resize(vertices * count);
    // A bake of no vertices has no coefficients: memcpy from/to a null pointer is undefined.
    if (!b.coeffs.empty()) std::memcpy(b.coeffs.data(), bytes.data() + r.at, b.coeffs.size() * sizeof(uint16_t));
    for (size_t i = 0; i < b.coeffs.size(); ++i)
        if ((b.coeffs[i] & 0x7c00u) == 0x7c00u)  // half exponent all ones: inf or NaN
            fail_file(where, "coefficient {} (vertex {}) is not finite", i % count, i / count);
    return b;
}

void check_baked_sh(const BakedSh& b, const Scene& scene, const SceneAssets& assets, const std::string& where) {
    if (b.groom_vertices.size() != assets.grooms.size())
        fail_file(where, "baked for {} grooms, the scene '{}' has {} (re-run `strandlab bake`)", b.groom_vertices.size(),
                  scene.name, assets.grooms.size());
    for (size_t g = 0; g < assets.grooms.size(); ++g)
        if (b.groom_vertices[g] != assets.grooms[g].vertex_count())
            fail_file(where, "vertex count mismatch: baked groom {} has {} vertices, groom '{}' of scene '{}' has {} "
                             "(re-run `strandlab bake`)",
                      g, b.groom_vertices[g], assets.grooms[g].name, scene.name, assets.grooms[g].vertex_count());
    if (b.geometry_hash != baked_sh_geometry_hash(scene, assets))
        fail_file(where, "baked for different geometry than scene '{}' (same vertex counts, different positions, "
                         "radii or meshes; re-run `strandlab bake`)", scene.name);
    if (b.scene_hash != baked_sh_scene_hash(scene))
        spdlog::info("{}: baked from a different scene JSON (hash {}, now {}); geometry matches, so it is used", where,
                     b.scene_hash, baked_sh_scene_hash(scene));
}

}  // namespace strandlab
