// FolderLock: one holder at a time, the refused one told who holds it, and a killed holder's
// lock gone with it.
#include "base/folder_lock.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/test_util_test.h"

namespace lfgen {
namespace {

namespace fs = std::filesystem;

using testing::message;

fs::path temp(const std::string& name) {
  return testing::temp_folder("lock_test", name);
}

TEST(FolderLock, ASecondHolderIsRefusedUntilTheFirstLetsGo) {
  const fs::path dir = temp("twice");
  {
    const FolderLock first(dir.string());
    EXPECT_TRUE(first.held());
    const std::string m = message([&] { FolderLock second(dir.string()); });
    EXPECT_NE(m.find("folder '" + dir.string() + "' is being written by this process (PID " +
                     std::to_string(getpid()) + ")"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("choose another --out"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(FolderLock again(dir.string()));
  EXPECT_TRUE(fs::exists(dir / kLockFileName));
}

TEST(FolderLock, AnotherProcessIsNamedAndItsLockDiesWithIt) {
  const fs::path dir = temp("child");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const FolderLock lock(dir.string());
    const char ok = 'k';
    if (write(ready[1], &ok, 1) != 1) _exit(1);
    pause();  // until killed
    _exit(0);
  }
  char got = 0;
  ASSERT_EQ(read(ready[0], &got, 1), 1);
  const std::string m = message([&] { FolderLock mine(dir.string()); });
  EXPECT_NE(m.find("is being written by process " + std::to_string(child) + ":"), std::string::npos)
      << m;
  kill(child, SIGKILL);  // nothing is cleaned up: the kernel drops the lock
  int status = 0;
  waitpid(child, &status, 0);
  close(ready[0]);
  close(ready[1]);
  EXPECT_NO_THROW(FolderLock mine(dir.string()));
}

TEST(FolderLock, AFolderThatCannotHoldALockIsAClearError) {
  const fs::path dir = temp("missing");
  const std::string m = message([&] { FolderLock lock((dir / "no" / "such").string()); });
  EXPECT_NE(m.find("cannot lock folder"), std::string::npos) << m;
  EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
}

}  // namespace
}  // namespace lfgen
