#include "dem/checked_file.h"

#include "dem/io.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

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
  return format_line(f) + "\n# key " + key + "\n# sum " + fnv1a_hex(body) + "\n" + body;
}

void write_checked_file(const std::string& path, const FileFormat& f, const std::string& key,
                        const std::string& body, bool durable) {
  write_atomically(
      path, [&](std::ostream& o) { o << checked_bytes(f, key, body); }, durable);
}

CheckedBody read_checked_file(const std::string& path, const FileFormat& f,
                              const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return fault(CheckedBody::Fault::unreadable, "cannot be read");
  std::string head, key_line, sum_line;
  std::getline(in, head);
  std::getline(in, key_line);
  std::getline(in, sum_line);
  if (head != format_line(f))
    return fault(CheckedBody::Fault::format,
                 std::string("is not a ") + f.name +
                     " file of this version of softimpact and kind of machine ('" + head +
                     "', this one writes '" + format_line(f) + "')");
  if (key_line != "# key " + key)
    return fault(CheckedBody::Fault::key, "was made from another key");
  CheckedBody c;
  c.body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (sum_line != "# sum " + fnv1a_hex(c.body))
    return fault(CheckedBody::Fault::sum, "does not match its checksum (truncated or edited)");
  return c;
}

} // namespace softimpact::dem
