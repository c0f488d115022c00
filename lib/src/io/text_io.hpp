#pragma once
/// @file io/text_io.hpp (internal)
/// What every reader and writer of the library shares: loading a file into
/// memory, a pointer tokenizer that tracks lines, locale-independent
/// number parsing and its messages, quoting of untrusted tokens for
/// messages, writing a file whole (AtomicFile), and a buffered writer.
/// Readers parse the whole file with pointers: a regular file mapped
/// (mapped_file.hpp), anything else loaded within bounds (read_file.cpp).
/// Files of millions of elements must read in about a second.

#include <dec/error.hpp>
#include <dec/io/atomic_file.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>

namespace dec::io::detail {

inline char ascii_lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

inline bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  }
  return true;
}

/// A token as it may appear in a message: binary garbage must not flood or
/// corrupt a one-line message, so at most 40 characters, non-printable
/// bytes shown as '?'.
inline std::string quote(std::string_view token) {
  constexpr std::size_t max_chars = 40;
  std::string text = "'";
  for (std::size_t i = 0; i < std::min(token.size(), max_chars); ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    text += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > max_chars) text += "...";
  return text + "'";
}

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Whitespace-separated tokens of a text; `comment` (if not '\0') starts a
/// comment to the end of the line. Tracks the line of the last token for
/// messages. next() crosses lines; next_in_line() does not, for
/// line-oriented formats (OBJ's "f 1 2 3", OFF's face records).
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text, char comment = '#')
      : p_(text.data()), end_(text.data() + text.size()), comment_(comment) {}

  /// The next token, or an empty view at the end of the text.
  std::string_view next() {
    while (p_ != end_) {
      if (*p_ == '\n') {
        ++line_;
        ++p_;
      } else if (is_space(*p_)) {
        ++p_;
      } else if (*p_ == comment_ && comment_ != '\0') {
        while (p_ != end_ && *p_ != '\n') ++p_;
      } else {
        break;
      }
    }
    return take();
  }

  /// The next token on the current line, or an empty view at its end (the
  /// newline is left for next()/skip_line()).
  std::string_view next_in_line() {
    while (p_ != end_ && *p_ != '\n' && is_space(*p_)) ++p_;
    if (p_ != end_ && *p_ == comment_ && comment_ != '\0') {
      while (p_ != end_ && *p_ != '\n') ++p_;
    }
    if (p_ == end_ || *p_ == '\n') return {};
    return take();
  }

  /// Skips to the start of the next line.
  void skip_line() {
    while (p_ != end_ && *p_ != '\n') ++p_;
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
  }

  /// The rest of the current line (without the newline), consumed.
  std::string_view rest_of_line() {
    const char* start = p_;
    while (p_ != end_ && *p_ != '\n') ++p_;
    std::string_view rest(start, static_cast<std::size_t>(p_ - start));
    if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
    return rest;
  }

  /// Line of the last token returned: where a message should point, also
  /// at the end of the file (the line where the file stops).
  int line() const { return token_line_; }
  /// Line the tokenizer is on now.
  int current_line() const { return line_; }

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  /// Where the tokenizer is: for formats that switch to binary data after
  /// a text header (PLY).
  const char* position() const { return p_; }

 private:
  std::string_view take() {
    if (p_ == end_) return {};
    token_line_ = line_;
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_) && !(*p_ == comment_ && comment_ != '\0')) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

  const char* p_;
  const char* end_;
  char comment_;
  int line_ = 1;
  int token_line_ = 1;
};

/// from_chars rejects a leading '+', which C's strtod/strtol (and thus
/// other writers' readers) accept.
inline const char* skip_plus(std::string_view token) {
  const char* first = token.data();
  if (token.size() > 1 && first[0] == '+' && first[1] != '-') ++first;
  return first;
}

enum class Parsed { Ok, NotANumber, OutOfRange };

inline Parsed parse_integer(std::string_view token, long long& value) {
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(skip_plus(token), last, value);
  if (ptr != last || ec == std::errc::invalid_argument) return Parsed::NotANumber;
  return ec == std::errc::result_out_of_range ? Parsed::OutOfRange : Parsed::Ok;
}

/// Locale-independent and correctly rounded, so that %.17g output reads
/// back bit-identical. OutOfRange: overflow, NaN or Inf.
inline Parsed parse_double(std::string_view token, double& value) {
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(skip_plus(token), last, value);
  if (ptr != last || ec == std::errc::invalid_argument) return Parsed::NotANumber;
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) return Parsed::OutOfRange;
  return Parsed::Ok;
}

