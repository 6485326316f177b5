#pragma once
// Checkpoints of a command (docs/reliability.md). With --checkpoint-every N (steps) or Ns (wall
// seconds), each run of the command saves its whole state into OUT.checkpoint/, beside the
// output folder OUT, every N steps or seconds: one file per run, replaced atomically, checked
// by a checksum and bound to the command that wrote it. `--resume OUT` takes the command up
// as it was started (its arguments, working folder and scene are in the folder) and gives the
// outputs of the run that was never interrupted, bit for bit (wall times apart). A study keeps
// its finished runs there too, so that a resumed study runs only what is left.
//
// The folder is made at the first save (a command refused or failed before it leaves none),
// kept by a stop (SIGINT, SIGTERM save a last state) or a kill (the last state saved), and
// removed once the command has its result, or when it fails otherwise (a run that diverged
// would diverge again).

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace softimpact::coupling {

struct CheckpointPolicy {
  long steps = 0;     // save every this many steps (0: not by steps)
  double seconds = 0; // or every this many wall seconds (0: not by time)
  bool on() const { return steps > 0 || seconds > 0; }
};

// Saves every `every`: N (steps) or Ns (wall seconds), N a whole number from 1. Throws
// UsageError for anything else.
CheckpointPolicy checkpoint_policy(const std::string& every);

// A command's arguments, after its name.
using Args = std::vector<std::string>;

// The arguments a command runs with: `given`, or with --resume OUT the arguments it was
// started with (the working folder becomes the one it was started in), with those of
// `may_change` that `given` sets instead. Throws UsageError for a folder that holds no
// checkpoint of `command`, one that does not read, or another option beside --resume.
struct CommandLine {
  Args args;
  bool resumed = false;
  std::string resumed_folder; // the checkpoint folder, absolute (resumed only)
};
CommandLine command_line(const std::string& command, const Args& given,
                         const std::vector<std::string>& may_change_values,
                         const std::vector<std::string>& may_change_flags);

class Checkpoints {
public:
  // Off: nothing is saved or read.
  Checkpoints() = default;
  // The checkpoints of `command` writing `out`, run as `line` says. scene: the path of its scene
  // file in the arguments (empty: none), which the folder keeps as scene_copy (a file name)
  // with the bytes scene_text; inputs: the other files the command reads. The command file
  // holds the SHA-256 of each, and every saved file is keyed on the command file's digest. A
  // fresh command is refused if OUT.checkpoint holds an unfinished one or is in use; a resumed
  // one if `out` is not the folder it resumes, if another process holds it, or if the scene's
  // copy or an input is not the bytes the command started with.
  Checkpoints(const CheckpointPolicy& policy, const std::string& command, const std::string& out,
              const CommandLine& line, const std::string& scene, const std::string& scene_copy,
              const std::string& scene_text, const std::vector<std::string>& inputs = {});
  // A folder made (for frames) but never given its command file goes: a command that failed
  // before its first save leaves none.
  ~Checkpoints();
  Checkpoints(const Checkpoints&) = delete;
  Checkpoints& operator=(const Checkpoints&) = delete;
  bool on() const { return policy_.on(); }
  bool resumed() const { return resumed_; }
  const std::string& command() const { return command_; }
  const CheckpointPolicy& policy() const { return policy_; }
  const std::string& folder() const { return folder_; }
  std::string path(const std::string& name) const { return folder_ + "/" + name; }

  // Writes `bytes` as the folder's file `name` (made with its command file at the first save),
  // atomically, and lists it as saved; reads one back, checked (UsageError naming it when it
  // fails a check). has(): whether a resumed command has it; UsageError when it was saved and
  // is gone (a removed state would quietly restart its run). drop(): no longer listed, then
  // removed. Safe from several threads (side by side runs save their own files).
  void save(const std::string& name, const std::string& bytes) const;
  bool has(const std::string& name) const;
  std::string load(const std::string& name) const;
  void drop(const std::string& name) const;
  // Once the command has its result, or failed other than by a stop: the folder goes.
  void remove() const;

  // How to resume, for messages.
  std::string resume_hint() const;
  // Once a stop was asked for (coupling/stop_request.h), after side-by-side runs that each stopped
  // and saved their states: throws Stopped, saying how to resume when they saved.
  void stop_runs_if_asked() const;
  // Makes the folder and its command file now (save() does at its first call); nothing when
  // off or resumed.
  void open() const;

private:
  // The folder's lock, held to the end of the process: one command at a time uses it.
  void lock() const;
  // Whether an entry of the folder is one softimpact writes (the command file, the lock, the
  // scene's copy, runs' states, finished runs and frames, coupled's runs, their temporaries);
  // anything else is the user's, which a removal keeps, and the folder with it.
  bool own_entry(const std::string& name) const;
  void remove_own_entries(bool say_what_stays) const;
  // The folder's file `saved`: the names save() wrote and drop() did not take back.
  void write_saved_list() const;
  void read_saved_list();
  CheckpointPolicy policy_;
  std::string command_, out_, folder_, key_, command_file_, scene_copy_, scene_text_;
  bool resumed_ = false;
  mutable std::once_flag opened_;
  mutable int lock_fd_ = -1;
  mutable std::mutex saved_mutex_;
  mutable std::set<std::string> saved_;
};

// When one run saves: after the policy's number of steps or seconds since its last save.
class SaveClock {
public:
  explicit SaveClock(const CheckpointPolicy& p);
  bool due(long step);

private:
  CheckpointPolicy p_;
  double last_;
};

// The folder beside `out` that holds its command's checkpoints.
std::string checkpoint_folder(const std::string& out);

} // namespace softimpact::coupling
