// No data lost on a failed write, no unbounded read (docs/io.md, "Writing
// files" and "Reading within bounds"): the library's writers replace a
// file only when the new one is complete, and its readers read no more
// than a file's declared content. A full disk is simulated with
// RLIMIT_FSIZE, which fails every write past the limit with EFBIG on any
// file system, also for root (read-only folders do not stop root).

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/io/atomic_file.hpp>
#include <dec/io/medit.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/io/read_file.hpp>
#include <dec/io/surface.hpp>
#include <dec/io/vtu.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <thread>

namespace fs = std::filesystem;
using dec::Mesh;
using dec::test::folder_entries;
using dec::test::fresh_folder;
using dec::test::read_whole;
using dec::test::temp_path;
using dec::test::write_temp;

namespace {

// While alive, no file of this process may grow past `bytes`: a write past
// it fails with EFBIG, as on a full disk (SIGXFSZ ignored, or it kills).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(std::uintmax_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    handler_ = ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{static_cast<rlim_t>(bytes), saved_.rlim_max};
    EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0) << std::strerror(errno);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    ::signal(SIGXFSZ, handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*handler_)(int) = nullptr;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const dec::FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

// The peak resident memory of this process so far, in bytes.
long long peak_memory() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024;  // Linux: KiB
}

// The message of the FileError `f` throws, and the seconds it took.
std::pair<std::string, double> timed_message_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  std::string message = message_of(f);
  return {message, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

// Two triangles: a surface file small enough for any limit.
Mesh two_triangles() {
  Mesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  mesh.simplices.resize(2, 3);
  mesh.simplices << 0, 1, 2, 1, 3, 2;
  return mesh;
}

}  // namespace

// --- writes -------------------------------------------------------------------

