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
  // The banner's rules (runs of three dashes or more) go, as do runs of white space; an
  // option's "--" stays.
  std::string plain;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t dashes = 0;
    while (i + dashes < text.size() && text[i + dashes] == '-')
      ++dashes;
    if (dashes >= 3) {
      plain += ' ';
      i += dashes;
    } else if (dashes > 0) {
      plain.append(dashes, '-');
      i += dashes;
    } else {
      plain += text[i++];
    }
  }
  std::string line;
  for (char c : plain) {
    if (c == '\n' || c == '\t' || c == '\r')
      c = ' ';
    if (!(c == ' ' && (line.empty() || line.back() == ' ')))
      line += c;
  }
  while (!line.empty() && line.back() == ' ')
    line.pop_back();
  return line;
}

} // namespace softimpact::fem