/// What is wrong with a token that should be an integer, as the readers
/// say it: "<what> '<token>' is not an integer" or "... is too large";
/// empty when `parsed` is Ok.
inline std::string integer_problem(std::string_view what, std::string_view token, Parsed parsed) {
  if (parsed == Parsed::Ok) return {};
  return std::string(what) + " " + quote(token) +
         (parsed == Parsed::NotANumber ? " is not an integer" : " is too large");
}

/// The same for a real number: "<what> '<token>' is not a number" or
/// "... is not a finite number" (overflow, NaN, Inf).
inline std::string real_problem(std::string_view what, std::string_view token, Parsed parsed) {
  if (parsed == Parsed::Ok) return {};
  return std::string(what) + " " + quote(token) +
         (parsed == Parsed::NotANumber ? " is not a number" : " is not a finite number");
}

/// What the first bytes of a stream (a file whose size is not known in
/// advance) tell of it, judged by its format (read_file.cpp).
struct Extent {
  static constexpr std::size_t unknown = static_cast<std::size_t>(-1);
  /// The content's length, when the start declares it: the read stops
  /// there, and a stream that goes on is refused.
  std::size_t bytes = unknown;
  /// With `bytes`: what declares it, for the message.
  std::string declared;
  /// Not empty: the start shows this is not the format; why.
  std::string refusal;
};
/// Judges the first 64 KiB of a stream (less when it ends sooner).
using ExtentOf = Extent (*)(std::string_view start);

/// Text formats: a NUL byte is refused ("not a text file").
Extent text_extent(std::string_view start);

/// The whole file, within the bounds of <dec/io/read_file.hpp>: a regular
/// file up to its size, a stream (pipe, FIFO, device) up to what its
/// start declares or stream_byte_limit. One read into a string of the
/// file's size (growing a string chunk by chunk is three times slower on
/// 50 MB). @throws FileError naming it when it cannot be opened or read,
/// grows meanwhile, is refused by `extent`, or is too long.
std::string read_file(const std::string& path, ExtentOf extent = text_extent);

/// The same for a stream of the caller's; `name` is used in the messages.
std::string read_stream(std::istream& in, const std::string& name, ExtentOf extent = text_extent);

/// Writes `path` through an AtomicFile (<dec/io/atomic_file.hpp>):
/// `write(std::ostream&)` fills the temporary, which replaces `path` only
/// when complete. @throws FileError naming the file and the reason.
template <class Write>
void write_file(const std::string& path, Write&& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

/// The same for a stream of the caller's; `name` is used in the message.
template <class Write>
void write_stream(std::ostream& out, const std::string& name, Write&& write) {
  write(out);
  if (!out) throw FileError(name + ": write failed");
}

/// Formats into a buffer flushed in large chunks: per-number stream
/// insertion is several times slower on million-element meshes.
class BufferedWriter {
 public:
  explicit BufferedWriter(std::ostream& out) : out_(out) {}
  ~BufferedWriter() { flush(); }
  BufferedWriter(const BufferedWriter&) = delete;
  BufferedWriter& operator=(const BufferedWriter&) = delete;

  void text(std::string_view s) {
    buffer_ += s;
    if (buffer_.size() >= chunk) flush();
  }
  void bytes(const void* data, std::size_t size) { text({static_cast<const char*>(data), size}); }
  void number(long long value) { append(std::to_chars(scratch_, scratch_ + sizeof scratch_, value)); }
  /// Same digits as %.17g (enough for a bit-exact round trip), but not
  /// subject to the C locale's decimal point.
  void number(double value) {
    append(std::to_chars(scratch_, scratch_ + sizeof scratch_, value, std::chars_format::general, 17));
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  void append(std::to_chars_result result) { text({scratch_, static_cast<std::size_t>(result.ptr - scratch_)}); }

  static constexpr std::size_t chunk = 1 << 20;
  std::ostream& out_;
  std::string buffer_;
  char scratch_[64];
};

inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Little-endian bytes of a value, whatever the host.
template <class T>
void put_little_endian(BufferedWriter& w, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!host_is_little_endian()) std::reverse(bytes, bytes + sizeof(T));
  w.bytes(bytes, sizeof(T));
}

}  // namespace dec::io::detail
