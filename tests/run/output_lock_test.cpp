// SPDX-License-Identifier: MIT
#include "ltsg/run/output_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::run {
namespace {

namespace fs = std::filesystem;
using io::StagingDir;

class OutputLockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ltsg_lock_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(OutputLockTest, ASecondWriterIsRefusedNamingTheHolder) {
  const std::string out = (root_ / "out").string();
  {
    const OutputLock first(out, "ltsg campaign first");
    EXPECT_FALSE(fs::exists(out));  // the lock lies beside the output, which it never creates
    try {
      const OutputLock second(out, "ltsg campaign second");
      ADD_FAILURE() << "two writers held one output";
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kInput);
      EXPECT_EQ(e.file(), out);
      EXPECT_EQ(e.field(), "--out");
      EXPECT_NE(e.reason().find("pid " + std::to_string(::getpid())), std::string::npos)
          << e.what();
      EXPECT_NE(e.reason().find("ltsg campaign first"), std::string::npos) << e.what();
    }
    // Shards of one job have locks of their own.
    const OutputLock shard(out, "shard 1", "shard-1-of-2");
  }
  const OutputLock again(out, "ltsg campaign third");  // released with its holder
}

TEST_F(OutputLockTest, AStagingDirectoryReplacesTheOutputWhole) {
  const fs::path out = root_ / "out";
  fs::create_directories(out / "tsg");
  std::ofstream(out / "tsg" / "summary.json") << "old";
  {
    StagingDir staging(out.string());
    EXPECT_TRUE(fs::is_directory(staging.path()));
    std::ofstream(fs::path(staging.path()) / "summary.json") << "new";
    EXPECT_TRUE(fs::exists(out / "tsg" / "summary.json"));  // nothing changes before the commit
    staging.Commit();
    EXPECT_FALSE(fs::exists(staging.path()));
  }
  EXPECT_FALSE(fs::exists(out / "tsg"));  // the old content went with the old directory
  std::ifstream in(out / "summary.json");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "new");
  // A staging directory that is never committed leaves nothing behind.
  std::string path;
  {
    StagingDir abandoned(out.string());
    path = abandoned.path();
    std::ofstream(fs::path(path) / "x") << "x";
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  // Into a directory that does not exist yet.
  StagingDir fresh((root_ / "a" / "b").string());
  fresh.Commit();
  EXPECT_TRUE(fs::is_directory(root_ / "a" / "b"));
}

}  // namespace
}  // namespace ltsg::run
