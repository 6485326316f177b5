#include "dem/io.h"

#include "dem/contact_law.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>
#include <vector>

namespace softimpact::dem {

namespace {

void sync(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

} // namespace

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot open '" + path + "'");
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad())
    throw std::runtime_error("cannot read '" + path + "'");
  return bytes;
}

namespace {

// An output stream onto a file descriptor of our own.
class DescriptorBuffer : public std::streambuf {
public:
  explicit DescriptorBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
  ~DescriptorBuffer() override { sync(); }
  bool failed() const { return failed_; }
  int error() const { return error_; }
  // Every byte given, written or not: after a failure the rest is counted and dropped, so that
  // the message can say how much the file needed.
  std::uintmax_t bytes() const { return bytes_ + static_cast<std::uintmax_t>(pptr() - pbase()); }

protected:
  int overflow(int c) override {
    if (!drain())
      return traits_type::eof();
    if (c != traits_type::eof())
      sputc(static_cast<char>(c));
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

private:
  bool drain() {
    bytes_ += static_cast<std::uintmax_t>(pptr() - pbase());
    for (const char* p = failed_ ? pptr() : pbase(); p < pptr();) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR)
        continue;
      if (n <= 0) {
        failed_ = true;
        error_ = n < 0 ? errno : ENOSPC;
        break;
      }
      p += n;
    }
    setp(buffer_, buffer_ + sizeof buffer_);
    return true;
  }
  int fd_;
  bool failed_ = false;
  int error_ = 0;
  std::uintmax_t bytes_ = 0;
  char buffer_[1 << 16];
};

// Why a write failed, with what it needed and what the disk had, for the message.
std::string write_failure(const std::string& path, int error, std::uintmax_t needed) {
  std::string why = "cannot write '" + path + "': " + std::strerror(error ? error : EIO) +
                    " (the file needed " + std::to_string(needed) + " bytes";
  struct statvfs disk {};
  const std::string folder = std::filesystem::path(path).parent_path().string();
  if (::statvfs(folder.empty() ? "." : folder.c_str(), &disk) == 0)
    why += "; its disk has " +
           std::to_string(static_cast<std::uintmax_t>(disk.f_bavail) * disk.f_frsize) +
           " bytes free";
  return why + ")";
}

// The process's umask, read without changing it (umask(2) would change it for every thread).
mode_t process_umask() {
  static const mode_t mask = [] {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Umask:", 0) == 0)
        return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
    return static_cast<mode_t>(022);
  }();
  return mask;
}

} // namespace

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                      bool durable) {
  // A temporary of our own beside path: mkstemp's O_CREAT | O_EXCL neither follows a link that
  // someone planted at a name we would use nor opens a file that is already there.
  std::string tmp = path + ".tmp." + std::to_string(::getpid()) + ".XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  ::fchmod(fd, 0666 & ~process_umask()); // as an ordinary new file, not mkstemp's 0600
  bool ok = true;
  int error = 0;
  std::uintmax_t needed = 0;
  try {
    DescriptorBuffer buffer(fd);
    std::ostream out(&buffer);
    write(out);
    out.flush();
    ok = out && !buffer.failed();
    error = buffer.error();
    needed = buffer.bytes();
  } catch (...) {
    ::close(fd);
    std::remove(tmp.c_str());
    throw;
  }
  if (ok && durable && ::fsync(fd) != 0) {
    ok = false;
    error = errno;
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(write_failure(path, error, needed));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
  if (durable) {
    const std::string folder = std::filesystem::path(path).parent_path().string();
    sync(folder.empty() ? "." : folder);
  }
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& out) { out << text; });
}

void write_particles_csv(std::ostream& out, const ParticleSet& p) {
  out << "id,x,y,z,radius,mass,stiffness,envelope\n" << std::setprecision(17);
  for (std::size_t i = 0; i < p.size(); ++i)
    out << i << ',' << p.x[i] << ',' << p.y[i] << ',' << p.z[i] << ',' << p.radius[i] << ','
        << p.mass[i] << ',' << p.stiffness[i] << ',' << int(p.envelope[i]) << '\n';
}

void write_joints_csv(std::ostream& out, const JointSet& joints) {
  out << "i,j,rest_length\n" << std::setprecision(17);
  for (std::size_t b = 0; b < joints.size(); ++b)
    out << joints.i[b] << ',' << joints.j[b] << ',' << joints.rest_length[b] << '\n';
}