TEST(AtomicWrite, FailedWriteKeepsThePreviousFileInEveryFormat) {
  // Each format: a small good file, then a larger mesh on a "full disk".
  struct Case {
    const char* file;
    Mesh small, large;
  };
  const Case cases[] = {
      {"cube.mesh", dec::box(1), dec::box(6)},          {"sphere.obj", two_triangles(), dec::icosphere(3)},
      {"sphere.off", two_triangles(), dec::icosphere(3)}, {"sphere.ply", two_triangles(), dec::icosphere(3)},
      {"sphere.stl", two_triangles(), dec::icosphere(3)}, {"cube.vtu", dec::box(1), dec::box(6)},
  };
  const std::string dir = fresh_folder("atomic_formats");
  for (const Case& c : cases) {
    const std::string path = (fs::path(dir) / c.file).string();
    dec::io::write_mesh(path, c.small);
    const std::string before = read_whole(path);
    ASSERT_LT(before.size(), 4096u) << c.file << ": the good file must fit under the limit";
    std::string message;
    {
      const FileSizeLimit full(4096);
      message = message_of([&] { dec::io::write_mesh(path, c.large); });
    }
    EXPECT_NE(message.find("cannot write '" + path + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(std::strerror(EFBIG)), std::string::npos) << message;  // the reason, strerror's words
    EXPECT_NE(message.find("left as it was"), std::string::npos) << message;
    EXPECT_EQ(read_whole(path), before) << c.file << ": the previous file is intact";
    dec::io::write_mesh(path, c.large);  // and without the limit the same write succeeds
    EXPECT_GT(read_whole(path).size(), 4096u) << c.file;
  }
  std::vector<std::string> expected;
  for (const Case& c : cases) expected.push_back(c.file);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(folder_entries(dir), expected) << "no temporary is left behind";
}

TEST(AtomicWrite, VtuFilesAreReplacedAsOneSet) {
  // OUT.vtu, OUT.1-forms.vtu and OUT.vtm: the limit lets the main file
  // through and stops the larger 1-forms file, so a per-file write would
  // leave a new OUT.vtu beside the old 1-forms.
  const Mesh mesh = dec::box(5, dec::CubeSplit::kuhn);
  const dec::SimplicialComplex K = mesh.complex();
  const auto options = [&](double scale) {
    dec::io::WriteOptions w;
    w.binary = true;  // sizes independent of the values
    for (const char* name : {"a", "b", "c"})
      w.fields.push_back({name, 1, Eigen::VectorXd::Constant(K.num_simplices(1), scale)});
    return w;
  };
  const std::string dir = fresh_folder("atomic_vtu");
  const std::string path = dir + "/out.vtu";
  const std::vector<std::string> files = dec::io::write_vtu(path, mesh, options(1.0));
  ASSERT_EQ(files.size(), 3u);
  std::vector<std::string> before;
  for (const std::string& f : files) before.push_back(read_whole(f));
  ASSERT_LT(before[0].size(), before[1].size()) << "the test needs the 1-forms file to be the larger";
  std::string message;
  {
    const FileSizeLimit full((before[0].size() + before[1].size()) / 2);
    message = message_of([&] { dec::io::write_vtu(path, mesh, options(2.0)); });
  }
  EXPECT_NE(message.find("cannot write '" + files[1] + "'"), std::string::npos) << message;
  for (std::size_t i = 0; i < files.size(); ++i) EXPECT_EQ(read_whole(files[i]), before[i]) << files[i];
  EXPECT_EQ(folder_entries(dir), (std::vector<std::string>{"out.1-forms.vtu", "out.vtm", "out.vtu"}));
}

TEST(AtomicWrite, SeveralFilesAreWrittenAsOneSet) {
  const std::string dir = fresh_folder("atomic_set");
  const std::string a = dir + "/a.csv";
  dec::io::write_file_atomically(a, "old");
  // The second path cannot be written: the first is not replaced either.
  const std::string message =
      message_of([&] { dec::io::write_files_atomically({a, dir + "/missing/b.svg"}, {"new", "new"}); });
  EXPECT_NE(message.find(dir + "/missing/b.svg"), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_EQ(read_whole(a), "old");
  EXPECT_EQ(folder_entries(dir), std::vector<std::string>{"a.csv"});
}

TEST(AtomicWrite, UncommittedFileLeavesTheTargetAndNoTemporary) {
  // An exception between the writes and the commit (a writer's check, a
  // bad_alloc) unwinds through the destructor.
  const std::string dir = fresh_folder("atomic_unwind");
  const std::string path = dir + "/kept.txt";
  dec::io::write_file_atomically(path, "previous");
  try {
    dec::io::AtomicFile file(path);
    file.stream() << "half of the new conte";
    file.finish();  // complete on disk, but never committed
    throw std::runtime_error("a failure before the commit");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_whole(path), "previous");
  EXPECT_EQ(folder_entries(dir), std::vector<std::string>{"kept.txt"});
}

TEST(AtomicWrite, DeviceIsWrittenInPlaceAndItsWriteErrorNamed) {
  // /dev/full is a device whose every write fails with ENOSPC: there is no
  // file to keep, so it is written in place, and the error is its own.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const std::string message = message_of([] { dec::io::write_mesh("/dev/full", dec::box(2), {"medit"}); });
  EXPECT_NE(message.find("cannot write '/dev/full'"), std::string::npos) << message;
  EXPECT_NE(message.find(std::strerror(ENOSPC)), std::string::npos) << message;
  EXPECT_EQ(message.find("left as it was"), std::string::npos) << "nothing was kept: " << message;
  EXPECT_NO_THROW(dec::io::write_mesh("/dev/null", dec::box(2), {"medit"}));
  EXPECT_EQ(dec::io::cannot_write_file("/dev/null"), "");
}

TEST(AtomicWrite, PathsThatCannotBeWrittenAreNamedBeforeAnythingIsCreated) {
  const std::string dir = fresh_folder("atomic_paths");
  write_temp("atomic_paths/plain.txt", "x");
  const struct {
    std::string path, reason;
  } cases[] = {
      {dir + "/missing/out.mesh", "the folder '" + dir + "/missing' does not exist"},
      {dir + "/plain.txt/out.mesh", "'" + dir + "/plain.txt' is not a folder"},
      {dir, "it is a folder"},
      {dir + "/out/", "it names a folder (it ends with a separator)"},
      {"", "no file name given"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(dec::io::cannot_write_file(c.path), c.reason) << c.path;
    const std::string message = message_of([&] { dec::io::write_mesh(c.path, dec::box(1), {"medit"}); });
    EXPECT_NE(message.find(c.reason), std::string::npos) << message;
  }
  EXPECT_EQ(folder_entries(dir), std::vector<std::string>{"plain.txt"});
  EXPECT_EQ(dec::io::cannot_write_file(dir + "/new.mesh"), "");
}

TEST(AtomicWrite, ReplacedFileKeepsItsModeAndALinkStaysALink) {
  const std::string dir = fresh_folder("atomic_mode");
  const std::string target = dir + "/target.txt", link = dir + "/link.txt";
  dec::io::write_file_atomically(target, "one");
  fs::permissions(target, fs::perms(0640));
  fs::create_symlink("target.txt", link);
  dec::io::write_file_atomically(link, "two");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_whole(target), "two");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms(0640));
  EXPECT_EQ(folder_entries(dir), (std::vector<std::string>{"link.txt", "target.txt"}));
}

TEST(AtomicWrite, ReadOnlyFileIsNotReplaced) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes read-only files";
  const std::string dir = fresh_folder("atomic_read_only");
  const std::string path = dir + "/locked.txt";
  dec::io::write_file_atomically(path, "locked");
  fs::permissions(path, fs::perms(0444));
  const std::string message = message_of([&] { dec::io::write_file_atomically(path, "new"); });
  EXPECT_NE(message.find("read-only"), std::string::npos) << message;
  EXPECT_EQ(read_whole(path), "locked");
}

