#include "coupling/checkpoints.h"

#include "coupling/stop_request.h"
#include "coupling/usage_error.h"
#include "dem/checked_file.h"
#include "dem/digest.h"
#include "dem/io.h"
#include "dem/state_stream.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

namespace softimpact::coupling {

namespace fs = std::filesystem;

namespace {

// Version 4: SHA-256 sums, the command bound to its inputs' digests, the list of saved states.
// Version 5: a run's state holds its damage watch (coupling/damage_watch.h).
constexpr dem::FileFormat checkpoint_format{"checkpoint", 6};

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The body of a checkpoint file, or UsageError naming the file and its fault.
std::string unchecked(const std::string& path, const std::string& key) {
  const dem::CheckedBody file = dem::read_checked_file(path, checkpoint_format, key);
  if (file.fault == dem::CheckedBody::Fault::unreadable)
    throw UsageError("cannot read the checkpoint file '" + path + "'");
  if (file.fault == dem::CheckedBody::Fault::key)
    throw UsageError("the checkpoint file '" + path +
                     "' was saved by another run (another command line, scene or input) than "
                     "the one this folder resumes; remove its folder to start the command again");
  if (!file.ok())
    throw UsageError("the checkpoint file '" + path + "' " + file.why +
                     "; remove its folder to start the command again");
  return file.body;
}

// A file the command reads (its scene's copy, the files the scene names) and its digest when
// the command started: a resume goes on only with the same bytes.
struct Input {
  std::string path, digest;
};

struct StoredCommand {
  std::string command, cwd;
  Args args;
  std::vector<Input> inputs;
};

std::string command_body(const StoredCommand& c) {
  dem::StateWriter w;
  w.section("command");
  w.put(c.command);
  w.put(c.cwd);
  w.put<std::uint64_t>(c.args.size());
  for (const std::string& a : c.args)
    w.put(a);
  w.put<std::uint64_t>(c.inputs.size());
  for (const Input& i : c.inputs) {
    w.put(i.path);
    w.put(i.digest);
  }
  return w.bytes();
}

StoredCommand parse_command(const std::string& path, const std::string& body) {
  try {
    dem::StateReader r(body);
    r.section("command");
    StoredCommand c;
    r.get(c.command);
    r.get(c.cwd);
    const auto n = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      c.args.emplace_back();
      r.get(c.args.back());
    }
    const auto inputs = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < inputs; ++k) {
      c.inputs.emplace_back();
      r.get(c.inputs.back().path);
      r.get(c.inputs.back().digest);
    }
    return c;
  } catch (const dem::StateError& e) {
    throw UsageError("the checkpoint file '" + path + "' does not read: " + e.what());
  }
}

StoredCommand read_command(const std::string& path) {
  return parse_command(path, unchecked(path, "command"));
}

// Refuses a resume whose inputs are not the bytes the command started with.
void check_inputs(const std::string& folder, const std::vector<Input>& inputs) {
  for (const Input& i : inputs) {
    std::string bytes;
    try {
      bytes = dem::file_bytes(i.path);
    } catch (const std::exception&) {
      throw UsageError("--resume: '" + i.path +
                       "', which the checkpointed command reads, is gone or unreadable; restore "
                       "it, or remove " +
                       folder + " to start the command again");
    }
    if (dem::sha256_hex(bytes) != i.digest)
      throw UsageError("--resume: '" + i.path +
                       "' has changed since the command was checkpointed (its SHA-256 differs): "
                       "it would continue with other input; restore it, or remove " +
                       folder + " to start the command again");
  }
}

bool listed(const std::vector<std::string>& names, const std::string& a) {
  return std::find(names.begin(), names.end(), a) != names.end();
}

} // namespace

std::string checkpoint_folder(const std::string& out) {
  std::string o = fs::path(out).lexically_normal().string(); // "out/." is "out/"
  while (o.size() > 1 && o.back() == '/')
    o.pop_back();
  return o + ".checkpoint";
}

CheckpointPolicy checkpoint_policy(const std::string& v) {
  CheckpointPolicy p;
  const bool by_time = !v.empty() && v.back() == 's';
  const std::string digits = by_time ? v.substr(0, v.size() - 1) : v;
  const bool whole =
      !digits.empty() && digits.size() <= 12 &&
      std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
  const long n = whole ? std::stol(digits) : 0;
  if (n < 1)
    throw UsageError("--checkpoint-every '" + v +
                     "' is neither a number of steps (N) nor of wall seconds (Ns), N a whole "
                     "number from 1");
  if (by_time)
    p.seconds = static_cast<double>(n);
  else
    p.steps = n;
  return p;
}

