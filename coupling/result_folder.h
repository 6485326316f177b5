#pragma once
// A command's output folder, made whole or not at all. The files go into a staged folder beside
// it (DIR.partial-<pid>), which takes DIR's place in one atomic exchange once complete, so DIR
// is always either the previous result or the new one, never a mix. A command that fails
// leaves DIR as it was and removes its stage; the stage of one that was killed (SIGKILL) is
// removed by the next command that writes DIR. A DIR that holds files softimpact did not write
// is refused rather than replaced.
#include <string>

namespace softimpact::coupling {

class ResultFolder {
public:
  // Makes the stage (after removing dead commands' stages of `out`); throws UsageError if
  // `out` is a file, or a folder of other files.
  explicit ResultFolder(const std::string& out);
  ~ResultFolder(); // removes the stage unless committed
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  const std::string& path() const { return stage_; }
  // The stage becomes `out`; the previous `out`, if any, is removed.
  void commit();

private:
  std::string out_, stage_;
  bool committed_ = false;
};

// The file that marks a folder as a softimpact result (and so one a new result may replace).
constexpr const char* result_marker = ".softimpact-result";
void mark_as_result(const std::string& dir);

// Refuses, before any work, an output path that cannot be made (empty, a name over 255
// bytes, a file in its way) or that holds files softimpact did not write; named_by: "--out"
// or "Run/Output directory".
void check_output_directory(const std::string& dir, const std::string& named_by);

// Makes dir (and parents); throws UsageError naming it if impossible.
void make_directory(const std::string& dir);

} // namespace softimpact::coupling
