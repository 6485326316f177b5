#pragma once
// The modal rung's reduction kept on disk. Making it costs a modal analysis and one solve per
// top-face node (20 s for the default coupon); reading it, milliseconds. The key: the plate's
// parameter text (its file, or the defaults), the defaults' text (for entries a file leaves
// unset) and a format version bumped when the code changes what a text gives. The
// file, modal-<hash of the key>.bin in the cache directory, holds the key, the sizes, the
// numbers and a checksum of them all; one that does not match (edited, truncated, another
// key) is reported, made anew and replaced atomically. Under mpirun rank 0 writes it.
#include "fem/plate_model.h"

#include <string>

namespace softimpact::coupling {

// plate_text: the plate's parameter file's text (or the defaults'), with which p was read.
// cache_directory: empty for no cache. note: what was done (read, made, made and cached).
fem::TopFaceModes obtain_reduction(const fem::PlateParameters& p, const std::string& plate_text,
                                   const std::string& cache_directory, std::string& note);

} // namespace softimpact::coupling