CommandLine command_line(const std::string& command, const Args& given,
                         const std::vector<std::string>& may_change_values,
                         const std::vector<std::string>& may_change_flags) {
  const auto at = std::find(given.begin(), given.end(), "--resume");
  if (at == given.end())
    return {given, false, ""};
  if (at + 1 == given.end() || at[1].rfind("--", 0) == 0)
    throw UsageError("--resume needs the output folder of the command to continue");
  const std::string out = at[1];
  Args changes;
  for (std::size_t k = 0; k < given.size(); ++k) {
    const std::string& a = given[k];
    if (given.begin() + k == at) {
      ++k;
      continue;
    }
    if (listed(may_change_flags, a)) {
      changes.push_back(a);
    } else if (listed(may_change_values, a)) {
      if (k + 1 == given.size())
        throw UsageError("option " + a + " needs a value");
      changes.push_back(a);
      changes.push_back(given[++k]);
    } else {
      std::string allowed;
      for (const auto* list : {&may_change_values, &may_change_flags})
        for (const std::string& n : *list)
          allowed += (allowed.empty() ? "" : ", ") + n;
      throw UsageError("--resume continues the command as it was started: '" + a +
                       "' cannot be given with it (allowed beside it: " + allowed + ")");
    }
  }
  const std::string folder = checkpoint_folder(out);
  if (!fs::is_regular_file(folder + "/command"))
    throw UsageError("--resume " + out + ": there is no checkpoint to continue (no " + folder +
                     "/command; a command saves one with --checkpoint-every)");
  const StoredCommand c = read_command(folder + "/command");
  if (c.command != command)
    throw UsageError("--resume " + out + ": the checkpoint there is of `softimpact " + c.command +
                     "`, not of `softimpact " + command + "`");
  const std::string absolute = fs::absolute(folder).lexically_normal().string();
  if (::chdir(c.cwd.c_str()) != 0)
    throw UsageError("--resume " + out + ": the command was started in '" + c.cwd +
                     "', which is no longer there");
  // The stored arguments, less those the resumed call sets again.
  Args args;
  for (std::size_t k = 0; k < c.args.size(); ++k) {
    const std::string& a = c.args[k];
    const bool value = listed(may_change_values, a) && k + 1 < c.args.size();
    if (listed(changes, a) && (value || listed(may_change_flags, a))) {
      k += value ? 1 : 0;
      continue;
    }
    args.push_back(a);
  }
  args.insert(args.end(), changes.begin(), changes.end());
  return {args, true, absolute};
}

