// loadObj and loadMtl: the pieces of obj_parts.h put together. The scan
// checks the text first, tinyobjloader parses what passed, and its output is
// checked again while the mesh is built.
#include "src/mesh/obj_loader.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "src/mesh/obj_parts.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {

namespace {

// usemtl: a name is known when an earlier mtllib loaded it. One warning per
// unknown name, at its first use; tinyobjloader gives those faces no material.
void warnUnknownMaterials(const std::string& path, const obj::ObjScan& scan,
                          const obj::MtlReader& reader, std::vector<std::string>& warnings) {
    std::set<std::string> reported;
    for (const obj::UsemtlRef& use : scan.usemtls) {
        bool known = std::any_of(reader.origins.begin(), reader.origins.end(),
                                 [&](const obj::MaterialOrigin& o) {
                                     return o.block.name == use.name && o.mtllibLine < use.line;
                                 });
        if (!known && reported.insert(use.name).second)
            warnings.push_back(formatDiagnostic(
                SourceLocation{path, use.line, 0},
                "unknown material " + obj::quoted(use.name) + "; its faces get no material"));
    }
}

}  // namespace

ObjMesh loadObj(const std::string& path,
                const std::function<void(std::size_t triangles)>& checkTriangles) {
    const std::string text = readFile(path);
    obj::checkIsText(path, text);
    const obj::ObjScan scan = obj::scanObj(path, text);
    if (checkTriangles) checkTriangles(scan.expectedTriangles);

    ObjMesh out;
    out.warnings = scan.warnings;
    obj::MtlReader reader(path, scan.mtllibs, out.warnings);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    // Corners naming attributes the file lacks were rewritten without them.
    std::istringstream in(scan.edits.empty() ? text : obj::applyEdits(text, scan.edits));
    // tinyobjloader's own warnings are dropped: the scan reports each of those
    // cases, with its line, before tinyobjloader sees the file.
    bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &reader,
                               /*triangulate=*/true, /*default_vcols_fallback=*/false);
    if (reader.failure) std::rethrow_exception(reader.failure);
    if (!ok) {  // only its extensions get here (e.g. a negative joint id on a `vw` line)
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        int line = 0;
        std::size_t at = err.rfind("line ");
        if (at != std::string::npos) line = std::atoi(err.c_str() + at + 5);
        throwBadInput(SourceLocation{path, std::max(line, 0), 0}, "tinyobjloader: " + err);
    }
    if (attrib.vertices.size() != 3 * scan.positions || attrib.normals.size() != 3 * scan.normals ||
        attrib.texcoords.size() != 2 * scan.texcoords || materials.size() != reader.origins.size())
        throwBadInput(SourceLocation{path, 0, 0},
                      "tinyobjloader read a different number of vertices or materials than "
                      "the file defines");

    warnUnknownMaterials(path, scan, reader, out.warnings);

    for (std::size_t i = 0; i < materials.size(); ++i)
        out.materials.push_back(obj::toMaterial(materials[i], reader.origins[i], out.warnings));

    // A file without any `s` statement is one smooth group (see obj_loader.h).
    obj::buildMesh(path, attrib, shapes, !scan.hasSmoothingStatement, out.materials.size(), out);

    const std::size_t triangles = out.mesh.triangles.size();
    if (triangles < scan.expectedTriangles)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, 0, 0},
            std::to_string(scan.expectedTriangles - triangles) +
                " triangles lost in triangulating non-simple or degenerate polygons"));
    if (triangles == 0)
        out.warnings.push_back(formatDiagnostic(SourceLocation{path, 0, 0}, "no faces"));
    return out;
}

std::vector<Material> loadMtl(const std::string& path, std::vector<std::string>& warnings) {
    const std::string name = path.substr(path.find_last_of('/') + 1);  // relative to itself
    const std::vector<obj::MtllibName> names{{name, 0}};
    obj::MtlReader reader(path, names, warnings);
    std::vector<tinyobj::material_t> parsed;
    std::map<std::string, int> map;
    reader(name, &parsed, &map, nullptr, nullptr);
    if (reader.failure) std::rethrow_exception(reader.failure);
    std::vector<Material> out;
    for (std::size_t i = 0; i < parsed.size(); ++i)
        out.push_back(obj::toMaterial(parsed[i], reader.origins[i], warnings));
    return out;
}

}  // namespace shadediff
