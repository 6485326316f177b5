#include "coupling/result_folder.h"
#include "coupling/usage_error.h"
#include "dem/io.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace fs = std::filesystem;

namespace {

// The file a stage carries while it is one: the pid of the process that made it. A folder is
// taken for a dead command's stage only with it, never by its name alone (a user's
// `results.partial-77777/` stays).
constexpr const char* stage_marker = ".softimpact-stage";

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  std::string text;
  std::getline(in, text);
  return text;
}

// Whether `folder` is the stage of `out` that a process, now dead, made and recorded.
bool dead_commands_stage(const fs::path& folder, const std::string& base) {
  const std::string name = folder.filename().string(), prefix = base + ".partial-";
  if (name.rfind(prefix, 0) != 0)
    return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
      digits.size() > 9)
    return false;
  std::error_code ec;
  if (!fs::is_regular_file(folder / stage_marker, ec) || file_text(folder / stage_marker) != digits)
    return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

void remove_dead_stages(const fs::path& out) {
  std::error_code ec;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string base = out.filename().string();
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (e.is_directory(ec) && !e.is_symlink(ec) && dead_commands_stage(e.path(), base))
      fs::remove_all(e.path(), ec);
}

bool replaceable(const fs::path& out) {
  std::error_code ec;
  return fs::is_empty(out, ec) || fs::exists(out / result_marker, ec);
}

} // namespace

void check_output_directory(const std::string& dir, const std::string& named_by) {
  auto refuse = [&](const std::string& why) {
    throw UsageError(named_by + " = '" + dir.substr(0, 80) + (dir.size() > 80 ? "..." : "") + "' " +
                     why);
  };
  if (dir.empty())
    refuse("is empty (allowed: a directory path)");
  if (dir.size() > 4000)
    refuse("has " + std::to_string(dir.size()) + " bytes (allowed: a path of at most 4000)");
  for (const fs::path& part : fs::path(dir))
    if (part.string().size() > 255)
      refuse("has a name of " + std::to_string(part.string().size()) +
             " bytes (allowed: at most 255 per name)");
  // The folder's own name takes the stage's suffix (.partial-<pid>) beside it.
  const fs::path normal = fs::path(dir).lexically_normal();
  const std::string last =
      (normal.filename().empty() ? normal.parent_path() : normal).filename().string();
  if (last.empty() || last == "." || last == "..")
    refuse("names no folder of its own (allowed: a path that ends in a folder's name)");
  constexpr std::size_t stage_suffix = 19; // ".partial-" and ten digits
  if (last.size() > 255 - stage_suffix)
    refuse("ends in a name of " + std::to_string(last.size()) + " bytes (allowed: at most " +
           std::to_string(255 - stage_suffix) + ", so that its stage's name fits)");
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(dir, ec)))
    refuse("is a symbolic link (allowed: a folder, or a path to make one; the result replaces "
           "the folder at that path)");
  fs::path p = fs::absolute(dir, ec);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec))
    refuse("exists and is not a directory (allowed: a directory, or a path to make one)");
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path())
    p = p.parent_path();
  if (!fs::is_directory(p, ec))
    refuse("lies under " + p.string() + ", which is not a directory");
  if (fs::is_directory(dir, ec) && !replaceable(dir))
    refuse("holds files that softimpact did not write (allowed: a new or empty directory, or "
           "an earlier result, which the new one replaces)");
}

void mark_as_result(const std::string& dir) {
  dem::write_text_atomically(dir + "/" + result_marker, "written by softimpact\n");
}

ResultFolder::ResultFolder(const std::string& out) {
  fs::path o = fs::path(out).lexically_normal();
  if (o.filename().empty())
    o = o.parent_path(); // "results/" names "results"
  out_ = o.string();
  check_output_directory(out_, "the output directory");
  std::error_code ec;
  if (o.has_parent_path())
    fs::create_directories(o.parent_path(), ec);
  remove_dead_stages(o);
  stage_ = out_ + ".partial-" + std::to_string(::getpid());
  // A stage of this pid is an earlier process's that had the same pid; anything else of that
  // name is the user's, and in the way.
  if (fs::exists(stage_, ec)) {
    if (!fs::is_regular_file(fs::path(stage_) / stage_marker, ec))
      throw UsageError("'" + stage_ +
                       "' is in the way of the output's stage and was not made by softimpact "
                       "(allowed: move or remove it)");
    fs::remove_all(stage_, ec);
  }
  if (!fs::create_directory(stage_, ec))
    throw UsageError("cannot create the output directory '" + stage_ + "': " + ec.message());
  dem::write_text_atomically(stage_ + "/" + stage_marker, std::to_string(::getpid()) + "\n");
  mark_as_result(stage_);
}

ResultFolder::~ResultFolder() {
  std::error_code ec;
  if (!committed_)
    fs::remove_all(stage_, ec);
}

void ResultFolder::commit() {
  std::error_code ec;
  fs::remove(stage_ + "/" + stage_marker, ec); // a result now, no one's stage
  if (fs::exists(out_, ec)) {
    // One step: DIR is the old result or the new one at every instant.
    if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error("cannot move the result into '" + out_ +
                               "': " + std::strerror(errno));
    committed_ = true;
    fs::remove_all(stage_, ec); // now the previous result
    return;
  }
  fs::rename(stage_, out_);
  committed_ = true;
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("cannot create the output directory '" + dir + "': " + ec.message());
}

} // namespace softimpact::coupling
