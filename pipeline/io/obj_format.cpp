// Wavefront OBJ through tinyobjloader: all shapes merged into one mesh, polygons
// triangulated. Positions keep the file's vertex numbering (so a head's vertex count is
// the file's); normals come from the file when every face corner names one, averaged per
// vertex, and are computed from the triangles otherwise. Materials are never read (the
// renderer's materials come from the scene file), so `mtllib` names nothing.
#include <tiny_obj_loader.h>

#include <string_view>

#include <spdlog/spdlog.h>

#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Whether `t` is a decimal number as tinyobj::tryParseDouble reads it: [+-] digits [. digits]
// [(e|E) [+-] digits], with a digit before the exponent.
bool is_obj_number(std::string_view t) {
    size_t i = 0, digits = 0;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    while (i < t.size() && is_digit(t[i])) ++i, ++digits;
    if (i < t.size() && t[i] == '.') {
        ++i;
        while (i < t.size() && is_digit(t[i])) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
        size_t exp_digits = 0;
        while (i < t.size() && is_digit(t[i])) ++i, ++exp_digits;
        if (exp_digits == 0) return false;
    }
    return i == t.size();
}

// tinyobjloader's number parser (tinyobj::tryParseDouble, 2.0.0rc10) accumulates an
// exponent in an int and overflows it (undefined behaviour, found by fuzz_obj) on ten or
// more significant exponent digits; its skin-weight lines (`vw`) cast a float joint id to
// int unchecked; and a token it cannot parse (`nan`, `inf`, a word) silently becomes 0, so
// `v 1 nan 0` loaded as (1, 0, 0). So before tinyobjloader sees the text: a number whose
// exponent has more than four significant digits (beyond any float: the value would be 0 or
// Inf) is refused naming its line, so is an argument of a `v` or `vn` line (the ones
// strandlab reads) that is not a decimal number, and `vw` lines, which strandlab never
// uses, become comments.
void guard_obj_text(std::string& text, const std::string& file) {
    size_t line_no = 0;
    for (size_t begin = 0; begin < text.size();) {
        size_t end = text.find_first_of("\n\r", begin);
        if (end == std::string::npos) end = text.size();
        ++line_no;
        size_t k = begin;
        while (k < end && is_blank(text[k])) ++k;
        size_t kw_end = k;
        while (kw_end < end && !is_blank(text[kw_end])) ++kw_end;
        const std::string_view keyword(text.data() + k, kw_end - k);
        if (keyword == "vw") text[k] = '#';
        if (keyword == "v" || keyword == "vn") {
            for (size_t t0 = kw_end; t0 < end;) {
                while (t0 < end && is_blank(text[t0])) ++t0;
                if (t0 == end || text[t0] == '#') break;  // a trailing comment
                size_t t1 = t0;
                while (t1 < end && !is_blank(text[t1])) ++t1;
                const std::string_view token(text.data() + t0, t1 - t0);
                if (!is_obj_number(token))
                    fail_file(file, "line {}: '{}' is not a finite decimal number", line_no,
                              token.substr(0, std::min<size_t>(token.size(), 40)));
                t0 = t1;
            }
        }
        // Only these keywords' arguments go through tryParseDouble.
        if (keyword == "v" || keyword == "vn" || keyword == "vt" || keyword == "vp" || keyword == "t") {
            for (size_t i = kw_end; i + 1 < end; ++i) {
                if ((text[i] != 'e' && text[i] != 'E') || i == 0 || !(is_digit(text[i - 1]) || text[i - 1] == '.'))
                    continue;
                size_t d = i + 1;
                if (d < end && (text[d] == '+' || text[d] == '-')) ++d;
                while (d < end && text[d] == '0') ++d;
                size_t digits = 0;
                while (d + digits < end && is_digit(text[d + digits])) ++digits;
                if (digits > 4) {
                    size_t t0 = i, t1 = d + digits;
                    while (t0 > begin && !is_blank(text[t0 - 1])) --t0;
                    std::string token = text.substr(t0, std::min<size_t>(t1 - t0, 40));
                    fail_file(file, "line {}: the exponent of '{}' is beyond any float", line_no, token);
                }
            }
        }
        begin = end + 1;
    }
}

}  // namespace

Mesh load_obj(const std::filesystem::path& path) {
    const std::string file = path.string();
    const std::vector<uint8_t> bytes = io_detail::read_file_bytes(path);
    std::string text(bytes.begin(), bytes.end());
    guard_obj_text(text, file);
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, std::string(), config)) {
        std::string why = reader.Error();
        while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
        fail_file(file, "cannot parse OBJ: {}", why.empty() ? "unknown error" : why);
    }
    if (!reader.Warning().empty()) spdlog::debug("{}: {}", file, reader.Warning());

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3;
    Mesh m;
    m.name = path.stem().string();
    m.source = file;
    m.format = "obj";
    m.positions.resize(nv);
    for (size_t v = 0; v < nv; ++v)
        m.positions[v] = glm::vec3(attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]);

    bool corners_have_normals = nn > 0;
    std::vector<glm::vec3> file_normals(nv, glm::vec3(0.0f));
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        size_t k = 0;
        for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const size_t corners = shape.mesh.num_face_vertices[f];
            if (k + corners > shape.mesh.indices.size())
                fail_file(file, "face {} of shape '{}' has more corners than indices", f, shape.name);
            if (corners != 3) {  // degenerate (< 3) faces survive triangulation; skip them
                k += corners;
                continue;
            }
            for (size_t c = 0; c < 3; ++c, ++k) {
                const tinyobj::index_t& idx = shape.mesh.indices[k];
                if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= nv)
                    fail_file(file, "face {} of shape '{}' references vertex {}, but there are {} vertices", f,
                              shape.name, idx.vertex_index + 1, nv);
                m.indices.push_back(static_cast<uint32_t>(idx.vertex_index));
                if (idx.normal_index < 0 || size_t(idx.normal_index) >= nn) {
                    corners_have_normals = false;
                } else if (corners_have_normals) {
                    const float* n = &attrib.normals[3 * size_t(idx.normal_index)];
                    file_normals[size_t(idx.vertex_index)] += glm::vec3(n[0], n[1], n[2]);
                }
            }
        }
    }
    m.validate(file);
    m.compute_normals();
    if (corners_have_normals) {
        for (size_t v = 0; v < nv; ++v) {
            const glm::vec3 n = file_normals[v];
            if (!finite(n)) fail_file(file, "normal of vertex {} is not finite (NaN or Inf)", v);
            const float len = glm::length(n);
            // Vertices on no face, or whose file normals cancel, keep the computed normal.
            if (len > 1e-12f) m.normals[v] = n / len;
        }
    }
    m.validate(file);
    return m;
}

}  // namespace strandlab