// --- folders ------------------------------------------------------------------

namespace {
bool is_txt(const std::string& name) { return name.size() > 4 && name.compare(name.size() - 4, 4, ".txt") == 0; }

void write_set(const std::string& folder, const std::vector<std::string>& names, const std::string& text) {
  dec::io::StagedFolder staged(folder);
  for (const std::string& name : names) {
    dec::io::AtomicFile file(staged.file(name), staged.final_path(name));
    file.stream() << text;
    file.commit();
  }
  staged.commit(is_txt);
}
}  // namespace

TEST(StagedFolder, ReplacesAnEarlierSetWholeAndNeverMixesTwo) {
  const std::string parent = fresh_folder("staged_replace");
  const std::string folder = parent + "/out";
  write_set(folder, {"a.txt", "b.txt"}, "old");
  EXPECT_EQ(folder_entries(folder), (std::vector<std::string>{"a.txt", "b.txt"}));
  write_set(folder, {"c.txt"}, "new");  // b.txt of the old set goes with it
  EXPECT_EQ(folder_entries(folder), std::vector<std::string>{"c.txt"});
  EXPECT_EQ(read_whole(folder + "/c.txt"), "new");
  EXPECT_EQ(folder_entries(parent), std::vector<std::string>{"out"}) << "no staging or old folder is left";
}

TEST(StagedFolder, FailureBeforeTheCommitLeavesTheOldSetWhole) {
  const std::string parent = fresh_folder("staged_failure");
  const std::string folder = parent + "/out";
  write_set(folder, {"a.txt", "b.txt"}, "old");
  std::string message;
  {
    const FileSizeLimit full(2);
    message = message_of([&] { write_set(folder, {"a.txt", "b.txt"}, "a longer new text"); });
  }
  // The message names the file where it would go, not the staging folder.
  EXPECT_NE(message.find("cannot write '" + folder + "/a.txt'"), std::string::npos) << message;
  EXPECT_EQ(folder_entries(folder), (std::vector<std::string>{"a.txt", "b.txt"}));
  EXPECT_EQ(read_whole(folder + "/a.txt"), "old");
  EXPECT_EQ(folder_entries(parent), std::vector<std::string>{"out"});
}

TEST(StagedFolder, FolderWithOtherFilesIsRefusedAndKept) {
  const std::string parent = fresh_folder("staged_foreign");
  const std::string folder = parent + "/out";
  write_set(folder, {"a.txt"}, "old");
  write_temp("staged_foreign/out/notes.md", "mine");
  EXPECT_NE(dec::io::cannot_write_folder(folder, is_txt).find("'notes.md'"), std::string::npos);
  const std::string message = message_of([&] { write_set(folder, {"a.txt"}, "new"); });
  EXPECT_NE(message.find("'notes.md'"), std::string::npos) << message;
  EXPECT_EQ(folder_entries(folder), (std::vector<std::string>{"a.txt", "notes.md"}));
  EXPECT_EQ(read_whole(folder + "/a.txt"), "old");
  EXPECT_EQ(folder_entries(parent), std::vector<std::string>{"out"});
  EXPECT_NE(dec::io::cannot_write_folder(parent + "/out/a.txt", is_txt), "") << "a file is not a folder";
  EXPECT_EQ(dec::io::cannot_write_folder(parent + "/new/deeper", is_txt), "") << "parents are created";
}

// --- reads --------------------------------------------------------------------

TEST(BoundedRead, DevZeroIsRefusedAtOnceInEveryFormat) {
  // Before: every reader read /dev/zero until memory ran out.
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero on this system";
  const long long memory_before = peak_memory();
  for (const char* format : {"medit", "obj", "off", "ply", "stl", "gmsh"}) {
    dec::io::ReadOptions options;
    options.format = format;
    const auto [message, seconds] = timed_message_of([&] { dec::io::read_mesh("/dev/zero", options); });
    EXPECT_EQ(message.rfind("/dev/zero: ", 0), 0u) << format << ": " << message;
    EXPECT_LT(seconds, 2.0) << format;
  }
  EXPECT_LT(peak_memory() - memory_before, 64ll << 20) << "read no more than a first chunk";
}

