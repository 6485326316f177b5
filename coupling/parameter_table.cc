#include "coupling/parameter_table.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <sstream>

namespace softimpact::coupling {

namespace {

constexpr double max_double = std::numeric_limits<double>::max();

// Numbers as deal.II reads them: the whole text by stream extraction (no hex, no nan, no
// out-of-range value), so that a value gives the same bits as it did under ParameterHandler.
template <class T> bool parse_number(const std::string& s, T& out) {
  std::istringstream in(s);
  in >> out;
  return !in.fail() && in.eof();
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' ');
  if (a == std::string::npos)
    return "";
  return s.substr(a, s.find_last_not_of(' ') - a + 1);
}

bool starts_with(const std::string& s, const std::string& lower) {
  std::string upper = lower;
  std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
  return s.compare(0, lower.size(), lower) == 0 || s.compare(0, upper.size(), upper) == 0;
}

template <class Map> std::string keys_of(const Map& m) {
  std::string out;
  for (const auto& kv : m)
    out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

// deal.II prints entries sorted by their names with every character but letters and digits
// spelled _XX (hex): the same order here.
std::string mangled(const std::string& name) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : name)
    if (std::isalnum(c))
      out += static_cast<char>(c);
    else
      out += {'_', hex[c >> 4], hex[c & 15]};
  return out;
}

template <class Map> std::vector<const typename Map::value_type*> in_printed_order(const Map& m) {
  std::vector<const typename Map::value_type*> out;
  for (const auto& kv : m)
    out.push_back(&kv);
  std::sort(out.begin(), out.end(),
            [](auto* a, auto* b) { return mangled(a->first) < mangled(b->first); });
  return out;
}

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

} // namespace

Pattern Pattern::real(double lo, double hi) {
  return {Kind::real, lo, hi, ""};
}
Pattern Pattern::integer(int lo, int hi) {
  return {Kind::integer, static_cast<double>(lo), static_cast<double>(hi), ""};
}
Pattern Pattern::flag() {
  return {Kind::flag, 0, 0, "true|false"};
}
Pattern Pattern::choice(const std::string& choices) {
  return {Kind::choice, 0, 0, choices};
}
Pattern Pattern::text() {
  return {};
}

bool Pattern::matches(const std::string& value) const {
  switch (kind) {
  case Kind::real: {
    double d = 0;
    return parse_number(value, d) && lo <= d && d <= hi;
  }
  case Kind::integer: {
    int i = 0;
    return parse_number(value, i) && lo <= i && i <= hi;
  }
  case Kind::flag:
  case Kind::choice: {
    std::istringstream in(choices);
    for (std::string option; std::getline(in, option, '|');)
      if (value == option)
        return true;
    return false;
  }
  case Kind::text:
    return true;
  }
  return false;
}

std::string Pattern::description() const {
  switch (kind) {
  case Kind::real:
    return "[Double " + number(lo) + "..." + (hi == max_double ? "MAX_DOUBLE" : number(hi)) +
           " (inclusive)]";
  case Kind::integer:
    return "[Integer range " + std::to_string(static_cast<long>(lo)) + "..." +
           std::to_string(static_cast<long>(hi)) + " (inclusive)]";
  case Kind::flag:
    return "[Bool]";
  case Kind::choice:
    return "[Selection " + choices + " ]";
  case Kind::text:
    return "[Anything]";
  }
  return "";
}

void ParameterTable::enter(const std::string& section) {
  path_.push_back(section);
}

void ParameterTable::leave() {
  path_.pop_back();
}

void ParameterTable::declare(const std::string& name, const std::string& default_value,
                             const Pattern& pattern, const std::string& documentation) {
  if (path_.size() != 1)
    throw std::logic_error("scene entry '" + name + "' declared outside one section");
  if (!pattern.matches(default_value))
    throw std::logic_error("default of '" + name + "' does not match its pattern");
  sections_[path_[0]][name] = {default_value, documentation, pattern};
}

const ParameterTable::Entry& ParameterTable::entry(const std::string& name) const {
  const auto s = path_.size() == 1 ? sections_.find(path_[0]) : sections_.end();
  if (s == sections_.end() || !s->second.count(name))
    throw std::logic_error("scene entry '" + name + "' read but never declared");
  return s->second.at(name);
}

const std::string& ParameterTable::text(const std::string& name) const {
  return entry(name).value;
}

double ParameterTable::real(const std::string& name) const {
  double d = 0;
  parse_number(entry(name).value, d);
  return d;
}

int ParameterTable::integer(const std::string& name) const {
  int i = 0;
  parse_number(entry(name).value, i);
  return i;
}

bool ParameterTable::flag(const std::string& name) const {
  return entry(name).value == "true";
}

