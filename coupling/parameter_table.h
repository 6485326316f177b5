#pragma once
// The grammar of a scene file: sections of declared entries, each with a default, a pattern
// (a range, a choice or free text) and its documentation. It reads .prm text as deal.II's
// ParameterHandler reads it (`subsection` / `set NAME = VALUE` / `end`, `#` comments, a
// trailing `\` joining lines, numbers read by the same stream extraction, so the same bits)
// and prints the entries back in deal.II's order. It is ours so that a build without the plate
// needs no deal.II; the plate's own file (fem/) keeps deal.II's reader.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace softimpact::coupling {

// What an entry allows; its description is deal.II's ("[Double 0...1 (inclusive)]").
struct Pattern {
  enum class Kind { real, integer, flag, choice, text };
  Kind kind = Kind::text;
  double lo = 0, hi = 0;
  std::string choices; // choice: "a|b|c"

  static Pattern real(double lo, double hi);
  static Pattern integer(int lo, int hi = 2147483647);
  static Pattern flag();                             // true or false
  static Pattern choice(const std::string& choices); // one of "a|b|c"
  static Pattern text();                             // anything
  bool matches(const std::string& value) const;
  std::string description() const;
};

// A line the grammar refuses: the message names the file and line, the entry or section, the
// value and what is allowed.
struct ParameterError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A line's `set NAME = VALUE` as the grammar reads it (blanks folded, a # comment dropped,
// `set` or `SET`): true with the name and the value, false for any other line.
bool set_statement(std::string line, std::string& name, std::string& value);

// Where a line of the text came from: its file and line, and whether messages may quote it (a
// line of the user's own scene; never one of a file the scene only names).
struct LineOrigin {
  std::string file;
  int line = 0;
  bool quoted = true;
};

class ParameterTable {
public:
  // Entries are declared inside a section (the scene has one level of them).
  void enter(const std::string& section);
  void leave();
  void declare(const std::string& name, const std::string& default_value, const Pattern& pattern,
               const std::string& documentation);

  // Reads .prm text; every value set must match its entry's pattern. Throws ParameterError,
  // naming the line by its origin (origins[k] for line k + 1; none: line k + 1 of `file`).
  void parse(const std::string& text, const std::string& file,
             const std::vector<LineOrigin>& origins = {});

  // The entry's value in the entered section: as set, or its default.
  const std::string& text(const std::string& name) const;
  double real(const std::string& name) const;
  int integer(const std::string& name) const;
  bool flag(const std::string& name) const;

  // Every section and entry in .prm form, each entry after its documentation and pattern.
  std::string documented() const;

private:
  struct Entry {
    std::string value, documentation;
    Pattern pattern;
  };
  using Section = std::map<std::string, Entry>;
  const Entry& entry(const std::string& name) const;
  void scan_line(std::string line, const std::string& where);
  void set_entry(const std::string& statement, const std::string& where);
  // Text of the line in hand as messages show it: "<text>" (printable, cut short), or a
  // note that it is not quoted.
  std::string shown(const std::string& text) const;
  bool quoted_ = true; // whether the line in hand may be quoted
  std::map<std::string, Section> sections_;
  std::vector<std::string> path_; // the sections entered, outermost first
};

} // namespace softimpact::coupling
