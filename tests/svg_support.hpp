#pragma once
// Reading back the SVG documents of apps/report.cpp (loglog_svg, and the
// plots the CLI writes with it), for test_report.cpp and the CLI suites:
// a well-formedness check and the points of each <polyline>. Standard
// library only.

#include <locale>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dec::test {

// "" if every tag is closed in order and every '&' starts an entity;
// otherwise what is wrong. Enough XML for what loglog_svg writes: no
// comments, CDATA or '>' inside attribute values.
inline std::string xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  for (std::size_t at = 0; at < xml.size(); ++at) {
    if (xml[at] == '&') {
      const std::size_t semi = xml.find(';', at);
      const std::string entity = semi == std::string::npos ? "" : xml.substr(at, semi - at + 1);
      if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" && entity != "&quot;" && entity != "&apos;") {
        return "bare '&' at " + std::to_string(at);
      }
      continue;
    }
    if (xml[at] == '>') return "bare '>' at " + std::to_string(at);
    if (xml[at] != '<') continue;
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(at);
    const std::string tag = xml.substr(at + 1, end - at - 1);
    at = end;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?') continue;  // the XML declaration
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) {
        return "</" + name + "> closes " + (open.empty() ? "nothing" : open.back());
      }
      open.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;  // self-closing
    open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
  }
  return open.empty() ? "" : "<" + open.back() + "> not closed";
}

// The points of each <polyline>, in document order.
inline std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& svg) {
  std::vector<std::vector<std::pair<double, double>>> lines;
  const std::regex polyline("<polyline[^>]* points=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polyline); it != std::sregex_iterator(); ++it) {
    std::istringstream in((*it)[1].str());
    in.imbue(std::locale::classic());
    std::vector<std::pair<double, double>> points;
    double x, y;
    char comma;
    while (in >> x >> comma >> y) points.emplace_back(x, y);
    lines.push_back(points);
  }
  return lines;
}

}  // namespace dec::test
