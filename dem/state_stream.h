#pragma once
// A run's state as bytes, for checkpoints: numbers as their exact bits (a resumed run must
// continue bit for bit), in named sections so that a file of another version or kind is
// refused by name rather than read as something else. The byte order is the machine's: a
// checkpoint resumes on the machine kind that wrote it.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace softimpact::dem {

// A state that does not read: truncated, of another version, or not a state at all.
struct StateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StateWriter {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "bits only");
    const char* b = reinterpret_cast<const char*>(&v);
    bytes_.append(b, sizeof(T));
  }
  template <class T> void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "bits only");
    put<std::uint64_t>(v.size());
    if (!v.empty())
      bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  // Opens a section: the reader expects the same name there.
  void section(const std::string& name) { put(name); }
  const std::string& bytes() const { return bytes_; }

private:
  std::string bytes_;
};

class StateReader {
public:
  // Reads `bytes` in place: they must outlive the reader.
  explicit StateReader(const std::string& bytes) : bytes_(bytes) {}
  explicit StateReader(std::string&&) = delete;
  template <class T> T get() {
    static_assert(std::is_trivially_copyable_v<T>, "bits only");
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T> void get(T& v) { v = get<T>(); }
  template <class T> void get(std::vector<T>& v) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / sizeof(T))
      throw StateError("the state is truncated (a list of " + std::to_string(n) +
                       " items runs past its end)");
    v.resize(n);
    if (n > 0) // an empty vector's data() may be null
      std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  void get(std::string& s) {
    std::vector<char> c;
    get(c);
    s.assign(c.begin(), c.end());
  }
  // Throws unless the next section is `name`.
  void section(const std::string& name);
  bool at_end() const { return at_ == bytes_.size(); }

private:
  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_)
      throw StateError("the state is truncated");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

inline void StateReader::section(const std::string& name) {
  std::string found;
  try {
    get(found);
  } catch (const StateError&) {
    throw StateError("the state ends before its section '" + name + "'");
  }
  if (found != name)
    throw StateError("the state has no section '" + name + "' where expected (another version?)");
}

} // namespace softimpact::dem
