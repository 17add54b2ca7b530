// Cryptomatte ids (Psyop's Cryptomatte specification 1.1.0, the convention
// Nuke, Blender, Arnold and others read): a name is hashed with
// MurmurHash3_x86_32 (seed 0), the hash becomes a float by "uint32_to_float32"
// (its exponent clamped to [1, 254], so no id is a denormal, inf or NaN), and
// a layer TYPE stores ranked (id, coverage) pairs in the channels
// TYPE00.R/G (rank 0) and TYPE00.B/A (rank 1), with the header attributes
// cryptomatte/KEY/{name,hash,conversion,manifest}. The manifest is a JSON
// object from each name to the 8 hex digits of its float id's bits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace shadediff::cryptomatte {

// MurmurHash3_x86_32 of the name's bytes, seed 0 (libmurmurhash).
std::uint32_t hashName(std::string_view name);

// The float a hash is stored as ("uint32_to_float32").
float idFromHash(std::uint32_t hash);

// The float id of a name: idFromHash(hashName(name)).
float idOf(std::string_view name);

// The 8 lower-case hex digits of a float's bits, as manifests write ids.
std::string hexBits(float id);

// The metadata key of a layer: the first 7 hex digits of its name's hash
// (the key Blender and Arnold derive the same way).
std::string layerKey(std::string_view layerName);

// The manifest: {"name": "hexBits(idOf(name))", ...} for each distinct name.
std::string manifest(const std::vector<std::string>& names);

}  // namespace shadediff::cryptomatte