void ParameterTable::parse(const std::string& text, const std::string& file,
                           const std::vector<LineOrigin>& origins) {
  path_.clear();
  auto scan = [&](const std::string& joined, int first) {
    const bool known = first >= 1 && static_cast<std::size_t>(first) <= origins.size();
    const LineOrigin o = known ? origins[first - 1] : LineOrigin{file, first, true};
    quoted_ = o.quoted;
    scan_line(joined, "Line <" + std::to_string(o.line) + "> of file <" + o.file + ">: ");
  };
  std::istringstream in(text);
  std::string joined;
  int number = 0, first = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::replace_if(
        line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); }, ' ');
    line = trimmed(line);
    if (joined.empty())
      first = number;
    // A trailing backslash joins the next line, as deal.II reads it.
    const bool continued = !line.empty() && line.back() == '\\';
    joined += continued ? line.substr(0, line.size() - 1) : line;
    if (!continued) {
      scan(joined, first);
      joined.clear();
    }
  }
  if (!joined.empty())
    scan(joined, first);
  if (!path_.empty())
    throw ParameterError("file <" + file + ">: subsection " + path_.back() +
                         " is never closed (allowed: every 'subsection' closed by an 'end')");
}

std::string ParameterTable::shown(const std::string& text) const {
  if (!quoted_)
    return "(a line of an included file, not quoted)";
  constexpr std::size_t longest = 200;
  std::string t = text.substr(0, longest);
  for (char& c : t)
    if (!std::isprint(static_cast<unsigned char>(c)))
      c = '?';
  return "<" + t + (text.size() > longest ? "...>" : ">");
}

bool set_statement(std::string line, std::string& name, std::string& value) {
  std::replace_if(
      line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); }, ' ');
  line = trimmed(line.substr(0, line.find('#')));
  const std::size_t eq = line.find('=');
  if (!starts_with(line, "set ") || eq == std::string::npos)
    return false;
  name = trimmed(line.substr(4, eq - 4));
  value = trimmed(line.substr(eq + 1));
  return true;
}

void ParameterTable::scan_line(std::string line, const std::string& where) {
  const std::string original = line;
  line = trimmed(line.substr(0, line.find('#')));
  if (line.empty())
    return;
  if (starts_with(line, "subsection ")) {
    const std::string name = trimmed(line.substr(11));
    if (!path_.empty())
      throw ParameterError(where + "subsection " + shown(name) + " inside " + path_.back() +
                           " (allowed: one level of subsections)");
    if (!sections_.count(name))
      throw ParameterError(where + "there is no subsection " + shown(name) +
                           " (allowed: " + keys_of(sections_) + ")");
    path_.push_back(name);
  } else if (starts_with(line, "end")) {
    if (!trimmed(line.substr(3)).empty())
      throw ParameterError(where + shown(original) +
                           " has text after 'end' (allowed: 'end' alone on its line)");
    if (path_.empty())
      throw ParameterError(where + "'end' with no subsection to leave here");
    path_.pop_back();
  } else if (starts_with(line, "set ")) {
    set_entry(line.substr(4), where);
  } else {
    throw ParameterError(where + "the line " + shown(original) +
                         " could not be parsed (allowed: 'subsection NAME', "
                         "'set NAME = VALUE', 'end', 'include FILE' or a # comment)");
  }
}

void ParameterTable::set_entry(const std::string& statement, const std::string& where) {
  const std::size_t eq = statement.find('=');
  if (eq == std::string::npos)
    throw ParameterError(where + shown("set " + statement) +
                         " has no '=' (allowed: 'set NAME = VALUE')");
  const std::string name = trimmed(statement.substr(0, eq));
  const std::string value = trimmed(statement.substr(eq + 1));
  if (path_.empty())
    throw ParameterError(where + "entry " + shown(name) + " outside a subsection (allowed: " +
                         keys_of(sections_) + ", each entered with 'subsection NAME')");
  Section& section = sections_.at(path_.back());
  const auto e = section.find(name);
  if (e == section.end())
    throw ParameterError(where + "no entry with name " + shown(name) + " was declared in " +
                         path_.back() + " (allowed: " + keys_of(section) + ")");
  if (!e->second.pattern.matches(value))
    throw ParameterError(where + path_.back() + "/" + name + " = " + shown(value) +
                         " is not allowed (allowed: " + e->second.pattern.description() + ")");
  e->second.value = value;
}

std::string ParameterTable::documented() const {
  std::ostringstream o;
  for (const auto* section : in_printed_order(sections_)) {
    o << "subsection " << section->first << "\n";
    for (const auto* e : in_printed_order(section->second))
      o << "  # " << e->second.documentation << "\n"
        << "  # allowed: " << e->second.pattern.description() << "\n"
        << "  set " << e->first << " = " << e->second.value << "\n\n";
    o << "end\n\n";
  }
  return o.str();
}

} // namespace softimpact::coupling