namespace {
// An endless stream of one line, e.g. `yes "v 0 0 0"`.
class EndlessLines : public std::streambuf {
 public:
  explicit EndlessLines(std::string line) {
    for (int i = 0; i < 8192; ++i) block_ += line;
  }

 protected:
  int_type underflow() override {
    setg(block_.data(), block_.data(), block_.data() + block_.size());
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::string block_;
};
}  // namespace

TEST(BoundedRead, EndlessTextStreamStopsAtTheStreamLimit) {
  EndlessLines lines("v 0 0 0\n");
  std::istream in(&lines);
  const std::string message = message_of([&] { dec::io::read_obj(in, "endless.obj"); });
  EXPECT_NE(message.find("endless.obj: not a regular file, and longer than the 256 MiB"), std::string::npos)
      << message;
}

TEST(BoundedRead, BinaryStlStreamEndsWhereItsHeaderSays) {
  // 80 header bytes, the count, 50 bytes a triangle.
  std::string stl(84 + 50, '\0');
  std::memcpy(stl.data(), "binary", 6);
  stl[80] = 1;
  const float corners[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // normal, then three corners
  std::memcpy(stl.data() + 84, corners, sizeof corners);
  {
    std::istringstream exact(stl);
    EXPECT_EQ(dec::io::read_stl(exact, "one.stl").simplices.rows(), 1);
  }
  std::istringstream longer(stl + "trailing data");
  const std::string message = message_of([&] { dec::io::read_stl(longer, "one.stl"); });
  EXPECT_NE(message.find("goes on past the 134 bytes its start declares (a binary STL of 1 triangles"),
            std::string::npos)
      << message;
}

TEST(BoundedRead, HugeDeclaredCountsInSmallFilesFailBeforeAllocating) {
  // Counts of 2-4·10^9 elements in files of a few bytes: an error naming the
  // file, in milliseconds, without the memory the counts would take.
  std::string stl(100, '\0');
  const std::uint32_t count = 4000000000u;
  std::memcpy(stl.data() + 80, &count, 4);  // little-endian hosts, as the test machines
  const std::string stl_path = write_temp("huge_count.stl", stl);
  const std::string ply_ascii = write_temp(
      "huge_count.ply", "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
  const std::string ply_binary = write_temp(
      "huge_count_binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\n"
                               "property double y\nproperty double z\nend_header\n" + std::string(24, '\0'));
  const std::string medit =
      write_temp("huge_count.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n2000000000\n0 0 0 0\nEnd\n");
  const long long memory_before = peak_memory();
  for (const std::string& path : {stl_path, ply_ascii, ply_binary, medit}) {
    const auto [message, seconds] = timed_message_of([&] { dec::io::read_mesh(path); });
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_LT(seconds, 1.0) << path;
  }
  EXPECT_LT(peak_memory() - memory_before, 64ll << 20) << "nothing allocated from the counts";
  EXPECT_NE(message_of([&] { dec::io::read_mesh(stl_path); }).find("4,000,000,000 triangles"), std::string::npos);
  // The same header from a stream: refused from its first bytes.
  std::istringstream in(stl);
  const std::string message = message_of([&] { dec::io::read_stl(in, "huge.stl"); });
  EXPECT_NE(message.find("more than the 256 MiB read from a stream"), std::string::npos) << message;
}

TEST(BoundedRead, SmallMeshThroughAFifoIsRead) {
  // `dec info <(cat mesh.obj)`: a pipe with a small valid mesh is fine.
  const std::string fifo = temp_path("mesh.fifo");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] { std::ofstream(fifo) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; });
  dec::io::ReadOptions options;
  options.format = "obj";
  const Mesh mesh = dec::io::read_mesh(fifo, options);
  writer.join();
  EXPECT_EQ(mesh.simplices.rows(), 1);
  EXPECT_EQ(mesh.vertices.rows(), 3);
  fs::remove(fifo);
}

TEST(BoundedRead, TextFileOfValuesIsReadAndAStreamOfZerosRefused) {
  EXPECT_EQ(dec::io::read_text_file(write_temp("values.txt", "1 2 3\n")), "1 2 3\n");
  if (fs::exists("/dev/zero")) {
    const std::string message = message_of([] { dec::io::read_text_file("/dev/zero"); });
    EXPECT_EQ(message, "/dev/zero: not a text file: a NUL byte at byte 0 (the format is text)");
  }
}

// --- mapped files (lib/src/io/mapped_file.hpp) ------------------------------
//
// A regular file is mapped and its parsed pages given back as it is read;
// a FIFO is read into memory. Both must give the same mesh, and a file
// cut in the middle of a record the same message as the same bytes read
// from a stream. The files are larger than the 1 MiB step at which pages
// are given back, so that the messages come after some were.

namespace {

// Writes `bytes` into a FIFO at `fifo` from a thread and reads it as `format`.
Mesh read_through_fifo(const std::string& fifo, const std::string& bytes, const std::string& format) {
  fs::remove(fifo);
  EXPECT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << bytes; });
  dec::io::ReadOptions options;
  options.format = format;
  Mesh mesh;
  try {
    mesh = dec::io::read_mesh(fifo, options);
  } catch (...) {
    writer.join();
    fs::remove(fifo);
    throw;
  }
  writer.join();
  fs::remove(fifo);
  return mesh;
}

