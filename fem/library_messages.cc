#include "fem/library_messages.h"

namespace softimpact::fem {

namespace {

std::string after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  return at == std::string::npos ? std::string() : text.substr(at + label.size());
}

} // namespace

std::string one_line(const std::string& what) {
  std::string text = what;
  if (what.find("An error occurred in line") != std::string::npos) {
    std::string info = after(what, "Additional information:");
    if (info.empty())
      info = after(what, "The violated condition was:");
    text = info.empty() ? what : info;
    for (const char* end : {"Stacktrace:", "The name and call sequence"}) {
      const auto at = text.find(end);
      if (at != std::string::npos)
        text = text.substr(0, at);
    }
  }
  std::string line; // dashes of the banner's rules go, as do runs of white space
  for (char c : text) {
    if (c == '\n' || c == '\t' || c == '\r')
      c = ' ';
    if (c == '-' && !line.empty() && line.back() == '-')
      continue;
    if (!(c == ' ' && (line.empty() || line.back() == ' ')))
      line += c;
  }
  while (!line.empty() && (line.back() == ' ' || line.back() == '-'))
    line.pop_back();
  return line;
}

} // namespace softimpact::fem
