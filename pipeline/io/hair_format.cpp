// Cem Yuksel's .hair format (shared/reference/FORMATS.md): a 128-byte header, then the
// arrays whose flag bits are set, in a fixed order. The size is fully determined by the
// header, so a file that is shorter or longer than that is rejected.
#include <cmath>

#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {
constexpr uint32_t kHasSegments = 1u << 0;
constexpr uint32_t kHasPoints = 1u << 1;
constexpr uint32_t kHasThickness = 1u << 2;
constexpr uint32_t kHasTransparency = 1u << 3;
constexpr uint32_t kHasColor = 1u << 4;
constexpr size_t kHeaderSize = 128;
}  // namespace

Groom load_hair(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::vector<uint8_t> bytes = io_detail::read_file_bytes(path);
    io_detail::ByteReader in(bytes, file);
    if (bytes.size() < kHeaderSize)
        fail_file(file, "file is truncated: the .hair header needs {} bytes, the file has {}", kHeaderSize,
                  bytes.size());
    char signature[4];
    std::memcpy(signature, bytes.data(), 4);
    if (std::memcmp(signature, "HAIR", 4) != 0) fail_file(file, "wrong signature: not a .hair file (expected \"HAIR\")");
    in.seek(4, "header");
    const uint32_t strands = in.read<uint32_t>("strand count");
    const uint32_t points = in.read<uint32_t>("point count");
    const uint32_t flags = in.read<uint32_t>("flags");
    const uint32_t default_segments = in.read<uint32_t>("default segment count");
    in.seek(kHeaderSize, "arrays");

    if (strands == 0) fail_file(file, "file has no strands");
    if (!(flags & kHasPoints)) fail_file(file, "file has no points array (flag bit 1 is clear)");

    // Before allocating per strand: every strand needs at least 2 points (and a segment count).
    in.require(strands, (flags & kHasSegments ? 2 : 0) + 2 * 12, "the strands the header declares");
    // Segments per strand: points per strand are segments + 1.
    std::vector<uint32_t> counts(strands);
    if (flags & kHasSegments) {
        const std::vector<uint16_t> segments = in.read_array<uint16_t>(strands, "segments array");
        for (uint32_t s = 0; s < strands; ++s) counts[s] = uint32_t(segments[s]) + 1;
    } else {
        if (default_segments >= (1u << 16))
            fail_file(file, "default segment count {} is out of range", default_segments);
        for (uint32_t s = 0; s < strands; ++s) counts[s] = default_segments + 1;
    }
    uint64_t total = 0;
    for (uint32_t s = 0; s < strands; ++s) {
        if (counts[s] < 2) fail_file(file, "strand {} has one vertex (0 segments); a strand needs at least 2", s);
        total += counts[s];
    }
    if (total != points)
        fail_file(file, "point count mismatch: the header says {} points, the segments add up to {}", points, total);

    const std::vector<float> xyz = in.read_array<float>(uint64_t(points) * 3, "points array");
    std::vector<float> thickness;
    if (flags & kHasThickness) thickness = in.read_array<float>(points, "thickness array");
    // Transparency and colour are not used by strandlab; only their sizes are checked.
    if (flags & kHasTransparency) in.read_array<float>(points, "transparency array");
    if (flags & kHasColor) in.read_array<float>(uint64_t(points) * 3, "colour array");
    if (in.remaining() != 0)
        fail_file(file, "{} unexpected trailing bytes after the arrays the header declares", in.remaining());

    Groom g;
    g.name = path.stem().string();
    g.source = file;
    g.format = "hair";
    g.positions.resize(points);
    for (uint32_t v = 0; v < points; ++v) {
        g.positions[v] = glm::vec3(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
        if (!finite(g.positions[v])) fail_file(file, "point {} is not finite (NaN or Inf)", v);
    }
    g.strand_offsets.resize(size_t(strands) + 1);
    g.strand_offsets[0] = 0;
    for (uint32_t s = 0; s < strands; ++s) g.strand_offsets[s + 1] = g.strand_offsets[s] + counts[s];
    if (!thickness.empty()) {
        // The .hair thickness is a width across the strand (diameter-like); Groom::thickness
        // is a radius, so store half of it.
        g.thickness.resize(points);
        for (uint32_t v = 0; v < points; ++v) {
            if (!std::isfinite(thickness[v])) fail_file(file, "thickness of point {} is not finite (NaN or Inf)", v);
            g.thickness[v] = 0.5f * thickness[v];
        }
    }
    // Without a thickness array the groom stays uniform (thickness empty): the scene's
    // material radius applies, not the file's default thickness.
    g.validate(file);
    return g;
}

}  // namespace strandlab
