// The demo applications' reports (report.hpp): CSV tables, a log-log SVG
// plot and a progress line.

#include "report.hpp"

#include <dec/error.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <locale>
#include <sstream>
#include <utility>

#if defined(_WIN32)
#include <io.h>
#include <stdio.h>
#else
#include <sys/ioctl.h>
#include <unistd.h>
#endif

namespace dec::cli {
namespace {

// --- Text helpers ------------------------------------------------------

// Escapes text for element content and attribute values. Control
// characters other than tab, LF and CR are not allowed in XML 1.0 at all,
// even as character references, so they become '?' rather than making the
// document malformed.
std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: {
        const auto u = static_cast<unsigned char>(c);
        out += (u < 0x20 && c != '\t' && c != '\n' && c != '\r') ? '?' : c;
      }
    }
  }
  return out;
}

// Code points of UTF-8 text: a rough width for layout.
std::size_t utf8_length(const std::string& text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// The longest prefix of `text` with at most `limit` code points.
std::string utf8_prefix(const std::string& text, std::size_t limit) {
  std::size_t points = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80 && points++ == limit) return text.substr(0, i);
  }
  return text;
}

// A stream that formats numbers the same whatever the global locale is.
std::ostringstream classic_stream() {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  return out;
}

// An SVG coordinate or length: two decimals are far below a pixel.
std::string px(double v) {
  if (v == 0) v = 0;  // no "-0.00"
  std::ostringstream out = classic_stream();
  out.setf(std::ios::fixed);
  out.precision(2);
  out << v;
  return out.str();
}

// --- Plot layout -------------------------------------------------------

// Okabe & Ito's colour-blind-safe palette, darkest and most distinct
// first; yellow, hard to see on white, last.
constexpr std::array<const char*, 8> palette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                "#E69F00", "#56B4E9", "#000000", "#F0E442"};
// Shapes cycle with a period (7) coprime to the palette's (8), so the
// first 56 series all differ in colour or shape, and neighbours in both.
constexpr int marker_shapes = 7;

constexpr int min_width = 200, min_height = 150;
constexpr double title_size = 16, label_size = 13, tick_size = 12, legend_size = 12, note_size = 11;

