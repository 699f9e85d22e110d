// The server serves files under its roots only (resolve_static_path).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cpwalk/serve/server.hpp"

using namespace cpwalk::serve;
namespace fs = std::filesystem;

TEST(serve_static, NoPathOutsideTheRoot) {
  const fs::path root = fs::temp_directory_path() / "cpwalk_serve_static_test";
  fs::remove_all(root);
  fs::create_directories(root / "sub");
  std::ofstream(root / "index.html") << "<html>";
  std::ofstream(root / "sub" / "a.js") << "x";
  std::ofstream(root.string() + "-secret.txt") << "secret";
  fs::create_symlink("/etc/passwd", root / "passwd");
  const std::string r = root.string();
  EXPECT_EQ(resolve_static_path(r, "/"), fs::canonical(root / "index.html").string());
  EXPECT_EQ(resolve_static_path(r, "/sub/a.js?v=1"), fs::canonical(root / "sub/a.js").string());
  for (const char* bad :
       {"/../etc/passwd", "/sub/../../etc/passwd", "/%2e%2e/etc/passwd", "/passwd", "//etc/passwd",
        "/sub/", "/missing.js", "/.hidden", "/../cpwalk_serve_static_test-secret.txt", "relative",
        "", "/sub\\a.js", "/a\0b"})
    EXPECT_EQ(resolve_static_path(r, bad), "") << bad;
  fs::remove_all(root);
  fs::remove(root.string() + "-secret.txt");
}
