/// @file io/mapped_file.cpp
/// A regular file mapped read-only for the readers, or read into memory
/// when it cannot be (mapped_file.hpp).

#include "mapped_file.hpp"

#include <dec/error.hpp>

#if defined(_WIN32)
// No mapping: every file is read into memory (read_file), as before.
#define DEC_MAPPED_FILE_POSIX 0
#else
#define DEC_MAPPED_FILE_POSIX 1
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

#include <cerrno>

namespace dec::io::detail {
namespace {

thread_local FileBytes* reading = nullptr;

}  // namespace

std::size_t page_bytes() {
#if !DEC_MAPPED_FILE_POSIX
  return 4096;
#else
  static const std::size_t size = [] {
    const long page = ::sysconf(_SC_PAGESIZE);
    return page > 0 ? static_cast<std::size_t>(page) : std::size_t{4096};
  }();
  return size;
#endif
}

void give_back([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if DEC_MAPPED_FILE_POSIX
  if (bytes > 0) ::madvise(p, bytes, MADV_DONTNEED);  // advice: a failure only keeps the pages
#endif
}

FileBytes::FileBytes(const std::string& path, ExtentOf extent) : path_(path) {
#if DEC_MAPPED_FILE_POSIX
  // Anything but a regular file of known size, or a failure to open or map
  // it: read_file, whose messages (cannot open, not a text file, too long
  // a stream) the readers have always given. The path is looked at before
  // it is opened: opening a FIFO here and again in read_file would let its
  // writer see no reader in between.
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0 && S_ISREG(status.st_mode) && status.st_size > 0) {
    int fd = -1;
    do {
      fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (fd < 0 && errno == EINTR);
    // fstat again: the file opened is the one mapped, whatever the path now names.
    if (fd >= 0 && ::fstat(fd, &status) == 0 && S_ISREG(status.st_mode) && status.st_size > 0) {
      const std::size_t size = static_cast<std::size_t>(status.st_size);
      void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
      if (map != MAP_FAILED) {
        ::madvise(map, size, MADV_SEQUENTIAL);  // advice: read ahead, drop behind; a failure is harmless
        map_ = static_cast<const char*>(map);
        size_ = size;
        fd_ = fd;
        return;
      }
    }
    if (fd >= 0) ::close(fd);
  }
#endif
  text_ = read_file(path, extent);
}

FileBytes::~FileBytes() {
#if DEC_MAPPED_FILE_POSIX
  if (map_ != nullptr) ::munmap(const_cast<char*>(map_), size_);
  if (fd_ >= 0) ::close(fd_);
#endif
}

void FileBytes::release_before(const char* p) {
#if DEC_MAPPED_FILE_POSIX
  if (map_ == nullptr || p < map_ || p > map_ + size_) return;
  const std::size_t offset = static_cast<std::size_t>(p - map_);
  if (offset < released_ + release_step) return;
  const std::size_t end = offset & ~(page_bytes() - 1);
  // Only this process's view of the pages: the file and the page cache
  // keep them, and a later read of them faults them in again.
  if (::madvise(const_cast<char*>(map_) + released_, end - released_, MADV_DONTNEED) == 0) released_ = end;
#else
  (void)p;
#endif
}

void FileBytes::check_unchanged() const {
#if DEC_MAPPED_FILE_POSIX
  if (map_ == nullptr) return;
  struct stat status {};
  if (::fstat(fd_, &status) == 0 && static_cast<std::size_t>(status.st_size) > size_) {
    throw FileError(path_ + ": it grew while being read (from " + std::to_string(size_) +
                    " bytes): it is being written; read it once it is complete");
  }
#endif
}

ReadingFile::ReadingFile(FileBytes& bytes) : previous_(reading) { reading = &bytes; }

ReadingFile::~ReadingFile() { reading = previous_; }

void release_read(const char* p) {
  if (reading != nullptr) reading->release_before(p);
}

}  // namespace dec::io::detail
