#include "coupling/scene_file.h"

#include "coupling/scene.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace softimpact::coupling {

namespace {

namespace fs = std::filesystem;

constexpr int include_depth = 8; // a scene has none or one
constexpr int json_depth = 32;   // a scene has two levels

constexpr std::uintmax_t largest_scene = 1 << 20; // bytes; the longest scene has 2 kB

std::string file_text(const std::string& path, const std::string& named_by) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw UsageError(named_by + "'" + path + "' is a directory (allowed: a .prm or .json file)");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    throw UsageError(named_by + "cannot open the parameter file '" + path + "'");
  struct stat st {};
  // A device or a pipe would be read without end (/dev/zero, /dev/stdin).
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw UsageError(named_by + "'" + path +
                     "' is not a regular file (allowed: a .prm or .json file)");
  }
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
    // A file that errs when read (/proc/self/mem) is not read as empty.
    if (n < 0 || text.size() + static_cast<std::size_t>(n) > largest_scene) {
      ::close(fd);
      throw UsageError(named_by + "'" + path + "' " +
                       (n < 0 ? "cannot be read (allowed: a .prm or .json file)"
                              : "has over 1 MiB (allowed: a parameter file of at most 1 MiB)"));
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

// The file named by an `include` line (deal.II's form: the word, then the file), or "".
std::string included_file(std::string line) {
  line = line.substr(0, line.find('#'));
  const std::size_t a = line.find_first_not_of(" \t");
  if (a == std::string::npos || line.compare(a, 7, "include") != 0 || a + 7 >= line.size() ||
      (line[a + 7] != ' ' && line[a + 7] != '\t'))
    return "";
  const std::size_t b = line.find_first_not_of(" \t", a + 7);
  const std::size_t e = line.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : line.substr(b, e - b + 1);
}

// The entries that name files (Impactor/Particles file, Joints file, Target/Plate file).
bool names_a_file(const std::string& entry) {
  return entry == "Plate file" || entry == "Particles file" || entry == "Joints file";
}

// A line that sets an entry naming a file, with a relative path made absolute from `folder` (the
// folder of the file the line is written in, as include lines are): the scene reads the same
// wherever it is run from, and its copies (a checkpoint's, a result's) read as the scene did.
// The line is read as the grammar reads it (coupling/parameter_table.h).
std::string with_absolute_file(const std::string& line, const fs::path& folder) {
  std::string name, value;
  if (!set_statement(line, name, value) || !names_a_file(name) || value.empty() ||
      fs::path(value).is_absolute())
    return line;
  const std::string indent = line.substr(0, line.find_first_not_of(" \t"));
  return indent + "set " + name + " = " + fs::absolute(folder / value).lexically_normal().string();
}

fs::path folder_of(const std::string& path) {
  return fs::path(path).parent_path();
}

void inline_includes(const std::string& path, std::vector<fs::path>& chain, SceneText& out,
                     int& included) {
  const std::string named_by =
      chain.empty() ? "" : "in parameter file '" + chain.back().string() + "': include ";
  const std::string text = file_text(path, named_by);
  const fs::path me = fs::weakly_canonical(path);
  for (const fs::path& p : chain)
    if (p == me) {
      std::string cycle;
      for (const fs::path& q : chain)
        cycle += q.string() + " -> ";
      throw UsageError("parameter file '" + path + "' includes itself (" + cycle + me.string() +
                       "; allowed: includes without a cycle)");
    }
  if (static_cast<int>(chain.size()) >= include_depth)
    throw UsageError("parameter file '" + path + "': includes nested deeper than " +
                     std::to_string(include_depth) + " files (allowed: at most " +
                     std::to_string(include_depth) + ")");
  const bool own = chain.empty(); // the scene file itself, whose lines messages may quote
  chain.push_back(me);
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::string inc = included_file(line);
    if (!inc.empty() && fs::path(inc).is_relative())
      inc = (folder_of(path) / inc).lexically_normal().string(); // from the including file's folder
    if (inc.empty()) {
      out.text += with_absolute_file(line, folder_of(path)) + '\n';
      out.origins.push_back({path, number, own});
    } else {
      inline_includes(inc, chain, out, included);
      ++included;
    }
  }
  chain.pop_back();
}

// JSON nesting, counted outside strings before boost's recursive reader sees the text.
void check_json_depth(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (c == '\n')
      ++line;
    if (in_string) {
      in_string = escaped || c != '"';
      escaped = !escaped && c == '\\';
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '{' || c == '[')
      ++depth;
    else if (c == '}' || c == ']')
      --depth;
    if (depth > json_depth)
      throw UsageError("in parameter file '" + path + "': line " + std::to_string(line) +
                       ": JSON nested deeper than " + std::to_string(json_depth) +
                       " levels (allowed: at most " + std::to_string(json_depth) +
                       "; a scene has two)");
  }
}

bool one_line(const std::string& s) {
  return s.find_first_of("\r\n") == std::string::npos;
}

// JSON scenes are turned into .prm text, so that a bad value gets the same message as in a
// .prm file (deal.II's own JSON reader does not name the entry). Objects are subsections,
// strings or numbers are entries.
void json_to_prm(const std::string& path, const boost::property_tree::ptree& node,
                 const std::string& indent, std::ostringstream& out) {
  for (const auto& [key, child] : node) {
    if (key.empty())
      throw UsageError("in parameter file '" + path + "': JSON arrays are not parameters (near '" +
                       child.data() + "')");
    if (!one_line(key) || !one_line(child.data()))
      throw UsageError("in parameter file '" + path + "': the JSON entry '" +
                       key.substr(0, key.find_first_of("\r\n")) +
                       "' spans several lines (allowed: a key and a value of one line each)");
    if (child.empty()) {
      out << with_absolute_file(indent + "set " + key + " = " + child.data(), folder_of(path))
          << "\n";
    } else {
      out << indent << "subsection " << key << "\n";
      json_to_prm(path, child, indent + "  ", out);
      out << indent << "end\n";
    }
  }
}

} // namespace

SceneText scene_text(const std::string& path) {
  const bool json = path.size() > 5 && path.substr(path.size() - 5) == ".json";
  const bool prm = path.size() > 4 && path.substr(path.size() - 4) == ".prm";
  if (!json && !prm)
    throw UsageError("parameter file '" + path + "' must end in .prm or .json");
  if (json) {
    const std::string text = file_text(path, "");
    check_json_depth(path, text);
    boost::property_tree::ptree tree;
    std::istringstream in(text);
    try {
      boost::property_tree::read_json(in, tree);
    } catch (const boost::property_tree::json_parser_error& e) {
      throw UsageError("in parameter file '" + path + "': line " + std::to_string(e.line()) + ": " +
                       e.message());
    }
    std::ostringstream prm;
    json_to_prm(path, tree, "", prm);
    return {prm.str(), path + " (as .prm)", {}};
  }
  std::vector<fs::path> chain;
  SceneText scene;
  int included = 0;
  inline_includes(path, chain, scene, included);
  scene.label = path;
  return scene;
}

} // namespace softimpact::coupling