struct MappedCase {
  const char* file;
  const char* format;
  bool binary;
  Mesh mesh;
};

std::vector<MappedCase> mapped_cases() {
  return {{"mapped.mesh", "medit", false, dec::box(20, dec::CubeSplit::kuhn)},
          {"mapped_ascii.stl", "stl", false, dec::torus_surface(80, 40)},
          {"mapped_binary.stl", "stl", true, dec::torus_surface(150, 100)},
          {"mapped_ascii.ply", "ply", false, dec::torus_surface(150, 100)},
          {"mapped_binary.ply", "ply", true, dec::torus_surface(300, 150)}};
}

}  // namespace

TEST(MappedRead, AFileAndTheSameBytesThroughAFifoGiveTheSameMesh) {
  for (const MappedCase& c : mapped_cases()) {
    const std::string path = temp_path(c.file);
    dec::io::WriteOptions write;
    write.binary = c.binary;
    dec::io::write_mesh(path, c.mesh, write);
    const std::string bytes = read_whole(path);
    ASSERT_GT(bytes.size(), std::size_t{1} << 20) << c.file << ": past the step at which pages are given back";
    const Mesh mapped = dec::io::read_mesh(path);
    const Mesh piped = read_through_fifo(temp_path(std::string(c.file) + ".fifo"), bytes, c.format);
    EXPECT_EQ(mapped.vertices, piped.vertices) << c.file;
    EXPECT_EQ(mapped.simplices, piped.simplices) << c.file;
    EXPECT_EQ(mapped.vertex_labels, piped.vertex_labels) << c.file;
    EXPECT_EQ(mapped.simplex_labels, piped.simplex_labels) << c.file;
    EXPECT_EQ(mapped.warnings, piped.warnings) << c.file;
    EXPECT_EQ(mapped.simplices.rows(), c.mesh.simplices.rows()) << c.file;
  }
}

TEST(MappedRead, AFileCutInARecordGivesTheMessageOfTheSameBytesFromAStream) {
  for (const MappedCase& c : mapped_cases()) {
    const std::string whole_path = temp_path(c.file);
    dec::io::WriteOptions write;
    write.binary = c.binary;
    dec::io::write_mesh(whole_path, c.mesh, write);
    const std::string whole = read_whole(whole_path);
    // Cut 40 % of the way through, one byte past a record's start: in the
    // middle of a vertex or element, after more than 1 MiB.
    std::size_t cut = whole.size() * 2 / 5;
    if (!c.binary) cut = whole.find('\n', cut) + 3;
    const std::string cut_bytes = whole.substr(0, cut);
    const std::string path = write_temp(std::string("cut_") + c.file, cut_bytes);
    dec::io::ReadOptions options;
    options.format = c.format;
    const std::string from_file = message_of([&] { dec::io::read_mesh(path, options); });
    std::istringstream in(cut_bytes);
    const std::string format = c.format;
    const std::string from_stream = message_of([&] {
      if (format == "medit") dec::io::read_medit(in, path);
      if (format == "stl") dec::io::read_stl(in, path);
      if (format == "ply") dec::io::read_ply(in, path);
    });
    EXPECT_NE(from_file, "(no FileError)") << c.file << ": a cut file must be refused";
    EXPECT_EQ(from_file, from_stream) << c.file;
    EXPECT_EQ(from_file.rfind(path + ":", 0), 0u) << from_file;
    EXPECT_NE(from_file.find(c.binary && std::string(c.format) == "stl" ? "truncated" : "unexpected end of file"),
              std::string::npos)
        << from_file;
  }
}

TEST(MappedRead, AnEmptyFileIsRefusedAsBefore) {
  // Size 0: not mapped (mmap refuses it), read as a stream that ends at once.
  const std::string path = write_temp("empty_mapped.stl", "");
  EXPECT_EQ(message_of([&] { dec::io::read_mesh(path); }), path + ": empty file: not an STL file");
}
