// The demo applications' reports (apps/report.hpp): the log-log SVG plot
// is well-formed and puts what it draws where it says, the CSV is RFC 4180
// and its numbers read back exactly, the progress line stays quiet when
// disabled.

#include "report.hpp"

#include "file_support.hpp"

#include <dec/error.hpp>

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <iostream>
#include <limits>
#include <locale>
#include <regex>
#include <set>
#include <sstream>

#include <unistd.h>

namespace {

using dec::cli::CsvTable;
using dec::cli::csv_number;
using dec::cli::loglog_svg;
using dec::cli::PlotOptions;
using dec::cli::PlotSeries;

const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// "" if every tag is closed in order and every '&' starts an entity;
// otherwise what is wrong. Enough XML for what loglog_svg writes: no
// comments, CDATA or '>' inside attribute values.
std::string xml_problem(const std::string& xml) {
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
std::vector<std::vector<std::pair<double, double>>> polylines(const std::string& svg) {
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

struct Box {
  double left, top, right, bottom;
};

// The plot frame: the one unfilled <rect>.
Box frame_of(const std::string& svg) {
  std::smatch m;
  const std::regex rect(
      R"re(<rect x="([-0-9.]+)" y="([-0-9.]+)" width="([-0-9.]+)" height="([-0-9.]+)" fill="none")re");
  EXPECT_TRUE(std::regex_search(svg, m, rect)) << svg;
  if (m.empty()) return {0, 0, 0, 0};
  const double x = std::stod(m[1]), y = std::stod(m[2]);
  return {x, y, x + std::stod(m[3]), y + std::stod(m[4])};
}

// Exponents of the decade labels of the x axis (text-anchor middle) or of
// the y axis (text-anchor end).
std::vector<int> decade_labels(const std::string& svg, bool x_axis) {
  const std::regex label(std::string("text-anchor=\"") + (x_axis ? "middle" : "end") +
                         "\">10<tspan[^>]*>(-?[0-9]+)</tspan></text>");
  std::vector<int> decades;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator(); ++it) {
    decades.push_back(std::stoi((*it)[1].str()));
  }
  return decades;
}

PlotOptions options() {
  PlotOptions o;
  o.title = "Work-precision";
  o.x_label = "time [s]";
  o.y_label = "L2 error";
  return o;
}

// Three solvers on a refinement sequence, the points deliberately not in
// x order.
std::vector<PlotSeries> solvers() {
  return {{"cg", {1e-3, 2e-2, 5e-3, 2e-1}, {1e-1, 1e-3, 1e-2, 1e-4}},
          {"ldlt", {2e-3, 1e-2, 1.5e-1}, {1.2e-1, 1.1e-2, 1.3e-3}},
          {"amg", {4e-3, 3e-2}, {9e-2, 2e-4}}};
}

// --- loglog_svg ------------------------------------------------------------

TEST(LoglogSvg, IsOneWellFormedSvgDocument) {
  const std::string svg = loglog_svg(solvers(), options());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(count(svg, "<svg "), 1u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
  EXPECT_EQ(count(svg, "<g "), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<text "), count(svg, "</text>"));
  EXPECT_NE(svg.find(">Work-precision</text>"), std::string::npos);
  EXPECT_NE(svg.find(">time [s]</text>"), std::string::npos);
  EXPECT_NE(svg.find(">L2 error</text>"), std::string::npos);
  EXPECT_EQ(svg.find("not shown"), std::string::npos);  // every point drawable
}

TEST(LoglogSvg, OnePolylinePerSeriesInXOrderInsideTheFrame) {
  const std::vector<PlotSeries> series = solvers();
  const std::string svg = loglog_svg(series, options());
  const auto lines = polylines(svg);
  ASSERT_EQ(lines.size(), series.size());
  const Box frame = frame_of(svg);
  EXPECT_LT(frame.left, frame.right);
  EXPECT_LT(frame.top, frame.bottom);
  for (std::size_t s = 0; s < series.size(); ++s) {
    ASSERT_EQ(lines[s].size(), series[s].x.size()) << series[s].label;
    for (std::size_t i = 0; i < lines[s].size(); ++i) {
      const auto [x, y] = lines[s][i];
      EXPECT_GE(x, frame.left);
      EXPECT_LE(x, frame.right);
      EXPECT_GE(y, frame.top);
      EXPECT_LE(y, frame.bottom);
      if (i > 0) EXPECT_GT(x, lines[s][i - 1].first) << "points sorted by x";
    }
  }
  // cg sorted by time has decreasing error: SVG y grows downwards.
  for (std::size_t i = 1; i < lines[0].size(); ++i) EXPECT_GT(lines[0][i].second, lines[0][i - 1].second);
}

TEST(LoglogSvg, LogScaleIsLinearInTheExponent) {
  // Equal ratios are equal distances: 1e-3, 1e-2, 1e-1 evenly spaced.
  const std::string svg = loglog_svg({{"s", {1e-3, 1e-2, 1e-1}, {1e-6, 1e-4, 1e-2}}}, options());
  const auto lines = polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0].size(), 3u);
  const auto& p = lines[0];
  EXPECT_NEAR(p[1].first - p[0].first, p[2].first - p[1].first, 0.02);
  EXPECT_NEAR(p[1].second - p[0].second, p[2].second - p[1].second, 0.02);
}

TEST(LoglogSvg, DecadeLabelsCoverTheDataRange) {
  const std::string svg = loglog_svg({{"s", {1e-3, 2e-1}, {3e-7, 5e-2}}}, options());
  // x in [1e-3, 2e-1]: the axis is [10^-3.5, 10^-0.5] (1e-3 is not put on
  // the frame); y in [3e-7, 5e-2]: [10^-7, 10^-1].
  EXPECT_EQ(decade_labels(svg, true), (std::vector<int>{-3, -2, -1}));
  EXPECT_EQ(decade_labels(svg, false), (std::vector<int>{-7, -6, -5, -4, -3, -2, -1}));
  EXPECT_NE(svg.find(">10<tspan"), std::string::npos);
}

TEST(LoglogSvg, NoPointOnTheFrame) {
  // Data exactly on decades: the axis pads rather than ending on them.
  const std::string svg = loglog_svg({{"s", {1e-3, 1e-1}, {1e-6, 1.0}}}, options());
  const Box frame = frame_of(svg);
  const auto lines = polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  for (const auto& [x, y] : lines[0]) {
    EXPECT_GT(x, frame.left + 5);
    EXPECT_LT(x, frame.right - 5);
    EXPECT_GT(y, frame.top + 5);
    EXPECT_LT(y, frame.bottom - 5);
  }
  EXPECT_EQ(decade_labels(svg, true), (std::vector<int>{-3, -2, -1}));
  EXPECT_EQ(decade_labels(svg, false), (std::vector<int>{-6, -5, -4, -3, -2, -1, 0}));
}

TEST(LoglogSvg, WideRangesThinTheLabels) {
  const std::string svg = loglog_svg({{"s", {1e-300, 1e300}, {1e-10, 1e10}}}, options());
  const std::vector<int> x = decade_labels(svg, true);
  ASSERT_GE(x.size(), 2u);
  EXPECT_LE(x.size(), 12u);  // readable, not 601 overlapping labels
  EXPECT_LE(x.front(), -250);
  EXPECT_GE(x.back(), 250);
  EXPECT_EQ(xml_problem(svg), "");
}

TEST(LoglogSvg, SinglePointGetsADecadeAroundIt) {
  const std::string svg = loglog_svg({{"only", {1e-2}, {10.0}}}, options());
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(decade_labels(svg, true), (std::vector<int>{-2}));
  EXPECT_EQ(decade_labels(svg, false), (std::vector<int>{1}));
  const auto lines = polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0].size(), 1u);
  const Box frame = frame_of(svg);
  // Half a decade each side: the point is in the middle, not on an edge.
  EXPECT_NEAR(lines[0][0].first, (frame.left + frame.right) / 2, 0.02);
  EXPECT_NEAR(lines[0][0].second, (frame.top + frame.bottom) / 2, 0.02);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(LoglogSvg, PointOffTheDecadesGetsTheDecadeBelowOrAbove) {
  // 10^-2.3: [10^-3, 10^-2], which has labelled decades.
  const std::string svg = loglog_svg({{"only", {std::pow(10.0, -2.3)}, {std::pow(10.0, 4.2)}}}, options());
  EXPECT_EQ(decade_labels(svg, true), (std::vector<int>{-3, -2}));
  EXPECT_EQ(decade_labels(svg, false), (std::vector<int>{4}));  // [10^3.5, 10^4.5]
}

TEST(LoglogSvg, SeriesDifferInColourAndMarker) {
  const std::string svg = loglog_svg(solvers(), options());
  const std::regex group("<g fill=\"(#[0-9A-Fa-f]{6})\" stroke=\"#[0-9A-Fa-f]{6}\">\n<polyline");
  std::set<std::string> colours;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), group); it != std::sregex_iterator(); ++it) {
    colours.insert((*it)[1].str());
  }
  EXPECT_EQ(colours.size(), 3u);
  EXPECT_GE(count(svg, "<circle "), 1u);  // series 0
  EXPECT_GE(count(svg, "<rect x="), 2u);  // series 1 (and the frame)
  EXPECT_GE(count(svg, "<polygon "), 1u);  // series 2
  // The legend names every series.
  for (const char* name : {">cg</text>", ">ldlt</text>", ">amg</text>"}) EXPECT_NE(svg.find(name), std::string::npos);
}

