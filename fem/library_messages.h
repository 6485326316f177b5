#pragma once
// deal.II's exceptions say what went wrong inside a banner (file, line, function, violated
// condition, stack trace) over many lines: what reaches a user is the one line that says it.
// deal.II-free, so that the command line's last-resort handler can use it.
#include <string>

namespace softimpact::fem {

// The message of an exception's what(): for a deal.II banner its "Additional information"
// (or, without one, its violated condition) on one line, without the stack trace; any other
// text with its line breaks and runs of spaces folded.
std::string one_line(const std::string& what);

} // namespace softimpact::fem
