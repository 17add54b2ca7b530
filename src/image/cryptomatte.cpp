#include "src/image/cryptomatte.h"

#include <murmurhash.h>

#include <bit>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace shadediff::cryptomatte {

std::uint32_t hashName(std::string_view name) {
    std::uint32_t hash = 0;
    lmmh_x86_32(name.data(), static_cast<unsigned>(name.size()), 0, &hash);
    return hash;
}

float idFromHash(std::uint32_t hash) {
    std::uint32_t exponent = (hash >> 23) & 0xFFu;
    exponent = exponent < 1u ? 1u : exponent > 254u ? 254u : exponent;
    return std::bit_cast<float>((hash & 0x807FFFFFu) | (exponent << 23));
}

float idOf(std::string_view name) { return idFromHash(hashName(name)); }

std::string hexBits(float id) {
    char text[9];
    std::snprintf(text, sizeof text, "%08x", std::bit_cast<std::uint32_t>(id));
    return text;
}

std::string layerKey(std::string_view layerName) {
    char text[9];
    std::snprintf(text, sizeof text, "%08x", hashName(layerName));
    return std::string(text, 7);
}

std::string manifest(const std::vector<std::string>& names) {
    nlohmann::json m = nlohmann::json::object();
    for (const std::string& name : names) m[name] = hexBits(idOf(name));
    // Names from OBJ files may be any bytes: invalid UTF-8 is replaced, not thrown.
    return m.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace shadediff::cryptomatte
