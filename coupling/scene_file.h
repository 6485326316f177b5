#pragma once
// A scene file as one .prm text for the scene grammar (coupling/parameter_table.h): `include` lines
// replaced by the files they name, and JSON turned into .prm, both with bounds (boost's JSON
// reader recurses without one, and a file that includes itself would never end).
#include "coupling/parameter_table.h"

#include <string>
#include <vector>

namespace softimpact::coupling {

struct SceneText {
  std::string text;                // .prm text
  std::string label;               // the file's name as messages give it
  std::vector<LineOrigin> origins; // each line's file and line (none: JSON's generated text)
};

// A .prm file (the name must end in .prm or .json) with every `include` line replaced by the file
// it names, or a .json file's tree as .prm text. A relative path, in an include line or in an
// entry that names a file (Plate file, Particles file, Joints file), is taken from the folder of
// the file it is written in, and the text holds it made absolute: the text reads the same from
// any folder, so that a copy of it (a checkpoint's, a result's) is the scene itself. Throws
// UsageError naming the file and what is allowed for: an include cycle, includes nested past 8
// levels, JSON nested past 32 levels, a JSON array, a JSON key or value over several lines (it
// would smuggle lines into the scene), a directory, a file that is not regular or does not read (a
// device, /proc/self/mem). Messages quote lines of the scene file itself only, never of a file it
// includes.
SceneText scene_text(const std::string& path);

} // namespace softimpact::coupling
