#pragma once
/// @file io/mapped_file.hpp (internal)
/// A file's bytes for a reader without copying them: a regular file is
/// mapped read-only (mmap, MAP_PRIVATE, PROT_READ, MADV_SEQUENTIAL), and
/// whatever cannot be mapped (a pipe, a FIFO, a device, /proc's files of
/// size 0, a failed mmap) is read into memory within bounds as before
/// (read_file.cpp). The readers parse the std::string_view either way.
///
/// Why: reading a file into a string of its size kept the whole text and
/// the mesh's arrays in memory at once (a Medit read peaked at 2.6 times
/// the mesh's arrays, a binary STL read at 4.3 times: docs/performance.md),
/// and a third of a binary STL read was the copy. A mapping's pages count
/// as memory as they are touched, so a reader also gives back the pages
/// it has parsed (release_read(): MADV_DONTNEED, only the process's pages;
/// the page cache keeps the file): reading a file to its end then keeps
/// about 1 MiB of it resident, not all of it.
///
/// A mapped file that another process truncates while it is read ends the
/// process with SIGBUS (as with any mapping); one that grows is refused
/// after the read, with the message read_file gives (check_unchanged()).

#include "text_io.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace dec::io::detail {

class FileBytes {
 public:
  /// `path` mapped when it is a regular file of size > 0 and mmap works;
  /// read by read_file(path, extent) otherwise (the same messages).
  FileBytes(const std::string& path, ExtentOf extent);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::string_view view() const { return map_ != nullptr ? std::string_view(map_, size_) : std::string_view(text_); }
  bool mapped() const { return map_ != nullptr; }

  /// Gives back the mapped pages wholly before `p` (a pointer into view()),
  /// once at least release_step bytes have been parsed since the last
  /// time; they are read again from the page cache if touched. Nothing for
  /// bytes in memory.
  void release_before(const char* p);

  /// @throws FileError "PATH: it grew while being read ..." when the mapped
  /// file is no longer the size it had when mapped.
  void check_unchanged() const;

  static constexpr std::size_t release_step = std::size_t{1} << 20;

 private:
  std::string path_;
  std::string text_;
  const char* map_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;  // bytes from the start already given back
  int fd_ = -1;
};

/// While a ReadingFile lives, release_read() on this thread reaches its
/// FileBytes: the readers call release_read() without knowing whether
/// their text is a mapping (their std::string_view overloads are public).
class ReadingFile {
 public:
  explicit ReadingFile(FileBytes& bytes);
  ~ReadingFile();
  ReadingFile(const ReadingFile&) = delete;
  ReadingFile& operator=(const ReadingFile&) = delete;

 private:
  FileBytes* previous_;
};

/// The reader will not read the bytes before `p` again (reading them is
/// still correct, only slower): the file being read, if mapped and if
/// `p` points into it, gives back their pages. Cheap enough to call once
/// per few thousand records.
void release_read(const char* p);

/// The size of a memory page.
std::size_t page_bytes();

/// Gives back the memory of whole pages [p, p + bytes) of this process's
/// own (madvise MADV_DONTNEED): they read as zeros afterwards. Only for
/// memory that is never read again before it is freed.
void give_back(void* p, std::size_t bytes);

/// `read(std::string_view)` on the bytes of `path` (FileBytes), with
/// release_read() reaching them; then refused if the file grew meanwhile.
template <class Read>
auto read_mapped(const std::string& path, ExtentOf extent, Read&& read) {
  FileBytes bytes(path, extent);
  auto result = [&] {
    const ReadingFile reading(bytes);
    return read(bytes.view());
  }();
  bytes.check_unchanged();
  return result;
}

}  // namespace dec::io::detail