TEST(LoglogSvg, EscapesText) {
  PlotOptions o = options();
  o.title = "error \"L2\" <b>";
  o.x_label = "t & s";
  const std::string svg = loglog_svg({{"a<b & c", {1, 2}, {1, 2}}}, o);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("a&lt;b &amp; c"), std::string::npos);
  EXPECT_NE(svg.find("error &quot;L2&quot; &lt;b&gt;"), std::string::npos);
  EXPECT_NE(svg.find("t &amp; s"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
}

TEST(LoglogSvg, ControlCharactersDoNotBreakTheDocument) {
  const std::string svg = loglog_svg({{std::string("bell\x07"), {1, 2}, {1, 2}}}, options());
  EXPECT_EQ(svg.find('\x07'), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "");
}

TEST(LoglogSvg, SkipsPointsThatLogAxesCannotShow) {
  const std::string svg =
      loglog_svg({{"s", {1e-3, 1e-2, 1e-1, 1.0}, {1e-2, 0.0, nan, 1e-4}}, {"t", {-1, 1e-2}, {1, 1e-3}}}, options());
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("3 points not shown"), std::string::npos);
  const auto lines = polylines(svg);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].size(), 2u);
  EXPECT_EQ(lines[1].size(), 1u);
  EXPECT_NE(loglog_svg({{"s", {1, inf}, {1, 1}}}, options()).find("1 point not shown"), std::string::npos);
}

