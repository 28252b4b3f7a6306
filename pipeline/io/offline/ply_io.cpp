// PLY meshes (binary or ASCII, as Blender and trimesh write them) through assimp. All
// meshes of the file are merged; only triangles are kept (points and lines that assimp
// also reports as faces carry no surface).
#include "pipeline/io/offline/ply_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "pipeline/core/error.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {

// assimp 5.2's PLY reader does not check the body against the header: a truncated file
// reads padding as data or trips an assertion in post-processing. And when it gives up on
// an ASCII value that is not a number, it leaks the mesh it was building. So the body is
// walked here first (header counts against the bytes or tokens actually present, and every
// ASCII value a number).
struct PlyProperty {
    std::string name;
    int size = 0;       // scalar size, or the list's item size
    int count_size = 0; // > 0 for a list: the size of its count
};
struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

// Element and property names as PLY writers spell them. assimp reads a name only up to where
// its own tokenizer stops, so "4294967295face" or ":ertex" would be split differently here
// and there (fuzzing found allocations of 17.9 GB from such headers).
bool is_ply_name(const std::string& n) {
    if (n.empty() || !(std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_')) return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
}

void check_ply_body(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream header(bytes);
    std::string line, format;
    std::vector<PlyElement> elements;
    size_t body = std::string::npos;
    if (!std::getline(header, line) || (line != "ply" && line != "ply\r"))
        fail_file(file, "cannot read PLY: no 'ply' signature line");
    while (std::getline(header, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        for (unsigned char c : line)
            if ((c < 0x20 && c != '\t') || c >= 0x7f)
                fail_file(file, "cannot read PLY: the header holds a control or non-ASCII byte (0x{:02x})", unsigned(c));
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "format") {
            // One format line, before the elements: with several, assimp read the body in
            // another format than this check walked (fuzzing: 4.5 GB and 2.4 GB allocations
            // in libassimp from a face list count read as binary after an ASCII check).
            std::string version, extra;
            if (!format.empty()) fail_file(file, "cannot read PLY: a second 'format' line");
            if (!elements.empty()) fail_file(file, "cannot read PLY: 'format' after an element");
            if (!(words >> format >> version) || (words >> extra) || version != "1.0")
                fail_file(file, "cannot read PLY: bad line '{}' (expected 'format <ascii|binary_little_endian|"
                                "binary_big_endian> 1.0')",
                          line.substr(0, 60));
        } else if (key == "element") {
            PlyElement e;
            std::string extra;
            if (!(words >> e.name >> e.count) || (words >> extra)) fail_file(file, "cannot read PLY: bad line '{}'", line);
            if (!is_ply_name(e.name)) fail_file(file, "cannot read PLY: element name '{}' is not a name", e.name);
            // assimp sizes an element's storage from its first declaration and fills it from
            // every one of that name: a second `element vertex` wrote past the end of its
            // buffer (valgrind: invalid write in libassimp; ASan saw its heap corrupted).
            for (const PlyElement& seen : elements)
                if (seen.name == e.name) fail_file(file, "cannot read PLY: element '{}' is declared twice", e.name);
            elements.push_back(e);
        } else if (key == "property") {
            if (elements.empty()) fail_file(file, "cannot read PLY: property before any element");
            std::string type;
            words >> type;
            PlyProperty p;
            std::string name, extra;
            if (type == "list") {
                std::string count_type, item_type;
                words >> count_type >> item_type;
                p.count_size = ply_type_size(count_type);
                p.size = ply_type_size(item_type);
                if (!p.count_size || !p.size) fail_file(file, "cannot read PLY: bad line '{}'", line);
            } else if (!(p.size = ply_type_size(type))) {
                fail_file(file, "cannot read PLY: unknown property type '{}'", type);
            }
            // One name and nothing after it: assimp and this walk must agree on the layout.
            if (!(words >> name) || (words >> extra)) fail_file(file, "cannot read PLY: bad line '{}'", line);
            if (!is_ply_name(name)) fail_file(file, "cannot read PLY: property name '{}' is not a name", name);
            for (const PlyProperty& q : elements.back().properties)
                if (q.name == name)
                    fail_file(file, "cannot read PLY: element '{}' declares property '{}' twice", elements.back().name, name);
            p.name = name;
            elements.back().properties.push_back(p);
        } else if (key == "end_header") {
            body = size_t(header.tellg());
            break;
        } else if (key != "comment" && key != "obj_info" && !key.empty()) {
            // assimp scans such lines byte by byte with a seek each (a 264-byte file with
            // NULs in its header took over 13 s under the fuzzer): refuse them here.
            fail_file(file, "cannot read PLY: unknown header line '{}'", line.substr(0, 40));
        }
    }
    if (body == std::string::npos) fail_file(file, "cannot read PLY: the header has no end_header");
    // A vertex element without scalar x, y and z made assimp read past its vertex storage
    // (fuzzing: SEGV in libassimp 5.2.5 on an element whose only property was "xes").
    const auto vertex = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
    for (const char* axis : {"x", "y", "z"}) {
        const bool has = vertex != elements.end() &&
                         std::any_of(vertex->properties.begin(), vertex->properties.end(),
                                     [&](const PlyProperty& q) { return q.name == axis && q.count_size == 0; });
        if (!has) fail_file(file, "cannot read PLY: no element 'vertex' with scalar properties x, y and z");
    }
    const bool ascii = format == "ascii";
    const bool big = format == "binary_big_endian";
    if (!ascii && !big && format != "binary_little_endian")
        fail_file(file, "cannot read PLY: unknown format '{}'", format);

    size_t pos = body;
    const auto truncated = [&](const PlyElement& e, uint64_t i) {
        fail_file(file, "file is truncated: element '{}' declares {} entries, entry {} is incomplete", e.name, e.count, i);
    };
    // The next line holding anything, split into tokens (ASCII PLY is one entry per line:
    // assimp reads it line by line, so a walk by tokens alone could disagree with it).
    std::vector<std::string_view> tokens;
    const auto next_line = [&]() {
        tokens.clear();
        while (tokens.empty() && pos < bytes.size()) {
            size_t end = bytes.find('\n', pos);
            if (end == std::string::npos) end = bytes.size();
            for (size_t k = pos; k < end;) {
                while (k < end && std::isspace(static_cast<unsigned char>(bytes[k]))) ++k;
                const size_t start = k;
                while (k < end && !std::isspace(static_cast<unsigned char>(bytes[k]))) ++k;
                if (k > start) tokens.push_back(std::string_view(bytes).substr(start, k - start));
            }
            pos = end + 1;
        }
        return !tokens.empty();
    };
    // An ASCII value must be a number ("nan" and "inf" parse here and are refused later).
    const auto is_number = [](std::string_view t) {
        if (!t.empty() && t[0] == '+') t.remove_prefix(1);
        double v = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        return ec == std::errc() && end == t.data() + t.size();
    };
    for (const PlyElement& e : elements) {
        bool fixed = true;
        uint64_t row = 0;
        for (const PlyProperty& p : e.properties) {
            fixed = fixed && p.count_size == 0;
            row += uint64_t(p.size);
        }
        if (!ascii && fixed) {  // fast path: all scalars
            if (row && e.count > (bytes.size() - pos) / row) truncated(e, (bytes.size() - pos) / row);
            pos += e.count * row;
            continue;
        }
        if (ascii) {
            for (uint64_t i = 0; i < e.count; ++i) {
                if (!next_line()) truncated(e, i);
                size_t t = 0;
                const auto value = [&]() {
                    if (t == tokens.size() && pos >= bytes.size()) truncated(e, i);  // the file's last line
                    if (t == tokens.size())
                        fail_file(file, "cannot read PLY: line of element '{}' entry {} has too few values", e.name, i);
                    return tokens[t++];
                };
                for (const PlyProperty& p : e.properties) {
                    uint64_t items = 1;
                    if (p.count_size) {
                        const std::string_view c = value();
                        auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), items);
                        const uint64_t most = p.count_size >= 4 ? 0xffffffffull : (1ull << (8 * p.count_size)) - 1;
                        if (ec != std::errc() || end != c.data() + c.size() || items > most)
                            fail_file(file, "cannot read PLY: list size '{}' in element '{}' is not a count", c, e.name);
                    }
                    for (uint64_t k = 0; k < items; ++k) {
                        const std::string_view v = value();
                        if (!is_number(v))
                            fail_file(file, "cannot read PLY: value '{}' of element '{}' entry {} is not a number", v,
                                      e.name, i);
                    }
                }
                if (t != tokens.size())
                    fail_file(file, "cannot read PLY: line of element '{}' entry {} has {} values where its properties take {}",
                              e.name, i, tokens.size(), t);
            }
            continue;
        }
        for (uint64_t i = 0; i < e.count; ++i)
            for (const PlyProperty& p : e.properties) {
                uint64_t items = 1;
                if (p.count_size) {
                    if (bytes.size() - pos < size_t(p.count_size)) truncated(e, i);
                    uint8_t raw[8] = {};
                    std::memcpy(raw, bytes.data() + pos, size_t(p.count_size));
                    if (big) std::reverse(raw, raw + p.count_size);
                    items = 0;
                    for (int b = p.count_size - 1; b >= 0; --b) items = (items << 8) | raw[b];
                    pos += size_t(p.count_size);
                }
                if (items > (bytes.size() - pos) / uint64_t(p.size)) truncated(e, i);
                pos += items * uint64_t(p.size);
            }
    }
    if (ascii && next_line())
        fail_file(file, "cannot read PLY: values after the last element ('{}' ...)", tokens[0].substr(0, 20));
}

}  // namespace

