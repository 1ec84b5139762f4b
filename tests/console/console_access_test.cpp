// Who may talk to the console: loopback only by default; any other address needs
// --token-file, and then every request without the token gets 401; one console per
// state directory.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

TEST(ConsoleAccess, AnAddressBeyondLoopbackNeedsATokenFile) {
  TempDir dir("console-access");
  const auto r = cloudrp::testing::run_cloudrp(
      {"serve", "--machines", kProfiles.string(), "--state-dir", (dir.path / "state").string(), "--bind", "0.0.0.0:0"},
      dir.path);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--token-file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path / "state" / "console.sqlite"));
}

TEST(ConsoleAccess, WithATokenEveryRequestWithoutItIsRefused) {
  TempDir dir("console-access");
  const fs::path token_file = dir.path / "token";
  std::ofstream(token_file) << "0123456789abcdef-secret\n";
  Server s(dir.path / "state", 20, {"--bind", "127.0.0.1:0", "--token-file", token_file.string()});
  ASSERT_TRUE(s.ready()) << s.err();
  EXPECT_EQ(s.get("/api/machines").status, 401);
  EXPECT_EQ(s.client().Get("/")->status, 401);
  EXPECT_EQ(s.upload("a.cli", cli_job(2, 0.1), "sim-variable").status, 401);
  EXPECT_TRUE(fs::is_empty(s.state() / "uploads"));
  EXPECT_EQ(s.get("/api/machines?token=wrong").status, 401);
  s.set_token("wrong");
  EXPECT_EQ(s.get("/api/machines").status, 401);
  s.set_token("0123456789abcdef-secret");
  EXPECT_EQ(s.get("/api/machines").status, 200);
  s.set_token("");
  EXPECT_EQ(s.get("/api/machines?token=0123456789abcdef-secret").status, 200);  // the page's EventSource
}

TEST(ConsoleAccess, OneConsolePerStateDirectory) {
  TempDir dir("console-access");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  const auto r = cloudrp::testing::run_cloudrp(
      {"serve", "--machines", kProfiles.string(), "--state-dir", (dir.path / "state").string(), "--bind", "127.0.0.1:0"},
      dir.path);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("in use by process"), std::string::npos) << r.err;
  EXPECT_EQ(s.get("/api/machines").status, 200);
}

}  // namespace
}  // namespace cloudrp::console::testing