// The plot rectangle inside the image, in SVG coordinates (y down).
struct Frame {
  double left, top, right, bottom;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// One log axis: the log10 range [lo, hi] shown.
struct LogAxis {
  double lo, hi;
};

// The data's log10 range with a margin of `pad` decades (so that no
// marker sits on the frame), out to half decades, widened to at least one
// decade so that a decade line always falls inside.
LogAxis log_axis(double log_min, double log_max) {
  constexpr double pad = 0.05;
  LogAxis axis{std::floor(2 * (log_min - pad)) / 2, std::ceil(2 * (log_max + pad)) / 2};
  while (axis.hi - axis.lo < 1) {
    axis.lo -= 0.5;
    if (axis.hi - axis.lo < 1) axis.hi += 0.5;
  }
  return axis;
}

// Decades k in [lo, hi] to label: every one, or every 2nd, 5th, 10th, 20th,
// ... when more than `max_labels` would not fit side by side.
std::vector<int> decade_labels(const LogAxis& axis, int max_labels) {
  const int first = static_cast<int>(std::ceil(axis.lo));
  const int last = static_cast<int>(std::floor(axis.hi));
  const int count = last - first + 1;
  int step = 1;
  for (int scale = 1; count > max_labels * step; scale *= 10) {
    for (const int m : {1, 2, 5}) {
      step = m * scale;
      if (count <= max_labels * step) break;
    }
  }
  std::vector<int> decades;
  for (int k = first; k <= last; ++k) {
    if (((k % step) + step) % step == 0) decades.push_back(k);
  }
  return decades;
}

// "10" with the exponent as a raised, smaller tspan: 10^-3. dy rather than
// baseline-shift, which some renderers ignore; the exponent ends the text,
// so the shift affects nothing after it.
std::string decade_text(int k) {
  return "10<tspan dy=\"-6\" font-size=\"" + px(tick_size * 0.75) + "\">" + std::to_string(k) + "</tspan>";
}

// A marker of shape `shape` centred on (x, y); fill and stroke come from
// the series' group.
std::string marker(int shape, double x, double y) {
  auto polygon = [&](std::initializer_list<std::pair<double, double>> offsets) {
    std::string points;
    for (const auto& [dx, dy] : offsets) {
      if (!points.empty()) points += ' ';
      points += px(x + dx) + "," + px(y + dy);
    }
    return "<polygon points=\"" + points + "\"/>";
  };
  switch (shape) {
    case 0: return "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"4\"/>";
    case 1:
      return "<rect x=\"" + px(x - 3.5) + "\" y=\"" + px(y - 3.5) + "\" width=\"7\" height=\"7\"/>";
    case 2: return polygon({{0, -4.6}, {4.5, 3.2}, {-4.5, 3.2}});
    case 3: return polygon({{0, -5}, {5, 0}, {0, 5}, {-5, 0}});
    case 4: return polygon({{0, 4.6}, {4.5, -3.2}, {-4.5, -3.2}});
    case 5:  // plus: strokes only
      return "<path fill=\"none\" stroke-width=\"2\" d=\"M" + px(x - 4.5) + " " + px(y) + "H" + px(x + 4.5) + "M" +
             px(x) + " " + px(y - 4.5) + "V" + px(y + 4.5) + "\"/>";
    default:  // cross
      return "<path fill=\"none\" stroke-width=\"2\" d=\"M" + px(x - 3.5) + " " + px(y - 3.5) + "L" + px(x + 3.5) +
             " " + px(y + 3.5) + "M" + px(x - 3.5) + " " + px(y + 3.5) + "L" + px(x + 3.5) + " " + px(y - 3.5) +
             "\"/>";
  }
}

bool drawable(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

std::string loglog_svg(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  if (options.width < min_width || options.height < min_height) {
    throw InputError("plot size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                     " is too small for axes and labels: it needs at least " + std::to_string(min_width) + "x" +
                     std::to_string(min_height) + " pixels");
  }

  // The drawable points of each series in increasing x, and the data range.
  std::vector<std::vector<std::pair<double, double>>> points(series.size());
  std::size_t skipped = 0, drawn = 0;
  double log_x_min = HUGE_VAL, log_x_max = -HUGE_VAL, log_y_min = HUGE_VAL, log_y_max = -HUGE_VAL;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& curve = series[s];
    if (curve.x.size() != curve.y.size()) {
      throw InputError("plot series '" + curve.label + "' has " + std::to_string(curve.x.size()) + " x values but " +
                       std::to_string(curve.y.size()) + " y values: each point needs both");
    }
    for (std::size_t i = 0; i < curve.x.size(); ++i) {
      if (!drawable(curve.x[i]) || !drawable(curve.y[i])) {
        ++skipped;
        continue;
      }
      const double lx = std::log10(curve.x[i]), ly = std::log10(curve.y[i]);
      log_x_min = std::min(log_x_min, lx);
      log_x_max = std::max(log_x_max, lx);
      log_y_min = std::min(log_y_min, ly);
      log_y_max = std::max(log_y_max, ly);
      points[s].emplace_back(curve.x[i], curve.y[i]);
      ++drawn;
    }
    std::sort(points[s].begin(), points[s].end());
  }

  // Layout: title above, tick labels and axis labels left and below, the
  // legend in a column on the right sized to its longest label (at most a
  // third of the image).
  const double width = options.width, height = options.height;
  const std::string no_data_mark = " (no data)";
  std::size_t longest_label = 0;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const std::size_t mark = points[s].empty() ? no_data_mark.size() : 0;
    longest_label = std::max(longest_label, utf8_length(series[s].label) + mark);
  }
  const double legend_width =
      series.empty() ? 0 : std::clamp(0.6 * legend_size * static_cast<double>(longest_label) + 44, 80.0, width / 3);
  const Frame frame{78, options.title.empty() ? 16.0 : 40.0, width - 16 - legend_width, height - 62};

