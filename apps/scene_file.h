#pragma once
// A scene file as the .prm text that deal.II's ParameterHandler reads. deal.II follows
// `include` lines and boost's JSON reader nests without a bound, both by recursion, so a file
// that includes itself or a deeply nested JSON file would overflow the stack: this reads them
// first, with bounds.
#include <string>

namespace softimpact::app {

struct SceneText {
  std::string text;  // .prm text
  std::string label; // the file's name as messages give it
};

// A .prm file (the name must end in .prm or .json) with every `include` line replaced by the file
// it names (as deal.II would read it, relative to the working directory), or a .json file's tree as
// .prm text. Throws UsageError naming the file and what is allowed for: an include cycle, includes
// nested past 8 levels, JSON nested past 32 levels, a JSON array, a JSON key or value over several
// lines (it would smuggle lines into the scene), a directory.
SceneText scene_text(const std::string& path);

} // namespace softimpact::app