TEST(LoglogSvg, NoDrawablePointSaysSo) {
  for (const std::vector<PlotSeries>& series :
       {std::vector<PlotSeries>{}, std::vector<PlotSeries>{{"empty", {}, {}}},
        std::vector<PlotSeries>{{"zeros", {0, 1}, {1, 0}}, {"nans", {nan}, {nan}}}}) {
    const std::string svg = loglog_svg(series, options());
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_EQ(xml_problem(svg), "");
    EXPECT_NE(svg.find(">no data to plot</text>"), std::string::npos);
    EXPECT_TRUE(polylines(svg).empty());
  }
  EXPECT_NE(loglog_svg({{"zeros", {0, 1}, {1, 0}}}, options()).find("2 points not shown"), std::string::npos);
}

TEST(LoglogSvg, IsDeterministicAndLocaleIndependent) {
  const std::string first = loglog_svg(solvers(), options());
  EXPECT_EQ(loglog_svg(solvers(), options()), first);
  // A global locale with a decimal comma and digit grouping must not leak
  // into coordinates.
  struct CommaDecimal : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
  };
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  const std::string with_comma = loglog_svg(solvers(), options());
  std::locale::global(previous);
  EXPECT_EQ(with_comma, first);
}

TEST(LoglogSvg, RejectsMismatchedSeriesAndTinyImages) {
  EXPECT_THROW(loglog_svg({{"bad", {1, 2, 3}, {1, 2}}}, options()), dec::InputError);
  PlotOptions tiny = options();
  tiny.width = 50;
  EXPECT_THROW(loglog_svg(solvers(), tiny), dec::InputError);
}