Checkpoints::Checkpoints(const CheckpointPolicy& policy, const std::string& command,
                         const std::string& out, const CommandLine& line, const std::string& scene,
                         const std::string& scene_copy, const std::string& scene_text,
                         const std::vector<std::string>& inputs)
    : policy_(policy), command_(command), out_(out), folder_(checkpoint_folder(out)),
      scene_copy_(scene_copy), scene_text_(scene_text), resumed_(line.resumed) {
  if (resumed_) {
    std::error_code ec;
    if (!fs::equivalent(folder_, line.resumed_folder, ec))
      throw UsageError("--resume: the checkpoint in " + line.resumed_folder +
                       " was written for the output folder " + out);
    lock();
    command_file_ = unchecked(folder_ + "/command", "command");
    check_inputs(folder_, parse_command(folder_ + "/command", command_file_).inputs);
    key_ = dem::sha256_hex(command_file_);
    read_saved_list();
    // A save cut short leaves its temporary file.
    for (const auto& e : fs::directory_iterator(folder_, ec))
      if (e.path().filename().string().find(".tmp.") != std::string::npos)
        fs::remove(e.path(), ec);
    return;
  }
  if (!on()) {
    if (fs::exists(folder_ + "/command"))
      std::cerr << "warning: " << folder_ << " holds the checkpoint of an unfinished `softimpact "
                << command << "`: `softimpact " << command << " --resume " << out
                << "` would replace this command's result with that one's\n";
    return;
  }
  if (fs::exists(folder_ + "/command"))
    throw UsageError(folder_ + " holds the checkpoint of an unfinished `softimpact " + command +
                     "`: continue it with `softimpact " + command + " --resume " + out +
                     "`, or remove " + folder_ + " to start again");
  if (fs::exists(folder_) && !fs::is_directory(folder_))
    throw UsageError("the checkpoint folder " + folder_ + " is a file in the way");
  std::error_code ec;
  if (fs::exists(folder_)) { // a folder whose first save was cut short, unless one is under way
    lock();
    remove_own_entries(false);
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  StoredCommand c{command, fs::current_path().string(), line.args, {}};
  const std::string copy = (fs::absolute(folder_) / scene_copy_).lexically_normal().string();
  if (!scene.empty())
    for (std::string& a : c.args)
      if (a == scene)
        a = copy;
  if (!scene_text_.empty())
    c.inputs.push_back({copy, dem::sha256_hex(scene_text_)});
  for (const std::string& f : inputs)
    try {
      c.inputs.push_back(
          {fs::absolute(f).lexically_normal().string(), dem::sha256_hex(dem::file_bytes(f))});
    } catch (const std::runtime_error&) {
      throw UsageError("cannot read '" + f + "', which the scene names (allowed: a readable file)");
    }
  command_file_ = command_body(c);
  key_ = dem::sha256_hex(command_file_);
}

Checkpoints::~Checkpoints() {
  if (on() && !resumed_ && fs::is_directory(folder_) && !fs::exists(folder_ + "/command"))
    remove_own_entries(true);
  if (lock_fd_ >= 0)
    ::close(lock_fd_);
}

void Checkpoints::lock() const {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec)
    throw UsageError("cannot create the checkpoint folder " + folder_ + ": " + ec.message());
  if (lock_fd_ < 0)
    lock_fd_ = ::open((folder_ + "/lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw UsageError(folder_ + " is in use by another softimpact process (or cannot be locked): "
                               "wait for it to end, or stop it");
}

void Checkpoints::open() const {
  if (!on())
    return;
  std::call_once(opened_, [&] {
    if (resumed_)
      return;
    lock();
    if (!scene_text_.empty())
      dem::write_atomically(
          folder_ + "/" + scene_copy_, [&](std::ostream& o) { o << scene_text_; }, true);
    // Last: a folder with its command file is one that resumes.
    dem::write_checked_file(folder_ + "/command", checkpoint_format, "command", command_file_,
                            true);
  });
}

void Checkpoints::save(const std::string& name, const std::string& bytes) const {
  open();
  dem::write_checked_file(path(name), checkpoint_format, key_, bytes, true);
  const std::lock_guard<std::mutex> hold(saved_mutex_);
  if (saved_.insert(name).second)
    write_saved_list();
}

bool Checkpoints::has(const std::string& name) const {
  if (!resumed_)
    return false;
  if (fs::is_regular_file(path(name)))
    return true;
  const std::lock_guard<std::mutex> hold(saved_mutex_);
  if (saved_.count(name))
    throw UsageError("--resume: the saved state " + path(name) +
                     " is missing (it was saved, then removed): the command cannot go on as it "
                     "was; remove " +
                     folder_ + " to start it again");
  return false;
}

void Checkpoints::write_saved_list() const {
  std::string names;
  for (const std::string& n : saved_)
    names += n + '\n';
  dem::write_checked_file(path("saved"), checkpoint_format, key_, names, true);
}

void Checkpoints::read_saved_list() {
  if (!fs::exists(path("saved")))
    return; // nothing was saved yet
  std::istringstream names(unchecked(path("saved"), key_));
  for (std::string n; std::getline(names, n);)
    saved_.insert(n);
}

std::string Checkpoints::load(const std::string& name) const {
  return unchecked(path(name), key_);
}

void Checkpoints::drop(const std::string& name) const {
  {
    const std::lock_guard<std::mutex> hold(saved_mutex_);
    if (saved_.erase(name))
      write_saved_list(); // first: a listed state that is gone would be refused
  }
  std::error_code ec;
  fs::remove(path(name), ec);
}

void Checkpoints::remove() const {
  if (on() || resumed_)
    remove_own_entries(true);
}

bool Checkpoints::own_entry(const std::string& name) const {
  const std::string base = name.substr(0, name.find(".tmp.")); // an atomic write's temporary
  auto ends_in = [&](const std::string& tail) {
    return base.size() > tail.size() &&
           base.compare(base.size() - tail.size(), tail.size(), tail) == 0;
  };
  return base == "command" || base == "lock" || base == "runs" || base == "saved" ||
         (!scene_copy_.empty() && base == scene_copy_) || ends_in(".state") || ends_in(".done") ||
         ends_in(".vtk");
}

void Checkpoints::remove_own_entries(bool say_what_stays) const {
  std::error_code ec;
  std::vector<fs::path> own;
  bool foreign = false;
  for (const auto& e : fs::directory_iterator(folder_, ec)) {
    if (own_entry(e.path().filename().string()))
      own.push_back(e.path());
    else
      foreign = true;
  }
  // A folder of ours alone leaves in one rename before its files are deleted: a kill while they
  // are (milliseconds, with a run's frames) then leaves no checkpoint beside the finished
  // result it belongs to, only the renamed remains, which the next removal clears.
  const fs::path gone = folder_ + ".removed";
  fs::remove_all(gone, ec);
  if (!foreign && !own.empty()) {
    fs::rename(folder_, gone, ec);
    if (!ec) {
      fs::remove_all(gone, ec);
      return;
    }
    ec.clear();
  }
  for (const fs::path& p : own)
    fs::remove_all(p, ec);
  if (!fs::remove(folder_, ec) && fs::exists(folder_) && say_what_stays)
    std::cerr << "note: kept " << folder_ << ": it holds files softimpact did not write\n";
}

std::string Checkpoints::resume_hint() const {
  return "softimpact " + command_ + " --resume " + out_;
}

void Checkpoints::stop_runs_if_asked() const {
  if (const int signal = stop_signal())
    throw Stopped(
        signal, on() ? "; the runs' states are saved: continue with `" + resume_hint() + "`" : "");
}

SaveClock::SaveClock(const CheckpointPolicy& p) : p_(p), last_(seconds_now()) {}

bool SaveClock::due(long step) {
  bool due = p_.steps > 0 && step % p_.steps == 0;
  if (p_.seconds > 0) {
    const double now = seconds_now();
    due = due || now - last_ >= p_.seconds;
    if (due)
      last_ = now;
  }
  return due;
}

} // namespace softimpact::coupling
