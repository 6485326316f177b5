#pragma once
// Where the compacted cubes are cached on disk, and the key that says which construction a
// cached cube holds (its file, checked against the key: dem/cube_file.h).
#include "dem/impactor_builder.h"

#include <string>

namespace softimpact::dem {

// The cache's folder: `chosen` when not empty, else $SOFTIMPACT_CACHE, else
// $HOME/.cache/softimpact, else .softimpact-cache in the working folder (no HOME set).
std::string cube_cache_directory(const std::string& chosen);

// Everything the compaction of a cube of n^3 grains depends on, spelled out.
std::string cube_key(const GrainParameters& grains, const CompactionParameters& compaction, int n);

// The file that holds the cube of `key` in the cache folder `directory`.
std::string cube_cache_path(const std::string& directory, const std::string& key);

} // namespace softimpact::dem
