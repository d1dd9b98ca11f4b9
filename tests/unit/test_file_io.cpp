#include "ImageCompare.h"
#include "citylod/core/FileIo.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;
namespace fs = std::filesystem;

TEST(FileIo, AtomicWriteReplacesAndLeavesNoTemporaryFile) {
    const fs::path dir = fs::path(test::testOutputDir()) / "atomic";
    fs::remove_all(dir);
    const fs::path file = dir / "nested" / "a.txt";
    ASSERT_TRUE(writeFileAtomic(file, std::string_view("first")).ok());
    ASSERT_TRUE(writeFileAtomic(file, std::string_view("second")).ok());
    auto bytes = readFileBytes(file);
    ASSERT_TRUE(bytes.ok());
    EXPECT_EQ(std::string(bytes->begin(), bytes->end()), "second");
    int entries = 0;
    for (const auto& e : fs::directory_iterator(file.parent_path())) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

TEST(FileIo, WriteIntoUnwritablePlaceFails) {
    // A regular file cannot be a parent folder.
    const fs::path blocker = fs::path(test::testOutputDir()) / "blocker";
    ASSERT_TRUE(writeFileAtomic(blocker, std::string_view("x")).ok());
    auto r = writeFileAtomic(blocker / "child.txt", std::string_view("y"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Io);
}

TEST(FileIo, ReadingADirectoryIsInvalidInput) {
    auto r = readFileBytes(test::testOutputDir());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
}

TEST(FileIo, StaleTemporariesOfAKilledWriteAreRemovedFinishedFilesKept) {
    // A write killed between fopen and rename leaves ".<name>.tmp<pid>_<n>"; resuming removes exactly those.
    const fs::path dir = fs::path(test::testOutputDir()) / "stale-temporaries";
    fs::remove_all(dir);
    ASSERT_TRUE(writeFileAtomic(dir / "done.glb", std::string_view("finished")).ok());
    ASSERT_TRUE(writeFileAtomic(dir / ".207.glb.tmp3189_3590663780", std::string_view("half")).ok());
    ASSERT_TRUE(writeFileAtomic(dir / ".hidden-but-mine.txt", std::string_view("keep")).ok());
    EXPECT_EQ(removeStaleTemporaries(dir), 1u);
    EXPECT_TRUE(fs::exists(dir / "done.glb"));
    EXPECT_TRUE(fs::exists(dir / ".hidden-but-mine.txt"));
    EXPECT_FALSE(fs::exists(dir / ".207.glb.tmp3189_3590663780"));
    EXPECT_EQ(removeStaleTemporaries(dir / "missing-folder"), 0u);
}
