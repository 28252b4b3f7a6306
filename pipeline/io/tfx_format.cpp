// TressFX .tfx (shared/reference/FORMATS.md): version 4.0 binary (160-byte header, arrays
// at offsets) and version 2.0 text (keyword lines, then strand blocks). Both hold guide
// strands; followers are generated later from the scene's `followers` block.
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>

#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {

constexpr size_t kTfx4HeaderSize = 160;

bool looks_like_text(const std::vector<uint8_t>& bytes) {
    size_t i = 0;
    while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
    static constexpr std::string_view kKeyword = "version";
    if (bytes.size() - i < kKeyword.size()) return false;
    return std::string_view(reinterpret_cast<const char*>(bytes.data() + i), kKeyword.size()) == kKeyword;
}

// Checks an optional array (offset 0 = absent) lies after the header and inside the file.
void check_array(const io_detail::ByteReader& in, uint32_t offset, uint64_t count, uint64_t item_size,
                 const char* what) {
    if (offset == 0) return;
    if (offset < kTfx4HeaderSize)
        fail_file(in.file(), "{} offset {} overlaps the {}-byte header", what, offset, kTfx4HeaderSize);
    if (offset > in.size() || count > (in.size() - offset) / item_size)
        fail_file(in.file(), "file is truncated: {} at offset {} needs {} x {} bytes, the file has {}", what, offset,
                  count, item_size, in.size());
}

Groom load_tfx4(const std::vector<uint8_t>& bytes, const std::string& file) {
    io_detail::ByteReader in(bytes, file);
    if (bytes.size() < kTfx4HeaderSize)
        fail_file(file, "file is truncated: the TressFX 4.0 header needs {} bytes, the file has {}", kTfx4HeaderSize,
                  bytes.size());
    const float version = in.read<float>("version");
    if (!(version >= 4.0f && version < 5.0f))
        fail_file(file, "wrong signature: unsupported TressFX version {} (expected 4.0 binary or 2.0 text)", version);
    const uint32_t strands = in.read<uint32_t>("numHairStrands");
    const uint32_t per_strand = in.read<uint32_t>("numVerticesPerStrand");
    const uint32_t off_pos = in.read<uint32_t>("offsetVertexPosition");
    const uint32_t off_strand_uv = in.read<uint32_t>("offsetStrandUV");
    const uint32_t off_vertex_uv = in.read<uint32_t>("offsetVertexUV");
    const uint32_t off_thickness = in.read<uint32_t>("offsetStrandThickness");
    const uint32_t off_color = in.read<uint32_t>("offsetVertexColor");

    if (strands == 0) fail_file(file, "file has no strands (numHairStrands is 0)");
    if (per_strand < 2) fail_file(file, "numVerticesPerStrand is {}; a strand needs at least 2 vertices", per_strand);
    if (off_pos == 0) fail_file(file, "file has no vertex positions (offsetVertexPosition is 0)");
    const uint64_t vertices = uint64_t(strands) * per_strand;
    if (vertices >= (uint64_t(1) << 32)) fail_file(file, "{} vertices are more than strandlab can index", vertices);
    check_array(in, off_pos, vertices, 16, "vertex positions");
    check_array(in, off_strand_uv, strands, 8, "strand UVs");
    check_array(in, off_vertex_uv, vertices, 8, "vertex UVs");
    check_array(in, off_thickness, strands, 4, "strand thickness");
    check_array(in, off_color, vertices, 16, "vertex colours");

    in.seek(off_pos, "vertex positions");
    const std::vector<float> xyzw = in.read_array<float>(vertices * 4, "vertex positions");
    Groom g;
    g.positions.resize(vertices);
    for (uint64_t v = 0; v < vertices; ++v) {
        // w is the inverse mass (0 = pinned root): simulation data, not geometry.
        g.positions[v] = glm::vec3(xyzw[4 * v], xyzw[4 * v + 1], xyzw[4 * v + 2]);
        if (!finite(g.positions[v]))
            fail_file(file, "vertex {} of strand {} is not finite (NaN or Inf)", v % per_strand, v / per_strand);
    }
    g.strand_offsets.resize(size_t(strands) + 1);
    for (uint32_t s = 0; s <= strands; ++s) g.strand_offsets[s] = s * per_strand;
    g.format = "tfx4";
    return g;
}

// --- 2.0 text ------------------------------------------------------------------------

struct TextLine {
    size_t number;                      // 1-based, for messages
    std::vector<std::string_view> tokens;
};

std::vector<TextLine> split_lines(std::string_view text) {
    std::vector<TextLine> lines;
    size_t number = 0, start = 0;
    while (start <= text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        ++number;
        std::string_view line = text.substr(start, end - start);
        TextLine l{number, {}};
        size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            size_t j = i;
            while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
            if (j > i) l.tokens.push_back(line.substr(i, j - i));
            i = j;
        }
        if (!l.tokens.empty()) lines.push_back(std::move(l));
        start = end + 1;
    }
    return lines;
}

class TextParser {
public:
    TextParser(const std::string& file) : file_(file) {}

    float number(const TextLine& l, size_t i, const char* what) const {
        if (i >= l.tokens.size()) fail_file(file_, "line {}: {} is missing", l.number, what);
        float v = 0;
        const std::string_view t = l.tokens[i];
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
            fail_file(file_, "line {}: {} '{}' is not a number", l.number, what, t);
        if (!std::isfinite(v)) fail_file(file_, "line {}: {} is not finite (NaN or Inf)", l.number, what);
        return v;
    }

