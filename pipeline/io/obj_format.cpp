// Wavefront OBJ through tinyobjloader: all shapes merged into one mesh, polygons
// triangulated. Positions keep the file's vertex numbering (so a head's vertex count is
// the file's); normals come from the file when every face corner names one, averaged per
// vertex, and are computed from the triangles otherwise.
#include <tiny_obj_loader.h>

#include <spdlog/spdlog.h>

#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

Mesh load_obj(const std::filesystem::path& path) {
    const std::string file = path.string();
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) fail_file(file, "cannot open: no such file");
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = path.parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(file, config)) {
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