void write_vtu(std::ostream& out, const ParticleSet& p, const JointSet& joints, const VtuFrame& f) {
  const std::size_t n = p.size(), nj = joints.size();
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << n << "\" NumberOfCells=\"" << n + nj << "\">\n<Points>\n"
      << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      << std::setprecision(10);
  for (std::size_t i = 0; i < n; ++i)
    out << p.x[i] * f.length + f.x0 << ' ' << p.y[i] * f.length + f.y0 << ' ' << p.z[i] * f.length
        << '\n';
  out << "</DataArray>\n</Points>\n<Cells>\n"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
    out << i << '\n';
  for (std::size_t b = 0; b < nj; ++b)
    out << joints.i[b] << ' ' << joints.j[b] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
    out << i + 1 << '\n';
  for (std::size_t b = 0; b < nj; ++b)
    out << n + 2 * (b + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
    out << "1\n";
  for (std::size_t b = 0; b < nj; ++b)
    out << "3\n";
  out << "</DataArray>\n</Cells>\n<PointData Scalars=\"radius\">\n"
         "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
    out << p.radius[i] * f.length << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"envelope\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i)
    out << int(p.envelope[i]) << '\n';
  auto vectors = [&](const char* name, const std::vector<double>& a, const std::vector<double>& b,
                     const std::vector<double>& c, double scale) {
    out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"" << name
        << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << a[i] * scale << ' ' << b[i] * scale << ' ' << c[i] * scale << '\n';
  };
  vectors("velocity", p.vx, p.vy, p.vz, f.velocity);
  if (p.fx.size() == n)
    vectors("force", p.fx, p.fy, p.fz, f.force);
  out << "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

namespace {

struct CsvReader {
  std::string path;
  std::ifstream in;
  long line_no = 0;

  explicit CsvReader(const std::string& p) : path(p) {
    // A device or a pipe would be read without end (/dev/zero, /dev/stdin).
    std::error_code ec;
    if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec))
      throw InputError("'" + path + "' is not a regular file (allowed: a .csv file)");
    in.open(p);
    if (!in)
      throw InputError("cannot open '" + path + "': " + std::strerror(errno));
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  }
  // Next non-comment, non-empty line split on commas; false at the end of the file.
  bool next(std::vector<std::string>& fields) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r')
        line.pop_back();
      if (line.empty() || line[0] == '#')
        continue;
      fields.clear();
      std::stringstream ss(line);
      std::string f;
      while (std::getline(ss, f, ','))
        fields.push_back(f);
      if (!line.empty() && line.back() == ',')
        fields.emplace_back();
      return true;
    }
    return false;
  }
  void expect_header(const std::string& header) {
    std::vector<std::string> f;
    if (!next(f))
      fail("empty file, expected the header '" + header + "'");
    std::string got;
    for (std::size_t i = 0; i < f.size(); ++i)
      got += (i ? "," : "") + f[i];
    if (got != header)
      fail("header is '" + got + "', expected '" + header + "'");
  }
  double number(const std::string& s, const char* column) const {
    const char* b = s.c_str();
    char* e = nullptr;
    errno = 0;
    const double v = std::strtod(b, &e);
    while (e && (*e == ' ' || *e == '\t'))
      ++e;
    if (s.empty() || e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v))
      fail(std::string("column '") + column + "': '" + s + "' is not a finite number");
    return v;
  }
  long integer(const std::string& s, const char* column) const {
    const double v = number(s, column);
    if (v != std::floor(v) || std::abs(v) > 4e9)
      fail(std::string("column '") + column + "': '" + s + "' is not an integer id");
    return static_cast<long>(v);
  }
};

} // namespace

ParticleSet read_particles_csv(const std::string& path) {
  CsvReader r(path);
  r.expect_header("id,x,y,z,radius,mass,stiffness,envelope");
  ParticleSet p;
  std::vector<std::string> f;
  while (r.next(f)) {
    if (f.size() != 8)
      r.fail("expected 8 columns (id,x,y,z,radius,mass,stiffness,envelope), found " +
             std::to_string(f.size()));
    const long id = r.integer(f[0], "id");
    if (id != static_cast<long>(p.size()))
      r.fail("id " + std::to_string(id) + " out of order: ids must be 0, 1, 2, ... (expected " +
             std::to_string(p.size()) + ")");
    const double x = r.number(f[1], "x"), y = r.number(f[2], "y"), z = r.number(f[3], "z");
    const double rad = r.number(f[4], "radius"), m = r.number(f[5], "mass"),
                 k = r.number(f[6], "stiffness");
    if (rad <= 0)
      r.fail("radius " + f[4] + " must be > 0");
    if (m <= 0)
      r.fail("mass " + f[5] + " must be > 0");
    if (k <= 0)
      r.fail("stiffness " + f[6] + " must be > 0");
    const long env = r.integer(f[7], "envelope");
    if (env != 0 && env != 1)
      r.fail("envelope " + f[7] + " must be 0 or 1");
    p.add(x, y, z, rad, m, k);
    p.envelope.back() = static_cast<std::uint8_t>(env);
  }
  if (p.size() == 0)
    throw InputError(path + ": no particle rows");
  return p;
}

JointSet read_joints_csv(const std::string& path, const ParticleSet& p) {
  CsvReader r(path);
  r.expect_header("i,j,rest_length");
  JointSet joints;
  std::vector<std::string> f;
  const long n = static_cast<long>(p.size());
  while (r.next(f)) {
    if (f.size() != 3)
      r.fail("expected 3 columns (i,j,rest_length), found " + std::to_string(f.size()));
    const long i = r.integer(f[0], "i"), j = r.integer(f[1], "j");
    if (i < 0 || i >= n || j < 0 || j >= n)
      r.fail("joint " + f[0] + "-" + f[1] + " names a particle outside 0.." +
             std::to_string(n - 1));
    if (i == j)
      r.fail("joint joins particle " + f[0] + " to itself");
    const double rest = r.number(f[2], "rest_length");
    if (rest <= 0)
      r.fail("rest_length " + f[2] + " must be > 0");
    joints.add(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), rest,
               series_stiffness(p.stiffness[i], p.stiffness[j]));
  }
  return joints;
}

} // namespace softimpact::dem
