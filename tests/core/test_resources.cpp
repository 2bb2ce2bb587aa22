// Embedded resources win over stray files of the same name in the current folder
// (issue 14): a run never changes because of where the user stands.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

namespace fs = std::filesystem;

class InFolder {
 public:
  explicit InFolder(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~InFolder() { fs::current_path(old_); }

 private:
  fs::path old_;
};

TEST(Resources, EmbeddedNameWinsOverAStrayFileInTheCurrentFolder) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "rigs");
  std::ofstream(dir.path() / "rigs" / "chapter2007.yaml") << "stray: true\n";
  InFolder here(dir.path());
  const Value embedded = LoadDocument("rigs/chapter2007.yaml");
  EXPECT_FALSE(embedded.Has("stray"));
  EXPECT_EQ(embedded, ParseYaml(*EmbeddedResource("rigs/chapter2007.yaml")));
  // Written as a path, the file is what the user asked for.
  EXPECT_TRUE(LoadDocument("./rigs/chapter2007.yaml").Has("stray"));
  EXPECT_TRUE(LoadDocument((dir.path() / "rigs" / "chapter2007.yaml").string()).Has("stray"));
}

TEST(Resources, ExplicitPaths) {
  EXPECT_TRUE(IsExplicitPath("/a/b.yaml"));
  EXPECT_TRUE(IsExplicitPath("./b.yaml"));
  EXPECT_TRUE(IsExplicitPath("../b.yaml"));
  EXPECT_FALSE(IsExplicitPath("rigs/chapter2007.yaml"));
  EXPECT_FALSE(IsExplicitPath("valve"));
  EXPECT_FALSE(IsExplicitPath(""));
}

}  // namespace
}  // namespace vgrasp
