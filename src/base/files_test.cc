// read_file and write_file_atomic: their refusals name the file and the problem.
#include "base/files.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/test_util_test.h"

namespace lfgen {
namespace {

namespace fs = std::filesystem;

using testing::message;

fs::path temp(const std::string& name) {
  return testing::temp_folder("files_test", name);
}

TEST(Files, ReadRefusesMissingFilesFoldersAndTooLargeFiles) {
  const fs::path dir = temp("read");
  EXPECT_NE(message([&] { read_file((dir / "nope.yaml").string()); }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(message([&] { read_file(dir.string()); }).find("not a regular file"),
            std::string::npos);
  write_file_atomic((dir / "a.txt").string(), std::string(100, 'x'));
  EXPECT_EQ(read_file((dir / "a.txt").string()).size(), 100U);
  EXPECT_NO_THROW(read_file((dir / "a.txt").string(), 100));
  const std::string m = message([&] { read_file((dir / "a.txt").string(), 99); });
  EXPECT_NE(m.find("holds 100 bytes, more than the 99"), std::string::npos) << m;
  // A file name is quoted safely.
  const std::string odd = message([&] { read_file((dir / "b\x01.yaml").string()); });
  EXPECT_NE(odd.find("b\\x01.yaml"), std::string::npos) << odd;
}

TEST(Files, WriteIntoAnUnwritableFolderIsAClearError) {
  if (geteuid() == 0) {
    // root writes anywhere; a path through a regular file cannot be created by anyone.
    const fs::path dir = temp("write_root");
    write_file_atomic((dir / "file").string(), "x");
    const std::string m =
        message([&] { write_file_atomic((dir / "file/sub/out.json").string(), "y"); });
    EXPECT_NE(m.find("cannot write"), std::string::npos) << m;
    EXPECT_NE(m.find("file/sub/out.json"), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(dir / "file/sub"));
    return;
  }
  const fs::path dir = temp("write");
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string m = message([&] { write_file_atomic((dir / "out.json").string(), "y"); });
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_NE(m.find("cannot write"), std::string::npos) << m;
  EXPECT_NE(m.find("writable"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "out.json.tmp"));
}

TEST(Files, AFullDiskIsAClearErrorAndLeavesTheOldFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // /dev/full accepts the open and fails every write with ENOSPC; a symlink named PATH.tmp
  // sends the temp file there.
  const fs::path dir = temp("full");
  const fs::path target = dir / "result.json";
  write_file_atomic(target.string(), "old");
  fs::create_symlink("/dev/full", dir / "result.json.tmp");
  const std::string m =
      message([&] { write_file_atomic(target.string(), std::string(1 << 16, 'n')); });
  EXPECT_NE(m.find("disk full"), std::string::npos) << m;
  EXPECT_EQ(read_file(target.string()), "old");
}

TEST(Files, ASymlinkLoopOrAnOverlongNameIsNamedNotThrownAsAnInternalError) {
  const fs::path dir = temp("loop");
  fs::create_symlink(dir / "b", dir / "a");
  fs::create_symlink(dir / "a", dir / "b");
  std::string m = message([&] { read_file((dir / "a").string()); });
  EXPECT_NE(m.find("Too many levels of symbolic links; check the path"), std::string::npos) << m;
  std::string deep = dir.string();
  while (deep.size() < 5000) deep += "/abcdefghij";
  m = message([&] { read_file(deep); });
  EXPECT_NE(m.find("File name too long"), std::string::npos) << m.substr(m.size() - 80);
}

}  // namespace
}  // namespace lfgen
