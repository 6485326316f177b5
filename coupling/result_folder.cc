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

// Whether `name` is `base` + tag + the pid of a process that no longer runs.
bool dead_commands_folder(const std::string& name, const std::string& base,
                          const std::string& tag) {
  const std::string prefix = base + tag;
  if (name.rfind(prefix, 0) != 0)
    return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
      digits.size() > 9)
    return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

void remove_dead_stages(const fs::path& out) {
  std::error_code ec;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string base = out.filename().string();
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (dead_commands_folder(name, base, ".partial-") || dead_commands_folder(name, base, ".old-"))
      fs::remove_all(e.path(), ec);
  }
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
  std::error_code ec;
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
  dem::write_atomically(dir + "/" + result_marker,
                        [](std::ostream& o) { o << "written by softimpact\n"; });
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
  fs::remove_all(stage_, ec);
  if (!fs::create_directory(stage_, ec))
    throw UsageError("cannot create the output directory '" + stage_ + "': " + ec.message());
  mark_as_result(stage_);
}

ResultFolder::~ResultFolder() {
  std::error_code ec;
  if (!committed_)
    fs::remove_all(stage_, ec);
}

void ResultFolder::commit() {
  std::error_code ec;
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
