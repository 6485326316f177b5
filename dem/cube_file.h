#pragma once
// The compacted cube's cache file, a checked file (dem/checked_file.h) under the cache key
// (everything the compaction depended on): the compaction report, then particles.csv, so that
// a file of another key or version, an edited or truncated one is told apart.
#include "dem/impactor_builder.h"

#include <string>

namespace softimpact::dem {

// The cube of a cache file, or why not (`why` not empty): another format, version or key (a
// hash collision), a report that does not read, a body whose checksum or grain count
// (per_side^3) is not the header's.
CompactedCube read_cube_file(const std::string& path, const std::string& key, int per_side,
                             std::string& why);

// Writes the cube under its key (atomically: write_atomically).
void write_cube_file(const std::string& path, const std::string& key, const CompactedCube& cube);

} // namespace softimpact::dem
