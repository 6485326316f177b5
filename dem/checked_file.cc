#include "dem/checked_file.h"

#include "dem/digest.h"
#include "dem/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace softimpact::dem {

namespace {

// The format's line: its name and version, and the kind of machine whose bits a body holds
// (the byte order and the sizes of the numbers).
std::string format_line(const FileFormat& f) {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return std::string("# softimpact ") + f.name + " " + std::to_string(f.version) + " " +
         (first ? "little-endian" : "big-endian") + " double" + std::to_string(8 * sizeof(double)) +
         " long" + std::to_string(8 * sizeof(long));
}

CheckedBody fault(CheckedBody::Fault f, std::string why) {
  CheckedBody c;
  c.fault = f;
  c.why = std::move(why);
  return c;
}

} // namespace

std::string checked_bytes(const FileFormat& f, const std::string& key, const std::string& body) {
  return format_line(f) + "\n# key " + key + "\n# sum " + sha256_hex(body) + "\n" + body;
}

void write_checked_file(const std::string& path, const FileFormat& f, const std::string& key,
                        const std::string& body, bool durable) {
  write_atomically(
      path, [&](std::ostream& o) { o << checked_bytes(f, key, body); }, durable);
}

// The whole file, read as a regular file only: never through a link (O_NOFOLLOW), never a
// FIFO, a device or a folder in its place, and never past max_bytes. Empty text and `why` set
// otherwise.
static std::string regular_file_text(const std::string& path, std::uintmax_t max_bytes,
                                     std::string& why) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = errno == ELOOP ? "is a symbolic link" : "cannot be read";
    return "";
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    why = S_ISREG(st.st_mode)
              ? "is larger than any such file (" + std::to_string(st.st_size) + " bytes)"
              : "is not a regular file";
    ::close(fd);
    return "";
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  for (ssize_t n = 1; got < text.size() && n > 0; got += n > 0 ? static_cast<std::size_t>(n) : 0)
    n = ::read(fd, text.data() + got, text.size() - got);
  ::close(fd);
  if (got != text.size()) {
    why = "cannot be read";
    return "";
  }
  return text;
}

CheckedBody read_checked_file(const std::string& path, const FileFormat& f, const std::string& key,
                              std::uintmax_t max_bytes) {
  std::string why;
  const std::string whole = regular_file_text(path, max_bytes, why);
  if (!why.empty())
    return fault(CheckedBody::Fault::unreadable, why);
  std::istringstream in(whole);
  std::string head, key_line, sum_line;
  std::getline(in, head);
  std::getline(in, key_line);
  std::getline(in, sum_line);
  if (head != format_line(f))
    return fault(CheckedBody::Fault::format,
                 std::string("is not a ") + f.name +
                     " file of this version of softimpact and kind of machine ('" +
                     head.substr(0, 200) + "', this one writes '" + format_line(f) + "')");
  if (key_line != "# key " + key)
    return fault(CheckedBody::Fault::key, "was made from another key");
  CheckedBody c;
  const auto start = static_cast<std::size_t>(in.tellg());
  c.body = start <= whole.size() ? whole.substr(start) : std::string();
  if (sum_line != "# sum " + sha256_hex(c.body))
    return fault(CheckedBody::Fault::sum, "does not match its checksum (truncated or edited)");
  return c;
}

} // namespace softimpact::dem
