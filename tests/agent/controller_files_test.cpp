// --controllers DIR at start-up: the three files, read with the controller readers' 1 MiB bound
// (issue 14: the agent read them whole, whatever their size).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "agent_process.h"
#include "runtime/controller_files.h"

namespace vireo::runtime {
namespace {

namespace fs = std::filesystem;

void copy_defaults(const fs::path& to) {
  for (const char* name : {"pan.json", "tilt.json", "heading.json"}) {
    fs::copy_file(fs::path(VIREO_CONTROLLERS_DIR) / name, to / name);
  }
}

TEST(ControllerFiles, TheDefaultsLoad) {
  auto set = load_controllers(VIREO_CONTROLLERS_DIR);
  ASSERT_TRUE(set.ok()) << set.error();
}

TEST(ControllerFiles, AFileOverOneMiBIsRefusedWithoutReadingItAll) {
  testing::TempDir dir;
  copy_defaults(dir.path());
  // A valid controller padded with spaces to one byte over the bound.
  const fs::path pan = dir / "pan.json";
  const std::uintmax_t size = fs::file_size(pan);
  std::ofstream(pan, std::ios::app) << std::string((1u << 20) + 1 - size, ' ');
  auto set = load_controllers(dir.path());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.error(),
            pan.string() + ": more than 1048576 bytes: a controller file is at most 1 MiB");
  // At the bound it reads (the padding is JSON whitespace).
  fs::resize_file(pan, 1u << 20);
  auto at_bound = load_controllers(dir.path());
  EXPECT_TRUE(at_bound.ok()) << at_bound.error();
}

TEST(ControllerFiles, MissingAndUnreadableFilesAreNamed) {
  testing::TempDir dir;
  copy_defaults(dir.path());
  fs::remove(dir / "tilt.json");
  fs::remove(dir / "heading.json");
  fs::create_directory(dir / "heading.json");  // a folder where the file should be
  auto set = load_controllers(dir.path());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.error(), (dir / "tilt.json").string() + ": cannot read; " +
                             (dir / "heading.json").string() + ": cannot read");
}

}  // namespace
}  // namespace vireo::runtime
