#include "pipeline/core/sdf_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "pipeline/core/closest_triangle.h"
#include "pipeline/core/error.h"

namespace strandlab {

float DenseSdf::sample(const glm::vec3& p) const {
    glm::vec3 g = glm::clamp((p - origin) / voxel - 0.5f, glm::vec3(0.f), glm::vec3(dims) - 1.f);
    glm::uvec3 i0 = glm::min(glm::uvec3(g), dims - 2u);
    glm::vec3 f = g - glm::vec3(i0);
    auto at = [&](uint32_t x, uint32_t y, uint32_t z) { return values[x + dims.x * (y + size_t(dims.y) * z)]; };
    float c[2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            c[dz][dy] = glm::mix(at(i0.x, i0.y + dy, i0.z + dz), at(i0.x + 1, i0.y + dy, i0.z + dz), f.x);
    return glm::mix(glm::mix(c[0][0], c[0][1], f.y), glm::mix(c[1][0], c[1][1], f.y), f.z);
}

glm::vec3 DenseSdf::gradient(const glm::vec3& p) const {
    float h = 0.5f * voxel;
    return glm::vec3(sample(p + glm::vec3(h, 0, 0)) - sample(p - glm::vec3(h, 0, 0)),
                     sample(p + glm::vec3(0, h, 0)) - sample(p - glm::vec3(0, h, 0)),
                     sample(p + glm::vec3(0, 0, h)) - sample(p - glm::vec3(0, 0, h))) /
           (2.f * h);
}

std::vector<glm::vec4> DenseSdf::with_gradient() const {
    std::vector<glm::vec4> out(values.size());
    for (uint32_t k = 0; k < dims.z; ++k)
        for (uint32_t j = 0; j < dims.y; ++j)
            for (uint32_t i = 0; i < dims.x; ++i) {
                size_t v = i + dims.x * (j + size_t(dims.y) * k);
                glm::vec3 centre = origin + (glm::vec3(i, j, k) + 0.5f) * voxel;
                out[v] = glm::vec4(values[v], gradient(centre));
            }
    return out;
}

SdfLayout sdf_layout(const Bounds& region, uint32_t resolution, float band) {
    if (region.empty()) fail("sdf: empty region");
    if (resolution < 8 || resolution > 512) fail("sdf: resolution {} is outside 8..512", resolution);
    glm::vec3 ext = region.extent();
    float longest = std::max({ext.x, ext.y, ext.z, 1e-4f});
    SdfLayout l;
    l.voxel = longest / float(resolution - 4);
    l.band = band > 0.f ? band : 4.f * l.voxel;
    glm::vec3 pad(2.f * l.voxel + l.band);
    glm::vec3 lo = region.lo - pad, hi = region.hi + pad;
    l.dims = glm::max(glm::uvec3(glm::ceil((hi - lo) / l.voxel)), glm::uvec3(2));
    l.origin = lo;
    return l;
}

DenseSdf compute_sdf_cpu(const Mesh& mesh, const SdfLayout& l) {
    DenseSdf s;
    s.origin = l.origin;
    s.voxel = l.voxel;
    s.dims = l.dims;
    s.band = l.band;
    s.source = "cpu";
    s.values.assign(size_t(l.dims.x) * l.dims.y * l.dims.z, l.band);
    TriangleGrid grid(mesh);
    // Inside/outside per row by crossing parity of a ray along +x; the row is nudged off the
    // voxel centres by an irrational fraction so it does not pass through edges or vertices.
    const size_t nt = mesh.triangle_count();
    for (uint32_t k = 0; k < l.dims.z; ++k)
        for (uint32_t j = 0; j < l.dims.y; ++j) {
            float y = l.origin.y + (j + 0.5f) * l.voxel + 1.3e-5f * l.voxel * 0.61803f;
            float z = l.origin.z + (k + 0.5f) * l.voxel + 1.7e-5f * l.voxel * 0.41421f;
            std::vector<float> xs;
            for (size_t t = 0; t < nt; ++t) {
                const glm::vec3 &a = mesh.positions[mesh.indices[3 * t]], &b = mesh.positions[mesh.indices[3 * t + 1]],
                                &c = mesh.positions[mesh.indices[3 * t + 2]];
                if (std::max({a.y, b.y, c.y}) < y || std::min({a.y, b.y, c.y}) > y) continue;
                if (std::max({a.z, b.z, c.z}) < z || std::min({a.z, b.z, c.z}) > z) continue;
                // Barycentrics of (y, z) in the triangle's projection onto the yz plane.
                double d = double(b.y - a.y) * (c.z - a.z) - double(c.y - a.y) * (b.z - a.z);
                if (d == 0.0) continue;
                double u = (double(y - a.y) * (c.z - a.z) - double(c.y - a.y) * (z - a.z)) / d;
                double v = (double(b.y - a.y) * (z - a.z) - double(y - a.y) * (b.z - a.z)) / d;
                if (u < 0 || v < 0 || u + v > 1) continue;
                xs.push_back(float(a.x + u * (b.x - a.x) + v * (c.x - a.x)));
            }
            std::sort(xs.begin(), xs.end());
            size_t crossed = 0;
            for (uint32_t i = 0; i < l.dims.x; ++i) {
                float x = l.origin.x + (i + 0.5f) * l.voxel;
                while (crossed < xs.size() && xs[crossed] < x) ++crossed;
                glm::vec3 p(x, l.origin.y + (j + 0.5f) * l.voxel, l.origin.z + (k + 0.5f) * l.voxel);
                ClosestHit h = grid.closest(p, l.band);
                float d = h.triangle >= 0 ? std::min(h.distance, l.band) : l.band;
                s.values[i + l.dims.x * (j + size_t(l.dims.y) * k)] = (crossed & 1) ? -d : d;
            }
        }
    return s;
}

DenseSdf build_sdf(const Mesh& mesh, const SdfLayout& layout, const SdfBuilder& builder) {
    return builder ? builder(mesh, layout) : compute_sdf_cpu(mesh, layout);
}

namespace {
constexpr char kMagic[8] = {'S', 'L', 'S', 'D', 'F', '0', '0', '1'};
}

void write_sdf(const std::filesystem::path& file, const DenseSdf& s) {
    std::ofstream out(file, std::ios::binary);
    if (!out) fail_file(file.string(), "cannot open for writing");
    uint32_t dims[3] = {s.dims.x, s.dims.y, s.dims.z};
    float head[5] = {s.origin.x, s.origin.y, s.origin.z, s.voxel, s.band};
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(dims), sizeof(dims));
    out.write(reinterpret_cast<const char*>(head), sizeof(head));
    out.write(reinterpret_cast<const char*>(s.values.data()), std::streamsize(s.values.size() * 4));
    if (!out) fail_file(file.string(), "write failed");
}

DenseSdf read_sdf(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail_file(file.string(), "cannot open the SDF file");
    char magic[8];
    uint32_t dims[3];
    float head[5];
    in.read(magic, 8);
    in.read(reinterpret_cast<char*>(dims), sizeof(dims));
    in.read(reinterpret_cast<char*>(head), sizeof(head));
    if (!in || std::memcmp(magic, kMagic, 8) != 0) fail_file(file.string(), "not an SDF file (expected the SLSDF001 header)");
    for (uint32_t d : dims)
        if (d < 2 || d > 1024) fail_file(file.string(), "grid dimension {} is outside 2..1024", d);
    for (float h : head)
        if (!std::isfinite(h)) fail_file(file.string(), "non-finite grid origin, voxel size or band");
    if (!(head[3] > 0.f) || !(head[4] > 0.f)) fail_file(file.string(), "voxel size and band must be > 0");
    DenseSdf s;
    s.dims = {dims[0], dims[1], dims[2]};
    s.origin = {head[0], head[1], head[2]};
    s.voxel = head[3];
    s.band = head[4];
    s.source = "file";
    s.values.resize(size_t(dims[0]) * dims[1] * dims[2]);
    in.read(reinterpret_cast<char*>(s.values.data()), std::streamsize(s.values.size() * 4));
    if (in.gcount() != std::streamsize(s.values.size() * 4))
        fail_file(file.string(), "truncated: expected {} voxels", s.values.size());
    in.peek();
    if (!in.eof()) fail_file(file.string(), "trailing bytes after {} voxels", s.values.size());
    for (float v : s.values)
        if (!std::isfinite(v)) fail_file(file.string(), "non-finite distance value");
    return s;
}

}  // namespace strandlab