TEST(LoglogSvg, UsesTheRequestedSize) {
  PlotOptions o = options();
  o.width = 1000;
  o.height = 600;
  const std::string svg = loglog_svg(solvers(), o);
  EXPECT_NE(svg.find("width=\"1000\" height=\"600\" viewBox=\"0 0 1000 600\""), std::string::npos);
  for (const auto& line : polylines(svg)) {
    for (const auto& [x, y] : line) {
      EXPECT_LE(x, 1000);
      EXPECT_LE(y, 600);
    }
  }
}

// --- write_text_file -------------------------------------------------------

TEST(WriteTextFile, WritesBytesAsTheyAre) {
  const std::string path = dec::test::temp_path("report.txt");
  dec::cli::write_text_file(path, "a\nb\r\n");
  EXPECT_EQ(dec::test::read_whole(path), "a\nb\r\n");
  dec::cli::write_text_file(path, "short");  // replaces
  EXPECT_EQ(dec::test::read_whole(path), "short");
}

TEST(WriteTextFile, UnwritablePathThrowsWithThePath) {
  const std::string path = dec::test::temp_path("no-such-dir/plot.svg");
  try {
    dec::cli::write_text_file(path, "x");
    FAIL() << "no exception";
  } catch (const dec::InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("cannot write " + path + ": ", 0), 0u) << message;
    EXPECT_GT(message.size(), ("cannot write " + path + ": ").size()) << "a reason";
  }
}

// --- CSV -------------------------------------------------------------------

TEST(CsvTable, HeaderThenRowsWithRfc4180Quoting) {
  CsvTable table({"solver", "h", "note"});
  table.add_row({"cg", "0.5", "plain"});
  table.add_row({"a,b", "say \"hi\"", "two\nlines"});
  table.add_row({"cr\r", "", " spaced "});
  EXPECT_EQ(table.rows(), 3u);
  EXPECT_EQ(table.columns(), (std::vector<std::string>{"solver", "h", "note"}));
  EXPECT_EQ(table.str(),
            "solver,h,note\n"
            "cg,0.5,plain\n"
            "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\"\n"
            "\"cr\r\",, spaced \n");
}

TEST(CsvTable, HeaderIsQuotedToo) {
  CsvTable table({"error, L2", "t"});
  EXPECT_EQ(table.rows(), 0u);
  EXPECT_EQ(table.str(), "\"error, L2\",t\n");
}

TEST(CsvTable, EmptyFieldOfAOneColumnTableIsNotABlankLine) {
  CsvTable table({"x"});
  table.add_row({""});
  table.add_row({"1"});
  EXPECT_EQ(table.str(), "x\n\"\"\n1\n");
}

