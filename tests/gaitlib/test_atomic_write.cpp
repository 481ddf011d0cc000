// cosmos::write_file_atomic and commit_file_atomic (gaitlib/writer/atomic_write.hpp), used
// for the gait-library header, offline_opt's and sim_bridge's outputs: the file and its
// folder are fsynced, a failure at any step leaves the old file as it was and no temporary
// file behind.
#include <gtest/gtest.h>

#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_write.hpp"

// This program's fsync stands in front of libc's (the executable's symbol wins for every
// caller): it counts the calls and, when asked, fails like a disk that lost the write.
static int g_fsyncs = 0;
static bool g_fsync_fails = false;
extern "C" int fsync(int fd) {
  ++g_fsyncs;
  if (g_fsync_fails) {
    errno = EIO;
    return -1;
  }
  using Fn = int (*)(int);
  static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "fsync"));
  return real(fd);
}

namespace {

std::string make_dir() {
  char t[] = "/tmp/atomic_write_XXXXXX";
  return mkdtemp(t) ? std::string(t) : std::string();
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  while (dirent* e = d ? readdir(d) : nullptr)
    if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
  if (d) closedir(d);
  return out;
}

// The folder holds just `name`, with `content` (no temporary file); then both are removed.
void expect_only_then_remove(const std::string& dir, const std::string& name,
                             const std::string& content) {
  EXPECT_EQ(slurp(dir + "/" + name), content);
  EXPECT_EQ(entries(dir), std::vector<std::string>{name});
  std::remove((dir + "/" + name).c_str());
  rmdir(dir.c_str());
}

TEST(AtomicWrite, WritesAndSyncsTheFileAndItsFolder) {
  const std::string dir = make_dir(), path = dir + "/out.json";
  ASSERT_FALSE(dir.empty());
  g_fsyncs = 0;
  ASSERT_EQ(cosmos::write_file_atomic(path, "first\n"), "");
  EXPECT_EQ(g_fsyncs, 2);  // the file before the rename, the folder after it
  ASSERT_EQ(cosmos::write_file_atomic(path, "second\n"), "");
  expect_only_then_remove(dir, "out.json", "second\n");
}

TEST(AtomicWrite, AFailedFsyncLeavesTheOldFileAndNoTemporary) {
  const std::string dir = make_dir(), path = dir + "/out.json";
  ASSERT_EQ(cosmos::write_file_atomic(path, "good\n"), "");
  g_fsync_fails = true;
  const std::string err = cosmos::write_file_atomic(path, "never seen\n");
  g_fsync_fails = false;
  EXPECT_NE(err.find("cannot fsync"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << "one line";
  expect_only_then_remove(dir, "out.json", "good\n");
}

TEST(AtomicWrite, AFailedRenameLeavesNoTemporary) {
  const std::string dir = make_dir(), path = dir + "/is_a_dir";
  ASSERT_EQ(mkdir(path.c_str(), 0755), 0);
  const std::string sub = path + "/keep";
  ASSERT_EQ(cosmos::write_file_atomic(sub, "x"), "");  // a directory that is not empty
  const std::string err = cosmos::write_file_atomic(path, "y");
  EXPECT_NE(err.find("cannot rename"), std::string::npos) << err;
  EXPECT_EQ(entries(dir), std::vector<std::string>{"is_a_dir"});
  std::remove(sub.c_str());
  rmdir(path.c_str());
  rmdir(dir.c_str());
}

void put(const std::string& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

TEST(AtomicCommit, SyncsAndRenamesAFileAnotherWriterClosed) {
  const std::string dir = make_dir(), path = dir + "/run.mp4", tmp = dir + "/.tmp.run.mp4";
  ASSERT_EQ(cosmos::write_file_atomic(path, "old"), "");
  put(tmp, "new");
  g_fsyncs = 0;
  ASSERT_EQ(cosmos::commit_file_atomic(tmp, path), "");
  EXPECT_EQ(g_fsyncs, 2);  // the file before the rename, the folder after it
  expect_only_then_remove(dir, "run.mp4", "new");
}

TEST(AtomicCommit, AFailedFsyncLeavesTheOldFileAndNoTemporary) {
  const std::string dir = make_dir(), path = dir + "/run.mp4", tmp = dir + "/.tmp.run.mp4";
  ASSERT_EQ(cosmos::write_file_atomic(path, "good"), "");
  put(tmp, "never seen");
  g_fsync_fails = true;
  const std::string err = cosmos::commit_file_atomic(tmp, path);
  g_fsync_fails = false;
  EXPECT_NE(err.find("cannot fsync"), std::string::npos) << err;
  expect_only_then_remove(dir, "run.mp4", "good");
}

TEST(AtomicCommit, AMissingTemporaryIsOneLineAndKeepsTheOldFile) {
  const std::string dir = make_dir(), path = dir + "/run.mp4";
  ASSERT_EQ(cosmos::write_file_atomic(path, "good"), "");
  const std::string err = cosmos::commit_file_atomic(dir + "/.tmp.absent.mp4", path);
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
  expect_only_then_remove(dir, "run.mp4", "good");
}

TEST(AtomicWrite, AMissingFolderIsOneLine) {
  const std::string err = cosmos::write_file_atomic("/nonexistent_dir_for_test/x.json", "x");
  EXPECT_NE(err.find("cannot create"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
}

}  // namespace
