#pragma once
// SHA-256 (FIPS 180-4) of a text as 64 hex digits: the keys and checksums of the files a later
// run trusts (dem/checked_file.h), and the names of cache files. A digest, not a signature: it
// tells a changed or mixed-up file from the one that was written, not a forger from a user.
#include <string>

namespace softimpact::dem {

std::string sha256_hex(const std::string& text);

} // namespace softimpact::dem