  std::ostringstream svg = classic_stream();
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << options.width << "\" height=\""
      << options.height << "\" viewBox=\"0 0 " << options.width << " " << options.height
      << "\" font-family=\"sans-serif\">\n";
  if (!options.title.empty()) svg << "<title>" << xml_escape(options.title) << "</title>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty()) {
    // Centred on the image, and smaller when a bold sans-serif line of it
    // (about 0.6 em a character) would not fit.
    const double fit = (width - 16) / (0.6 * static_cast<double>(options.title.size()));
    svg << "<text x=\"" << px(width / 2.0) << "\" y=\"26\" text-anchor=\"middle\" font-size=\""
        << px(std::max(9.0, std::min(title_size, fit))) << "\" font-weight=\"bold\">" << xml_escape(options.title)
        << "</text>\n";
  }
  svg << "<text x=\"" << px(frame.left + frame.width() / 2) << "\" y=\"" << px(frame.bottom + 40)
      << "\" text-anchor=\"middle\" font-size=\"" << px(label_size) << "\">" << xml_escape(options.x_label)
      << "</text>\n";
  const double y_label_x = 18, y_label_y = frame.top + frame.height() / 2;
  svg << "<text x=\"" << px(y_label_x) << "\" y=\"" << px(y_label_y) << "\" transform=\"rotate(-90 " << px(y_label_x)
      << " " << px(y_label_y) << ")\" text-anchor=\"middle\" font-size=\"" << px(label_size) << "\">"
      << xml_escape(options.y_label) << "</text>\n";

  if (drawn == 0) {
    svg << "<rect x=\"" << px(frame.left) << "\" y=\"" << px(frame.top) << "\" width=\"" << px(frame.width())
        << "\" height=\"" << px(frame.height()) << "\" fill=\"none\" stroke=\"#333333\"/>\n"
        << "<text x=\"" << px(frame.left + frame.width() / 2) << "\" y=\"" << px(frame.top + frame.height() / 2)
        << "\" text-anchor=\"middle\" font-size=\"" << px(label_size) << "\" fill=\"#555555\">no data to plot</text>\n";
  } else {
    const LogAxis x_axis = log_axis(log_x_min, log_x_max), y_axis = log_axis(log_y_min, log_y_max);
    // Clamped against rounding: the points are inside by construction.
    auto to_x = [&](double x) {
      return std::clamp(frame.left + (std::log10(x) - x_axis.lo) / (x_axis.hi - x_axis.lo) * frame.width(),
                        frame.left, frame.right);
    };
    auto to_y = [&](double y) {
      return std::clamp(frame.bottom - (std::log10(y) - y_axis.lo) / (y_axis.hi - y_axis.lo) * frame.height(),
                        frame.top, frame.bottom);
    };

    // Grid lines and labels at the decades; unlabelled tick marks at 2..9
    // times a decade where a decade is wide enough to tell them apart.
    const std::vector<int> x_decades = decade_labels(x_axis, std::max(2, static_cast<int>(frame.width() / 56)));
    const std::vector<int> y_decades = decade_labels(y_axis, std::max(2, static_cast<int>(frame.height() / 28)));
    svg << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
    for (const int k : x_decades) {
      const double x = to_x(std::pow(10.0, k));
      svg << "<line x1=\"" << px(x) << "\" y1=\"" << px(frame.top) << "\" x2=\"" << px(x) << "\" y2=\""
          << px(frame.bottom) << "\"/>\n";
    }
    for (const int k : y_decades) {
      const double y = to_y(std::pow(10.0, k));
      svg << "<line x1=\"" << px(frame.left) << "\" y1=\"" << px(y) << "\" x2=\"" << px(frame.right) << "\" y2=\""
          << px(y) << "\"/>\n";
    }
    svg << "</g>\n<g stroke=\"#333333\" stroke-width=\"1\">\n";
    for (const int k : x_decades) {
      const double x = to_x(std::pow(10.0, k));
      svg << "<line x1=\"" << px(x) << "\" y1=\"" << px(frame.bottom) << "\" x2=\"" << px(x) << "\" y2=\""
          << px(frame.bottom - 6) << "\"/>\n";
    }
    for (const int k : y_decades) {
      const double y = to_y(std::pow(10.0, k));
      svg << "<line x1=\"" << px(frame.left) << "\" y1=\"" << px(y) << "\" x2=\"" << px(frame.left + 6) << "\" y2=\""
          << px(y) << "\"/>\n";
    }
    auto minor_ticks = [&](const LogAxis& axis, double pixels, bool horizontal) {
      if (pixels / (axis.hi - axis.lo) < 36) return;
      for (int k = static_cast<int>(std::floor(axis.lo)); k <= static_cast<int>(std::ceil(axis.hi)); ++k) {
        for (int m = 2; m <= 9; ++m) {
          const double l = k + std::log10(static_cast<double>(m));
          if (l < axis.lo || l > axis.hi) continue;
          const double v = std::pow(10.0, l);
          if (horizontal) {
            svg << "<line x1=\"" << px(to_x(v)) << "\" y1=\"" << px(frame.bottom) << "\" x2=\"" << px(to_x(v))
                << "\" y2=\"" << px(frame.bottom - 3) << "\"/>\n";
          } else {
            svg << "<line x1=\"" << px(frame.left) << "\" y1=\"" << px(to_y(v)) << "\" x2=\"" << px(frame.left + 3)
                << "\" y2=\"" << px(to_y(v)) << "\"/>\n";
          }
        }
      }
    };
    minor_ticks(x_axis, frame.width(), true);
    minor_ticks(y_axis, frame.height(), false);
    svg << "</g>\n<rect x=\"" << px(frame.left) << "\" y=\"" << px(frame.top) << "\" width=\"" << px(frame.width())
        << "\" height=\"" << px(frame.height()) << "\" fill=\"none\" stroke=\"#333333\"/>\n";
    svg << "<g font-size=\"" << px(tick_size) << "\" fill=\"#222222\">\n";
    for (const int k : x_decades) {
      svg << "<text x=\"" << px(to_x(std::pow(10.0, k))) << "\" y=\"" << px(frame.bottom + 18)
          << "\" text-anchor=\"middle\">" << decade_text(k) << "</text>\n";
    }
    for (const int k : y_decades) {
      svg << "<text x=\"" << px(frame.left - 6) << "\" y=\"" << px(to_y(std::pow(10.0, k)) + 4)
          << "\" text-anchor=\"end\">" << decade_text(k) << "</text>\n";
    }
    svg << "</g>\n";

    // The curves: a polyline and markers per series that has a point.
    for (std::size_t s = 0; s < series.size(); ++s) {
      if (points[s].empty()) continue;
      const char* colour = palette[s % palette.size()];
      svg << "<g fill=\"" << colour << "\" stroke=\"" << colour << "\">\n<polyline fill=\"none\" stroke-width=\"1.8\" "
          << "stroke-linejoin=\"round\" points=\"";
      for (std::size_t i = 0; i < points[s].size(); ++i) {
        svg << (i ? " " : "") << px(to_x(points[s][i].first)) << "," << px(to_y(points[s][i].second));
      }
      svg << "\"/>\n";
      for (const auto& [x, y] : points[s]) {
        svg << marker(static_cast<int>(s % marker_shapes), to_x(x), to_y(y)) << "\n";
      }
      svg << "</g>\n";
    }
  }

  // The legend: every series, also one with nothing drawable, so that a
  // solver that produced no usable point is visibly missing rather than
  // silently absent.
  if (!series.empty()) {
    const double x = frame.right + 16;
    svg << "<g font-size=\"" << px(legend_size) << "\">\n";
    for (std::size_t s = 0; s < series.size(); ++s) {
      const double y = frame.top + 12 + 18 * static_cast<double>(s);
      const char* colour = palette[s % palette.size()];
      svg << "<g fill=\"" << colour << "\" stroke=\"" << colour << "\">\n<line x1=\"" << px(x) << "\" y1=\"" << px(y)
          << "\" x2=\"" << px(x + 28) << "\" y2=\"" << px(y) << "\" stroke-width=\"1.8\"/>\n"
          << marker(static_cast<int>(s % marker_shapes), x + 14, y) << "\n</g>\n"
          << "<text x=\"" << px(x + 36) << "\" y=\"" << px(y + 4) << "\" fill=\"#222222\">"
          << xml_escape(series[s].label) << (points[s].empty() ? no_data_mark : "") << "</text>\n";
    }
    svg << "</g>\n";
  }
  if (skipped > 0) {
    svg << "<text x=\"8\" y=\"" << px(height - 6) << "\" font-size=\"" << px(note_size) << "\" fill=\"#555555\">"
        << skipped << (skipped == 1 ? " point" : " points") << " not shown: zero, negative or non-finite</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw FileError("cannot write " + path + ": " + (errno ? std::strerror(errno) : "cannot open the file"));
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();  // flushes: a full disk shows up here, not in the destructor
  if (!out) {
    throw FileError("cannot write " + path + ": " + (errno ? std::strerror(errno) : "the write failed"));
  }
}

