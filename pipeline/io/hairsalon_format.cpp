// USC-HairSalon .data (shared/reference/FORMATS.md): int32 strand count, then per strand an
// int32 vertex count and that many float3. Strands with 0 or 1 vertex are empty roots of
// the scalp grid: skipped, but they still count towards the declared strand count.
#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

Groom load_hairsalon(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::vector<uint8_t> bytes = io_detail::read_file_bytes(path);
    io_detail::ByteReader in(bytes, file);
    const int32_t count = in.read<int32_t>("strand count");
    if (count < 0) fail_file(file, "strand count {} is negative", count);
    if (count == 0) fail_file(file, "file has no strands (strand count is 0)");
    // Every strand needs at least its int32 vertex count.
    in.require(uint64_t(count), 4, "the strands the header declares");

    Groom g;
    g.name = path.stem().string();
    g.source = file;
    g.format = "data";
    g.strand_offsets.push_back(0);
    for (int32_t s = 0; s < count; ++s) {
        const int32_t n = in.read<int32_t>("vertex count");
        if (n < 0) fail_file(file, "strand {} has a negative vertex count ({})", s, n);
        const std::vector<float> xyz = in.read_array<float>(uint64_t(n) * 3, "strand vertices");
        if (n < 2) continue;  // empty root
        for (int32_t v = 0; v < n; ++v) {
            const glm::vec3 p(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
            if (!finite(p)) fail_file(file, "vertex {} of strand {} is not finite (NaN or Inf)", v, s);
            g.positions.push_back(p);
        }
        if (g.positions.size() >= (uint64_t(1) << 32)) fail_file(file, "too many vertices for strandlab to index");
        g.strand_offsets.push_back(static_cast<uint32_t>(g.positions.size()));
    }
    if (in.remaining() != 0)
        fail_file(file, "{} unexpected trailing bytes after the {} declared strands", in.remaining(), count);
    if (g.strand_count() == 0) fail_file(file, "file has no strands with 2 or more vertices");
    g.validate(file);
    return g;
}

}  // namespace strandlab
