#include "coupling/reduction_cache.h"

#include "dem/checked_file.h"
#include "dem/digest.h"
#include "dem/io.h"

#include <cstring>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace softimpact::coupling {

namespace {

// Bumped whenever the plate's mesh, assembly, modes or the reduction change what a plate text
// gives, or the layout of the numbers (3: the checked-file format, dem/checked_file.h).
constexpr dem::FileFormat reduction_format{"modal reduction", 4};

void put(std::string& bytes, const void* data, std::size_t size) {
  bytes.append(static_cast<const char*>(data), size);
}

std::string payload(const fem::TopFaceModes& m) {
  std::string b;
  const std::uint64_t sizes[4] = {m.x_vertices.size(), m.y_vertices.size(), m.nodes,
                                  m.omega.size()};
  put(b, sizes, sizeof sizes);
  put(b, m.x_vertices.data(), m.x_vertices.size() * sizeof(double));
  put(b, m.y_vertices.data(), m.y_vertices.size() * sizeof(double));
  put(b, &m.mass, sizeof m.mass);
  put(b, m.omega.data(), m.omega.size() * sizeof(double));
  for (const auto& s : m.shape)
    put(b, s.data(), s.size() * sizeof(double));
  put(b, m.flexibility.data(), m.flexibility.size() * sizeof(double));
  return b;
}

// The numbers of a checked body (payload's layout), if their sizes account for the body.
bool from_payload(const std::string& body, fem::TopFaceModes& m) {
  std::uint64_t sizes[4];
  if (body.size() < sizeof sizes)
    return false;
  std::memcpy(sizes, body.data(), sizeof sizes);
  for (std::uint64_t s : sizes)
    if (s < 2 || s > 100000)
      return false;
  // The sizes must account for the body's length before anything is allocated from them.
  const std::uint64_t count =
      sizes[0] + sizes[1] + 1 + sizes[3] * (1 + sizes[2]) + sizes[2] * sizes[2];
  if (sizes[2] != (2 * sizes[0] - 1) * (2 * sizes[1] - 1) ||
      body.size() != sizeof sizes + count * sizeof(double))
    return false;
  m.nodes = sizes[2];
  std::size_t at = sizeof sizes;
  auto doubles = [&](std::vector<double>& v, std::size_t n) {
    v.resize(n);
    std::memcpy(v.data(), body.data() + at, n * sizeof(double));
    at += n * sizeof(double);
  };
  doubles(m.x_vertices, sizes[0]);
  doubles(m.y_vertices, sizes[1]);
  std::memcpy(&m.mass, body.data() + at, sizeof m.mass);
  at += sizeof m.mass;
  doubles(m.omega, sizes[3]);
  m.shape.resize(sizes[3]);
  for (auto& s : m.shape)
    doubles(s, m.nodes);
  doubles(m.flexibility, m.nodes * m.nodes);
  return true;
}

} // namespace

void obtain_cached(const std::string& directory, const std::string& stem,
                   const dem::FileFormat& format, const std::string& key,
                   const std::function<bool(const std::string& body)>& read,
                   const std::function<std::string()>& make, std::string& note) {
  const std::string path = directory.empty() ? ""
                                             : directory + "/" + stem + "-" +
                                                   dem::sha256_hex(key).substr(0, 16) + ".bin";
  std::error_code ec;
  const bool present = !path.empty() && std::filesystem::exists(path, ec);
  bool whole = false;
  if (present)
    try { // never throws: a bad file is made anew, and every rank must reach the agreement
      const dem::CheckedBody file = dem::read_checked_file(path, format, key);
      whole = file.ok() && read(file.body);
    } catch (const std::exception&) {
      whole = false;
    }
  // Every rank reads the same file; the numbers are made on all of them or none.
  if (fem::on_every_rank(whole)) {
    note = "read from " + path;
    return;
  }
  if (present && fem::process_rank() == 0)
    std::cerr << "warning: the cached " << format.name << ' ' << path
              << " does not match its key or checksum, or holds other numbers than this run's: "
                 "making it anew\n";
  const std::string body = make();
  note = "made";
  if (path.empty() || fem::process_rank() != 0)
    return;
  try {
    std::filesystem::create_directories(directory);
    dem::write_checked_file(path, format, key, body);
    note += " and cached in " + path;
  } catch (const std::exception& e) {
    std::cerr << "warning: could not cache the " << format.name << ": " << e.what() << "\n";
  }
}

std::string reduction_key(const std::string& plate_text) {
  // The defaults are part of the key: a file that leaves an entry unset takes its default.
  return dem::sha256_hex(plate_text) + " " + dem::sha256_hex(fem::default_plate_parameters_text());
}

fem::TopFaceModes obtain_reduction(const fem::PlateParameters& p, const std::string& plate_text,
                                   const std::string& cache_directory, std::string& note) {
  fem::TopFaceModes m;
  obtain_cached(
      cache_directory, "modal", reduction_format, reduction_key(plate_text),
      [&](const std::string& body) { return from_payload(body, m); },
      [&] {
        fem::PlateModel plate(p);
        m = plate.top_face_modes(p.frequency_cutoff);
        return payload(m);
      },
      note);
  return m;
}

} // namespace softimpact::coupling
