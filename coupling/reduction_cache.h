#pragma once
// The modal rung's reduction kept on disk. Making it costs a modal analysis and one solve per
// top-face node (20 s for the default coupon); reading it, milliseconds. The key: the plate's
// parameter text (its file, or the defaults), the defaults' text (for entries a file leaves
// unset) and a format version bumped when the code changes what a text gives. The
// file, modal-<hash of the key>.bin in the cache directory, holds the key, the sizes, the
// numbers and a checksum of them all; one that does not match (edited, truncated, another
// key) is reported, made anew and replaced atomically. Under mpirun rank 0 writes it.
#include "dem/checked_file.h"
#include "fem/plate_model.h"

#include <functional>
#include <string>

namespace softimpact::coupling {

// Numbers kept the same way: directory/<stem>-<hash of key>.bin. read takes a checked file's
// body and says whether it holds what is wanted (it keeps it); otherwise make makes it and
// returns the body to keep. On every rank, which all read or all make. directory empty: make.
void obtain_cached(const std::string& directory, const std::string& stem,
                   const dem::FileFormat& format, const std::string& key,
                   const std::function<bool(const std::string& body)>& read,
                   const std::function<std::string()>& make, std::string& note);

// What a plate's text gives, as a key: its text and the defaults' (for the entries it leaves
// unset).
std::string reduction_key(const std::string& plate_text);

// plate_text: the plate's parameter file's text (or the defaults'), with which p was read.
// cache_directory: empty for no cache. note: what was done (read, made, made and cached).
fem::TopFaceModes obtain_reduction(const fem::PlateParameters& p, const std::string& plate_text,
                                   const std::string& cache_directory, std::string& note);

} // namespace softimpact::coupling
