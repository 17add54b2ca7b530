// MTL files (obj_parts.h): the scan that validates the statements shadediff
// uses, the MaterialReader tinyobjloader calls for each mtllib, and the
// conversion of tinyobjloader's materials to shadediff's.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "src/mesh/obj_parts.h"
#include "src/util/files.h"

namespace shadediff::obj {
namespace {

// Ka, Kd, Ks (colour: 1 or 3 values; "spectral" and "xyz" are not supported)
// or Ns, d, Tr (one value), at line `number` of `path`.
void scanMtlReals(const std::string& path, int number, const std::vector<Token>& tokens,
                  bool colour, MtlField& field, std::vector<std::string>& warnings) {
    const std::string_view keyword = tokens[0].text;
    const std::size_t count = tokens.size() - 1;
    if (colour && count >= 1 && (tokens[1].text == "spectral" || tokens[1].text == "xyz")) {
        warnings.push_back(formatDiagnostic(SourceLocation{path, number, 0},
                                            std::string(keyword) + " " +
                                                std::string(tokens[1].text) +
                                                " is not supported; the default is used"));
        return;
    }
    const bool countOk = colour ? (count == 1 || count == 3) : count == 1;
    if (!countOk)
        failAt(path, number, tokens[0].column,
               std::string(keyword) + " needs " + (colour ? "1 or 3 values" : "1 value") +
                   ", got " + std::to_string(count));
    for (std::size_t i = 1; i < tokens.size(); ++i) {
        float value;
        switch (parseReal(tokens[i].text, &value)) {
            case NumberStatus::Ok:
                break;
            case NumberStatus::Malformed:
                failAt(path, number, tokens[i].column,
                       "malformed number " + quoted(tokens[i].text));
            case NumberStatus::NotFinite:
                failAt(path, number, tokens[i].column,
                       std::string(keyword) + " is not finite: " + quoted(tokens[i].text));
        }
    }
    field.line = number;
    field.single = count == 1;
}

// The field a real-valued statement sets, or null for other statements.
MtlField* realField(MtlBlock& block, std::string_view keyword, bool* colour) {
    *colour = keyword == "Ka" || keyword == "Kd" || keyword == "Ks";
    if (keyword == "Ka") return &block.ka;
    if (keyword == "Kd") return &block.kd;
    if (keyword == "Ks") return &block.ks;
    if (keyword == "Ns") return &block.ns;
    if (keyword == "d") return &block.d;
    if (keyword == "Tr") return &block.tr;
    if (keyword == "Pr") return &block.pr;  // PBR roughness: Cook-Torrance's r, Oren-Nayar's sigma
    return nullptr;
}

}  // namespace

std::vector<MtlBlock> scanMtl(const std::string& path, std::string_view text,
                              std::vector<std::string>& warnings) {
    std::vector<MtlBlock> blocks;
    std::vector<Token> tokens;
    forEachLine(text, [&](std::string_view line, int number) {
        tokenize(line, tokens);
        if (tokens.empty() || tokens[0].text.front() == '#') return;
        const std::string_view keyword = tokens[0].text;
        if (keyword == "newmtl") {
            if (tokens.size() < 2)
                failAt(path, number, tokens[0].column, "newmtl needs a material name");
            MtlBlock block;
            block.name =
                std::string(trim(line.substr(static_cast<std::size_t>(tokens[1].column - 1))));
            block.line = number;
            blocks.push_back(std::move(block));
            return;
        }
        if (blocks.empty()) return;  // tinyobjloader drops statements before the first newmtl
        MtlBlock& block = blocks.back();
        bool colour = false;
        if (MtlField* field = realField(block, keyword, &colour)) {
            scanMtlReals(path, number, tokens, colour, *field, warnings);
        } else if (keyword == "illum") {
            long long value = 0;
            bool overflow = false;
            if (tokens.size() != 2 || !parseInteger(tokens[1].text, &value, &overflow) ||
                overflow || value < 0 || value > 10)
                failAt(path, number, tokens[0].column, "illum needs one integer in [0, 10]");
            block.illum.line = number;
        }
    });
    return blocks;
}

bool MtlReader::operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials,
                           std::map<std::string, int>* matMap, std::string* /*warn*/,
                           std::string* /*err*/) {
    if (failure) return false;
    try {
        load(matId, *materials, *matMap);
    } catch (...) {
        // tinyobjloader is not written for exceptions: rethrown after LoadObj.
        failure = std::current_exception();
    }
    return false;
}

int MtlReader::lineOf(const std::string& matId) {
    for (std::size_t i = cursor_; i < mtllibs_.size(); ++i) {
        if (mtllibs_[i].name == matId) {
            cursor_ = i + 1;
            return mtllibs_[i].line;
        }
    }
    return 0;
}