// --- CSV ---------------------------------------------------------------

namespace {

void append_csv_field(std::string& line, const std::string& field, bool only_field) {
  const bool quote = field.find_first_of(",\"\r\n") != std::string::npos || (only_field && field.empty());
  if (!quote) {
    line += field;
    return;
  }
  line += '"';
  for (const char c : field) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

void append_csv_line(std::string& text, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) text += ',';
    append_csv_field(text, fields[i], fields.size() == 1);
  }
  text += '\n';
}

}  // namespace

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw InputError("a CSV table needs at least one column");
}

void CsvTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) {
    throw InputError("CSV row " + std::to_string(rows_.size() + 1) + " has " + std::to_string(cells.size()) +
                     " cells but the table has " + std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(cells));
}

std::string CsvTable::str() const {
  std::string text;
  append_csv_line(text, columns_);
  for (const std::vector<std::string>& row : rows_) append_csv_line(text, row);
  return text;
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out = classic_stream();
  out.precision(17);
  out << v;
  return out.str();
}

std::string csv_number(long long v) { return std::to_string(v); }
std::string csv_number(unsigned long long v) { return std::to_string(v); }

// --- Progress ----------------------------------------------------------

namespace {

bool stderr_is_terminal() {
#if defined(_WIN32)
  return _isatty(_fileno(stderr)) != 0;
#else
  return isatty(STDERR_FILENO) != 0;
#endif
}

// Columns of the terminal on stderr, 80 when unknown. A line that wraps
// cannot be rewritten with '\r', so the progress line is cut to fit.
std::size_t terminal_columns() {
#if defined(TIOCGWINSZ)
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
#endif
  return 80;
}

}  // namespace

Progress::Progress(std::string task, int total, bool enabled)
    : task_(std::move(task)), total_(total), enabled_(enabled), terminal_(enabled && stderr_is_terminal()) {}

Progress::~Progress() { done(); }

void Progress::step(const std::string& what) {
  ++count_;
  if (!enabled_) return;
  std::string line = "[" + std::to_string(count_) + (total_ > 0 ? "/" + std::to_string(total_) : "") + "] " + task_ +
                     ": " + what;
  if (!terminal_) {
    std::cerr << line << '\n';
    return;
  }
  // Rewrite in place, padded with spaces over what is left of a longer
  // previous step (spaces rather than an escape sequence: any terminal).
  line = utf8_prefix(line, terminal_columns() - 1);
  const std::size_t width = utf8_length(line);
  std::cerr << '\r' << line << std::string(shown_width_ > width ? shown_width_ - width : 0, ' ') << std::flush;
  shown_width_ = width;
}

void Progress::done() {
  if (shown_width_ == 0) return;
  std::cerr << '\r' << std::string(shown_width_, ' ') << '\r' << std::flush;
  shown_width_ = 0;
}

}  // namespace dec::cli