TEST(CsvTable, WrongCellCountThrows) {
  CsvTable table({"a", "b"});
  table.add_row({"1", "2"});
  EXPECT_THROW(table.add_row({"1"}), dec::InputError);
  EXPECT_THROW(table.add_row({"1", "2", "3"}), dec::InputError);
  try {
    table.add_row({"1", "2", "3"});
  } catch (const dec::InputError& e) {
    EXPECT_STREQ(e.what(), "CSV row 2 has 3 cells but the table has 2 columns");
  }
  EXPECT_EQ(table.rows(), 1u);
  EXPECT_THROW(CsvTable{std::vector<std::string>{}}, dec::InputError);
}

TEST(CsvNumber, RoundTripsExactly) {
  for (const double v : {0.1, 1e-300, 123456789.123, -2.5, 1.0 / 3.0, 0.0, DBL_MAX, -DBL_MIN, 1e22}) {
    const std::string text = csv_number(v);
    EXPECT_EQ(std::stod(text), v) << text;
    EXPECT_EQ(text.find(','), std::string::npos) << text;
  }
  // Subnormals too, though std::stod rejects them (ERANGE): strtod reads them.
  EXPECT_EQ(std::strtod(csv_number(5e-324).c_str(), nullptr), 5e-324);
  EXPECT_EQ(csv_number(0.5), "0.5");
  EXPECT_EQ(csv_number(1e-300), "1e-300");
  EXPECT_EQ(csv_number(0.1), "0.10000000000000001");  // 17 digits, not the shortest
}

TEST(CsvNumber, NonFinite) {
  EXPECT_EQ(csv_number(nan), "nan");
  EXPECT_EQ(csv_number(-nan), "nan");
  EXPECT_EQ(csv_number(inf), "inf");
  EXPECT_EQ(csv_number(-inf), "-inf");
}

TEST(CsvNumber, IgnoresTheGlobalLocale) {
  struct CommaDecimal : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
  };
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  const std::string big = csv_number(123456789.123), integer = csv_number(1234567LL);
  std::locale::global(previous);
  EXPECT_EQ(big, "123456789.123");
  EXPECT_EQ(integer, "1234567");
}

TEST(CsvNumber, Integers) {
  EXPECT_EQ(csv_number(42LL), "42");
  EXPECT_EQ(csv_number(std::numeric_limits<long long>::min()), "-9223372036854775808");
  // Any integer type, not ambiguous with double.
  EXPECT_EQ(csv_number(3), "3");
  EXPECT_EQ(csv_number(static_cast<std::size_t>(7)), "7");
  EXPECT_EQ(csv_number(std::numeric_limits<std::uint64_t>::max()), "18446744073709551615");
  EXPECT_EQ(csv_number(static_cast<short>(-5)), "-5");
}

// --- Progress --------------------------------------------------------------

// std::cerr's output while it lives.
class CaptureCerr {
 public:
  CaptureCerr() : previous_(std::cerr.rdbuf(buffer_.rdbuf())) {}
  ~CaptureCerr() { std::cerr.rdbuf(previous_); }
  std::string text() const { return buffer_.str(); }

 private:
  std::ostringstream buffer_;
  std::streambuf* previous_;
};

TEST(Progress, DisabledWritesNothing) {
  CaptureCerr capture;
  {
    dec::cli::Progress progress("refine", 3, false);
    progress.step("level 1");
    progress.step("level 2");
    progress.done();
  }
  EXPECT_EQ(capture.text(), "");
}

TEST(Progress, OffATerminalOneLinePerStep) {
  if (isatty(2)) GTEST_SKIP() << "stderr is a terminal: the progress line is rewritten in place";
  CaptureCerr capture;
  {
    dec::cli::Progress progress("solve", 2, true);
    progress.step("cg");
    progress.step("ldlt");
    progress.done();
    dec::cli::Progress unknown("refine", 0, true);
    unknown.step("level 1");
  }
  EXPECT_EQ(capture.text(), "[1/2] solve: cg\n[2/2] solve: ldlt\n[1] refine: level 1\n");
}

}  // namespace