Mesh load_ply(const std::filesystem::path& path) {
    const std::string file = path.string();
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) fail_file(file, "cannot open: no such file");
    }
    check_ply_body(file);
    Assimp::Importer importer;
    const auto check = [&](const aiScene* scene) {
        if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
            std::string why = importer.GetErrorString();
            if (why.empty()) why = "no mesh in the file";
            fail_file(file, "cannot read PLY: {}", why);
        }
    };
    // Non-finite data is checked before post-processing: joining identical vertices
    // silently merges NaN vertices into others.
    const aiScene* raw = importer.ReadFile(file, 0);
    check(raw);
    for (unsigned i = 0; i < raw->mNumMeshes; ++i) {
        const aiMesh* in = raw->mMeshes[i];
        for (unsigned v = 0; v < in->mNumVertices; ++v) {
            if (!finite(glm::vec3(in->mVertices[v].x, in->mVertices[v].y, in->mVertices[v].z)))
                fail_file(file, "vertex {} is not finite (NaN or Inf)", v);
            if (in->HasNormals() && !finite(glm::vec3(in->mNormals[v].x, in->mNormals[v].y, in->mNormals[v].z)))
                fail_file(file, "normal of vertex {} is not finite (NaN or Inf)", v);
        }
        // Out-of-range corners would make the post-processing read out of bounds, and a face
        // without corners trips an assertion in assimp's triangulation (it counts the empty
        // face as a polygon, then finds nothing to split).
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            if (in->mFaces[f].mNumIndices == 0) fail_file(file, "face {} has no vertex indices", f);
            for (unsigned c = 0; c < in->mFaces[f].mNumIndices; ++c)
                if (in->mFaces[f].mIndices[c] >= in->mNumVertices)
                    fail_file(file, "face {} references vertex {}, but there are {} vertices", f,
                              in->mFaces[f].mIndices[c], in->mNumVertices);
        }
    }
    const aiScene* scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    check(scene);
    Mesh m;
    m.name = path.stem().string();
    m.source = file;
    m.format = "ply";
    bool all_normals = true;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
        const aiMesh* in = scene->mMeshes[i];
        const uint32_t base = static_cast<uint32_t>(m.positions.size());
        all_normals = all_normals && in->HasNormals();
        for (unsigned v = 0; v < in->mNumVertices; ++v) {
            m.positions.emplace_back(in->mVertices[v].x, in->mVertices[v].y, in->mVertices[v].z);
            if (in->HasNormals()) m.normals.emplace_back(in->mNormals[v].x, in->mNormals[v].y, in->mNormals[v].z);
        }
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (unsigned c = 0; c < 3; ++c) {
                if (face.mIndices[c] >= in->mNumVertices)
                    fail_file(file, "face {} references vertex {}, but there are {} vertices", f, face.mIndices[c],
                              in->mNumVertices);
                m.indices.push_back(base + face.mIndices[c]);
            }
        }
    }
    std::vector<glm::vec3> file_normals;
    if (all_normals) file_normals = std::move(m.normals);
    m.normals.clear();
    m.validate(file);
    m.compute_normals();
    // File normals where they are usable; zero-length ones keep the computed normal.
    for (size_t v = 0; v < file_normals.size(); ++v) {
        if (!finite(file_normals[v])) fail_file(file, "normal of vertex {} is not finite (NaN or Inf)", v);
        const float len = glm::length(file_normals[v]);
        if (len > 1e-12f) m.normals[v] = file_normals[v] / len;
    }
    m.validate(file);
    return m;
}

void enable_ply_loading() { register_ply_loader(&load_ply); }

}  // namespace strandlab