    uint64_t count(const TextLine& l, size_t i, const char* what) const {
        if (i >= l.tokens.size()) fail_file(file_, "line {}: {} is missing", l.number, what);
        uint64_t v = 0;
        const std::string_view t = l.tokens[i];
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
            fail_file(file_, "line {}: {} '{}' is not a non-negative integer", l.number, what, t);
        return v;
    }

    glm::vec3 vec3(const TextLine& l, size_t i, const char* what) const {
        if (l.tokens.size() != i + 3)
            fail_file(file_, "line {}: {} needs 3 numbers, found {}", l.number, what, l.tokens.size() - i);
        return {number(l, i, what), number(l, i + 1, what), number(l, i + 2, what)};
    }

private:
    const std::string& file_;
};

// Rotation convention (assumed, as DirectXMath's roll-pitch-yaw that the TressFX 2 SDK
// used): radians, applied about Z, then X, then Y.
glm::mat3 euler_rotation(const glm::vec3& r) {
    const glm::mat4 rx = glm::rotate(glm::mat4(1.0f), r.x, glm::vec3(1, 0, 0));
    const glm::mat4 ry = glm::rotate(glm::mat4(1.0f), r.y, glm::vec3(0, 1, 0));
    const glm::mat4 rz = glm::rotate(glm::mat4(1.0f), r.z, glm::vec3(0, 0, 1));
    return glm::mat3(ry * rx * rz);
}

Groom load_tfx2(const std::vector<uint8_t>& bytes, const std::string& file) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (text.find('\0') != std::string_view::npos) fail_file(file, "text TressFX file contains a NUL byte");
    const std::vector<TextLine> lines = split_lines(text);
    const TextParser p(file);

    Groom g;
    g.format = "tfx2";
    g.strand_offsets.push_back(0);
    float scale = 1.0f;
    glm::vec3 rotation(0.0f), translation(0.0f);
    bool has_num_strands = false;
    uint64_t num_strands = 0;
    size_t i = 0;
    while (i < lines.size()) {
        const TextLine& l = lines[i++];
        const std::string_view key = l.tokens[0];
        if (key == "version") {
            const float v = p.number(l, 1, "version");
            if (!(v >= 2.0f && v < 3.0f))
                fail_file(file, "line {}: unsupported text TressFX version {} (expected 2.0)", l.number, v);
        } else if (key == "scale") {
            scale = p.number(l, 1, "scale");
        } else if (key == "rotation") {
            rotation = p.vec3(l, 1, "rotation");
        } else if (key == "translation") {
            translation = p.vec3(l, 1, "translation");
        } else if (key == "numFollowHairsPerGuideHair") {
            const uint64_t n = p.count(l, 1, "numFollowHairsPerGuideHair");
            if (n > std::numeric_limits<uint32_t>::max())
                fail_file(file, "line {}: numFollowHairsPerGuideHair {} is out of range", l.number, n);
            g.follow_per_guide = static_cast<uint32_t>(n);
        } else if (key == "maxRadiusAroundGuideHair") {
            g.follow_radius = p.number(l, 1, "maxRadiusAroundGuideHair");
            if (g.follow_radius < 0)
                fail_file(file, "line {}: maxRadiusAroundGuideHair is negative", l.number);
        } else if (key == "numStrands") {
            num_strands = p.count(l, 1, "numStrands");
            has_num_strands = true;
        } else if (key == "strand") {
            // strand I numVerts V texcoord U V
            const size_t index = g.strand_count();
            if (l.tokens.size() < 4 || l.tokens[2] != "numVerts")
                fail_file(file, "line {}: expected 'strand I numVerts V texcoord U V'", l.number);
            if (p.count(l, 1, "strand index") != index)
                fail_file(file, "line {}: strand index {} out of order (expected {})", l.number, l.tokens[1], index);
            const uint64_t n = p.count(l, 3, "numVerts");
            if (n < 2) fail_file(file, "line {}: strand {} has {} vertex(es); a strand needs at least 2", l.number,
                                 index, n);
            if (has_num_strands && index >= num_strands)
                fail_file(file, "line {}: strand {} exceeds numStrands {}", l.number, index, num_strands);
            if (n > lines.size() - i)
                fail_file(file, "file is truncated: strand {} declares {} vertices but only {} lines follow", index,
                          n, lines.size() - i);
            for (uint64_t v = 0; v < n; ++v) g.positions.push_back(p.vec3(lines[i++], 0, "vertex position"));
            if (g.positions.size() >= (uint64_t(1) << 32))
                fail_file(file, "too many vertices for strandlab to index");
            g.strand_offsets.push_back(static_cast<uint32_t>(g.positions.size()));
        }
        // Other keywords (bothEndsImmovable, maxNumVerticesInStrand, tipSeparationFactor,
        // "is sorted", ...) tune TressFX's simulation and are not needed here.
    }
    if (g.strand_count() == 0) fail_file(file, "file has no strands");
    if (has_num_strands && g.strand_count() != num_strands)
        fail_file(file, "file is truncated: numStrands says {} strands, the file holds {}", num_strands,
                  g.strand_count());

    const glm::mat3 r = euler_rotation(rotation);
    for (glm::vec3& pos : g.positions) pos = translation + r * (scale * pos);
    return g;
}

}  // namespace

Groom load_tfx(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::vector<uint8_t> bytes = io_detail::read_file_bytes(path);
    Groom g = looks_like_text(bytes) ? load_tfx2(bytes, file) : load_tfx4(bytes, file);
    g.name = path.stem().string();
    g.source = file;
    g.guides = true;
    g.validate(file);
    return g;
}

}  // namespace strandlab
