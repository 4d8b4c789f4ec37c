// fileio: an output is written whole or not at all; text readers are bounded.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/resource.h>
#include <unistd.h>

#include "fileio/safe_file.h"

namespace fs = std::filesystem;
using lensvp::fileio::LineReader;
using lensvp::fileio::OutputFile;
using lensvp::fileio::read_bounded;
using lensvp::fileio::write_file;

namespace {

class FileIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lensvp_fileio_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  int entries() const { return int(std::distance(fs::directory_iterator(dir_), fs::directory_iterator())); }
  static std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

// A file-size limit makes writes past it fail (EFBIG), as a full disk would.
struct FileSizeLimit {
  explicit FileSizeLimit(rlim_t bytes) {
    std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit l = old;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() { setrlimit(RLIMIT_FSIZE, &old); }
  rlimit old{};
};

}  // namespace

TEST_F(FileIo, WritesTheWholeFile) {
  write_file(path("a.txt"), "hello\n");
  EXPECT_EQ(slurp(path("a.txt")), "hello\n");
  write_file(path("a.txt"), "again\n");  // over an existing file
  EXPECT_EQ(slurp(path("a.txt")), "again\n");
  EXPECT_EQ(entries(), 1) << "no temporary file left";
}

TEST_F(FileIo, AFailedWriteLeavesNothingAndKeepsTheOldFile) {
  write_file(path("old.txt"), "the old contents\n");
  const std::string big(1 << 20, 'x');
  {
    FileSizeLimit limit(64 * 1024);
    EXPECT_THROW(write_file(path("new.txt"), big), std::runtime_error);
    try {
      write_file(path("old.txt"), big);
      ADD_FAILURE() << "a write past the limit succeeded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("old.txt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(path("new.txt")));
  EXPECT_EQ(slurp(path("old.txt")), "the old contents\n");
  EXPECT_EQ(entries(), 1) << "no temporary file left";
}

TEST_F(FileIo, DeviceIsWrittenInPlaceAndAFullOneIsAnError) {
  EXPECT_NO_THROW(write_file("/dev/null", "x"));
  try {
    write_file("/dev/full", "x");
    ADD_FAILURE() << "/dev/full took the write";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no space left"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full")) << "the device is not replaced";
}

TEST_F(FileIo, OutputFileIsInvisibleUntilCommitted) {
  {
    OutputFile f(path("t.log"));
    f.stream() << "line\n";
    EXPECT_FALSE(fs::exists(path("t.log")));
  }  // destroyed without commit: nothing
  EXPECT_EQ(entries(), 0);
  OutputFile f(path("t.log"));
  f.stream() << "line\n";
  f.commit();
  EXPECT_EQ(slurp(path("t.log")), "line\n");
  OutputFile full("/dev/full");
  full.stream() << std::string(100000, 'x');
  EXPECT_THROW(full.commit(), std::runtime_error);
}

TEST_F(FileIo, LineReaderBoundsLinesAndSize) {
  write_file(path("l.txt"), "one\r\ntwo\n\nthree");
  LineReader r(path("l.txt"), "test file", 1000, 10);
  std::string line;
  std::vector<std::string> got;
  while (r.next(line)) got.push_back(line);
  EXPECT_EQ(got, (std::vector<std::string>{"one", "two", "", "three"}));
  EXPECT_EQ(r.line_no(), 4);

  write_file(path("long.txt"), "ok\n" + std::string(11, 'y') + "\n");
  LineReader l(path("long.txt"), "test file", 1000, 10);
  EXPECT_TRUE(l.next(line));
  try {
    l.next(line);
    ADD_FAILURE() << "an 11-character line passed a 10-character limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("long.txt:2: line longer than 10"), std::string::npos) << e.what();
  }
  // A device has no size: counted as read, /dev/zero stops at the line limit.
  LineReader z("/dev/zero", "test file", 1 << 20, 4096);
  EXPECT_THROW(z.next(line), std::invalid_argument);
  EXPECT_THROW(LineReader(path("l.txt"), "test file", 5), std::invalid_argument);
  EXPECT_THROW(LineReader(dir_.string(), "test file", 1000), std::invalid_argument);
  EXPECT_THROW(LineReader(path("missing"), "test file", 1000), std::invalid_argument);
}

TEST_F(FileIo, ReadBoundedRefusesWhatIsTooLarge) {
  write_file(path("b.txt"), std::string(100, 'b'));
  EXPECT_EQ(read_bounded(path("b.txt"), "test file", 100).size(), 100u);
  EXPECT_THROW(read_bounded(path("b.txt"), "test file", 99), std::invalid_argument);
  try {
    read_bounded("/dev/zero", "test file", 1 << 16);
    ADD_FAILURE() << "/dev/zero read whole";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 65536 bytes"), std::string::npos) << e.what();
  }
}
