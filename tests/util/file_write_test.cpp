// util::WriteFileAtomically and util::AppendFile: a file is whole or not there (its old self
// stays), and a failure names the file and the system's reason, on a filesystem that is really
// full (a 40 KB tmpfs the test mounts; skipped where it cannot mount).
#include "util/file_write.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

namespace ipas::util {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// A directory of the test's own, on a 40 KB tmpfs when `small` (else on the usual disk).
class Dir {
 public:
  explicit Dir(bool small) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (fs::temp_directory_path() /
             ("ipas_file_write_" + std::string(info->name()) + "_" + std::to_string(getpid())))
                .string();
    fs::create_directories(path_);
    if (small) mounted_ = mount("tmpfs", path_.c_str(), "tmpfs", 0, "size=40k") == 0;
    mount_error_ = errno;
  }
  ~Dir() {
    if (mounted_) umount(path_.c_str());
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  bool mounted() const { return mounted_; }
  std::string why() const { return std::strerror(mount_error_); }

 private:
  std::string path_;
  bool mounted_ = false;
  int mount_error_ = 0;
};

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

TEST(WriteFileAtomically, WritesTheWholeFileAndLeavesNoTemporary) {
  Dir d(false);
  const std::string p = d.path() + "/summary.json";
  std::string text(100000, 'x');
  for (std::size_t i = 0; i < text.size(); i += 97) text[i] = '\n';
  WriteFileAtomically(p, text);
  EXPECT_EQ(ReadAll(p), text);
  WriteFileAtomically(p, "short\n", Sync::kDurable);  // replaces
  EXPECT_EQ(ReadAll(p), "short\n");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  EXPECT_EQ(DirectoryOf(p), d.path());
  EXPECT_EQ(DirectoryOf("x.json"), ".");
  EXPECT_EQ(DirectoryOf("/x.json"), "/");
}

TEST(WriteFileAtomically, AMissingDirectoryIsNamedWithTheReason) {
  Dir d(false);
  const std::string p = d.path() + "/no/such/dir/actor.json";
  const std::string e = ErrorOf([&] { WriteFileAtomically(p, "{}\n"); });
  EXPECT_NE(e.find("cannot write " + p + ": " + std::strerror(ENOENT)), std::string::npos) << e;
}

TEST(WriteFileAtomically, OnAFullDiskTheOldFileStaysAndTheErrorSaysSo) {
  Dir d(true);
  if (!d.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << d.why();
  const std::string p = d.path() + "/actor.json";
  WriteFileAtomically(p, "{\"old\": true}\n");
  const std::string big(100 * 1024, 'a');  // more than the 40 KB there are
  const std::string e = ErrorOf([&] { WriteFileAtomically(p, big); });
  EXPECT_EQ(e, "cannot write " + p + ": " + std::strerror(ENOSPC));
  EXPECT_EQ(ReadAll(p), "{\"old\": true}\n");  // not cut, not replaced
  EXPECT_FALSE(fs::exists(p + ".tmp"));         // the space is given back
  // A file that was not there is still not there.
  const std::string q = d.path() + "/referee.json";
  EXPECT_NE(ErrorOf([&] { WriteFileAtomically(q, big, Sync::kDurable); }).find(std::strerror(ENOSPC)),
            std::string::npos);
  EXPECT_FALSE(fs::exists(q));
  // What fits is still written whole.
  WriteFileAtomically(q, "{}\n");
  EXPECT_EQ(ReadAll(q), "{}\n");
}

TEST(AppendFile, OnAFullDiskAnAppendThrowsNamingTheFile) {
  Dir d(true);
  if (!d.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << d.why();
  const std::string p = d.path() + "/journal.jsonl";
  AppendFile f(p, Sync::kDurable);
  const std::string line(1000, 'j');
  std::string e = "(no FileError)";
  int appended = 0;
  for (; appended < 100 && e == "(no FileError)"; ++appended)
    e = ErrorOf([&] { f.Append(line + "\n"); });
  EXPECT_EQ(e, "cannot append to " + p + ": " + std::strerror(ENOSPC));
  EXPECT_GT(appended, 10);  // the lines that fitted went in
  EXPECT_LT(appended, 60);
  // Every line before the failing one is whole.
  const std::string text = ReadAll(p);
  EXPECT_EQ(text.substr(0, (appended - 1) * (line.size() + 1)),
            [&] {
              std::string s;
              for (int i = 0; i + 1 < appended; ++i) s += line + "\n";
              return s;
            }());
}

TEST(TruncateFile, CutsAndNamesAMissingFile) {
  Dir d(false);
  const std::string p = d.path() + "/journal.jsonl";
  WriteFileAtomically(p, "abc\ndef");
  TruncateFile(p, 4, Sync::kDurable);
  EXPECT_EQ(ReadAll(p), "abc\n");
  const std::string e = ErrorOf([&] { TruncateFile(p + ".none", 0, Sync::kNone); });
  EXPECT_NE(e.find("cannot open " + p + ".none: "), std::string::npos) << e;
}

}  // namespace
}  // namespace ipas::util
