// Replays every file of the cloud readers' fuzz corpora (fuzz/corpus/{detect,pcd,ply,xyz}: the seeds, and the inputs that once
// crashed a fuzzer, kept there as regress-* files) through every reader: each must either
// read a finite cloud or throw a one-line FormatError naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "slicer/cloud/read_cloud.h"
#include "core/format_error.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryFileReadsOrFailsCleanlyInEveryReader) {
  const fs::path root = fs::path(CLOUDRP_SOURCE_DIR) / "fuzz" / "corpus";
  ASSERT_TRUE(fs::is_directory(root)) << root;
  int files = 0, read_ok = 0;
  // The cloud readers' corpora (the other parsers' seeds live beside them).
  for (const char* dir : {"detect", "pcd", "ply", "xyz"})
  for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    for (CloudFormat f : {CloudFormat::automatic, CloudFormat::ply, CloudFormat::pcd,
                          CloudFormat::xyz, CloudFormat::csv}) {
      try {
        const PointCloud c = read_cloud(entry.path(), f);
        EXPECT_GT(c.size(), 0);
        EXPECT_TRUE(c.points.allFinite()) << entry.path();
        read_ok += f == CloudFormat::automatic;
      } catch (const FormatError& e) {
        EXPECT_THAT(e.what(), ::testing::StartsWith(entry.path().string() + ": "));
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        // The seeds are valid files: detection must read them (regression inputs, named
        // regress-*, are the bad ones a fuzzer found).
        EXPECT_FALSE(f == CloudFormat::automatic &&
                     entry.path().filename().string().rfind("regress-", 0) != 0)
            << "seed " << entry.path() << " did not read: " << e.what();
      }
    }
  }
  EXPECT_GE(files, 15);
  EXPECT_GE(read_ok, 15);
}

}  // namespace
}  // namespace cloudrp
