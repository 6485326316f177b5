#pragma once
// One format for the files a later run trusts instead of remaking them: the compacted cube's
// cache file, the modal reduction's cache file and the checkpoints. Three header lines, each
// behind "# " so that a CSV body still reads as CSV, then the body:
//   # softimpact <format> <version> <byte order> double64 long64
//   # key <everything the body was made from>
//   # sum <SHA-256 of the body (dem/digest.h)>
// A file of another format, version or kind of machine (the body may hold raw numbers), of
// another key, or whose body does not match its digest is told apart, and the reader says which.
#include <cstdint>
#include <string>

namespace softimpact::dem {

struct FileFormat {
  const char* name; // "cube", "modal reduction", "checkpoint"
  int version;      // bumped whenever what a key gives, or the body's layout, changes
};

// The header and the body, as write_checked_file writes them.
std::string checked_bytes(const FileFormat& format, const std::string& key,
                          const std::string& body);

// Writes them to path atomically (dem::write_atomically; durable: through to the disk).
void write_checked_file(const std::string& path, const FileFormat& format, const std::string& key,
                        const std::string& body, bool durable = false);

// What a checked file holds, or why it is not to be trusted.
struct CheckedBody {
  enum class Fault { none, unreadable, format, key, sum };
  Fault fault = Fault::none;
  std::string why;  // the fault in words, to follow the file's name: "does not match ..."
  std::string body; // empty unless fault is none
  bool ok() const { return fault == Fault::none; }
};
// The file is read as a regular file only, of at most max_bytes: a link, a FIFO, a device or a
// folder in its place is "unreadable" (and so remade by a cache), never followed or waited on.
CheckedBody read_checked_file(const std::string& path, const FileFormat& format,
                              const std::string& key, std::uintmax_t max_bytes = 1ull << 36);

} // namespace softimpact::dem