void MtlReader::load(const std::string& matId, std::vector<tinyobj::material_t>& materials,
                     std::map<std::string, int>& matMap) {
    const int line = lineOf(matId);
    if (matId.empty()) return;
    std::string path = resolveRelative(objPath_, matId);
    if (!loaded_.insert(path).second) return;
    std::string text;
    try {
        text = readTextFile(path);
    } catch (const Error& e) {
        // readFile says "cannot read PATH: reason".
        std::string reason = e.message();
        std::string prefix = "cannot read " + path + ": ";
        if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
        warnings_.push_back(
            formatDiagnostic(SourceLocation{objPath_, line, 0},
                             "cannot read material library " + path + ": " + reason));
        return;
    }
    std::vector<MtlBlock> blocks = scanMtl(path, text, warnings_);

    std::vector<tinyobj::material_t> parsed;
    std::map<std::string, int> parsedMap;
    std::istringstream in(text);
    std::string warn, err;
    tinyobj::LoadMtl(&parsedMap, &parsed, &in, &warn, &err);
    // A file without newmtl yields one nameless material: dropped.
    if (blocks.empty()) return;
    if (parsed.size() != blocks.size())
        throwBadInput(SourceLocation{path, 0, 0},
                      "tinyobjloader read " + std::to_string(parsed.size()) +
                          " materials where newmtl defines " + std::to_string(blocks.size()));
    for (std::size_t k = 0; k < parsed.size(); ++k) {
        tinyobj::material_t& m = parsed[k];
        const MtlBlock& block = blocks[k];
        m.name = block.name;  // tinyobjloader keeps extra leading blanks
        auto expand = [](const MtlField& field, tinyobj::real_t* rgb) {
            if (field.line && field.single) rgb[1] = rgb[2] = rgb[0];
        };
        expand(block.ka, m.ambient);
        expand(block.kd, m.diffuse);
        expand(block.ks, m.specular);
        auto [it, inserted] = matMap.emplace(m.name, static_cast<int>(materials.size()));
        if (!inserted) {
            const MaterialOrigin& first = origins[static_cast<std::size_t>(it->second)];
            warnings_.push_back(formatDiagnostic(
                SourceLocation{path, block.line, 0},
                "material " + quoted(m.name) + " defined again; usemtl uses the first, " +
                    first.file + ":" + std::to_string(first.block.line)));
        }
        materials.push_back(std::move(m));
        origins.push_back({path, line, block});
    }
}

Material toMaterial(const tinyobj::material_t& m, const MaterialOrigin& origin,
                    std::vector<std::string>& warnings) {
    const MtlBlock& b = origin.block;
    auto warn = [&](int line, const std::string& text) {
        warnings.push_back(formatDiagnostic(SourceLocation{origin.file, line, 0}, text));
    };
    auto colour = [&](const MtlField& field, const tinyobj::real_t* rgb, const char* name,
                      glm::vec3& out) {
        if (!field.line) return;
        glm::vec3 c(rgb[0], rgb[1], rgb[2]);
        if (glm::any(glm::lessThan(c, glm::vec3(0.0f)))) {
            warn(field.line, std::string(name) + " has a negative component; clamped to 0");
            c = glm::max(c, glm::vec3(0.0f));
        }
        out = c;
    };

    Material out;  // absent fields keep the defaults of scene.h
    out.name = m.name;
    colour(b.kd, m.diffuse, "Kd", out.kd);
    out.ka = out.kd;  // as in scene files: Ka defaults to Kd
    colour(b.ka, m.ambient, "Ka", out.ka);
    colour(b.ks, m.specular, "Ks", out.ks);
    if (b.ns.line) {
        out.ns = m.shininess;
        if (out.ns < 0.0f) {
            warn(b.ns.line, "Ns is negative; clamped to 0");
            out.ns = 0.0f;
        }
    }
    if (b.d.line || b.tr.line) {  // tinyobjloader: d wins; Tr alone gives d = 1 - Tr
        out.d = m.dissolve;
        if (out.d < 0.0f || out.d > 1.0f) {
            warn(b.d.line ? b.d.line : b.tr.line,
                 std::string(b.d.line ? "d" : "1 - Tr") + " is outside [0, 1]; clamped");
            out.d = std::clamp(out.d, 0.0f, 1.0f);
        }
    }
    if (b.pr.line) {
        out.roughness = m.roughness;
        // Scene files require (0, 1]; exporters write Pr 0 for a perfect mirror.
        if (!(out.roughness > 0.0f) || out.roughness > 1.0f) {
            const float clamped = std::clamp(out.roughness, 0.001f, 1.0f);
            char text[96];
            std::snprintf(text, sizeof text, "Pr %g is outside (0, 1]; %g is used",
                          double(out.roughness), double(clamped));
            warn(b.pr.line, text);
            out.roughness = clamped;
        }
    }
    if (b.illum.line) {
        out.illum = m.illum;
        // The lecture's model has illum 0, 1 and 2; 3..10 add ray-traced
        // reflection, glass and shadows, which a local model does not have.
        if (out.illum > 2) {
            warn(b.illum.line, "illum " + std::to_string(out.illum) + " of \"" + m.name +
                                   "\" is not modelled (shadediff has 0, 1 and 2); treated as 2");
            out.illum = 2;
        }
    }
    if (!m.diffuse_texname.empty()) {
        out.mapKd = resolveRelative(origin.file, m.diffuse_texname);
        // Downloaded OBJs often lack their textures: a warning, not an error;
        // the material renders untextured.
        if (!fileExists(out.mapKd)) {
            warn(b.line, "cannot read texture " + out.mapKd + " (map_Kd of \"" + m.name +
                             "\"); the material is used without it");
            out.mapKd.clear();
        }
    }
    out.where = SourceLocation{origin.file, b.line, 0};
    return out;
}

}  // namespace shadediff::obj
