#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "server/daemon/options.hpp"

using namespace rotary::daemon;

namespace {

ParsedCommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "rotaryd");
  return parse_command_line(static_cast<int>(args.size()), args.data());
}

}  // namespace

TEST(Options, Defaults) {
  const auto p = parse({});
  ASSERT_TRUE(p.options);
  EXPECT_EQ(p.options->data_dir, "./var");
  EXPECT_EQ(p.options->http.address, "127.0.0.1");
  EXPECT_EQ(p.options->http.port, 8080);
  EXPECT_EQ(p.options->acquisition.port, 9090);
  EXPECT_EQ(p.options->log_level, "info");
}

TEST(Options, EndpointsAndErrors) {
  auto p = parse({"--http", "0.0.0.0:0", "--acquisition", "[::1]:9100", "--log-level", "debug"});
  ASSERT_TRUE(p.options) << p.message;
  EXPECT_EQ(p.options->http.address, "0.0.0.0");
  EXPECT_EQ(p.options->http.port, 0);
  EXPECT_EQ(p.options->acquisition.address, "::1");
  EXPECT_EQ(p.options->acquisition.port, 9100);
  p = parse({"--http", "8080"});
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.message.find("--http"), std::string::npos);
  p = parse({"--http", "127.0.0.1:70000"});
  EXPECT_FALSE(p.options);
  p = parse({"--log-level", "loud"});
  EXPECT_FALSE(p.options);
  EXPECT_NE(p.message.find("loud"), std::string::npos);
  p = parse({"--no-such-flag"});
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.exit_code, 2);
}

TEST(Options, ConfigFileUsesTheSameKeysAndTheCommandLineWins) {
  const auto path = std::filesystem::temp_directory_path() / ("rotaryd-test-" + std::to_string(::getpid()) + ".conf");
  {
    std::ofstream f(path);
    f << "# test config\ndata-dir = /tmp/from-file\nhttp = 127.0.0.1:9999\nlog-level = warn\n";
  }
  const std::string path_text = path.string();
  const auto p = parse({"--config", path_text.c_str(), "--http", "127.0.0.1:1234"});
  std::filesystem::remove(path);
  ASSERT_TRUE(p.options) << p.message;
  EXPECT_EQ(p.options->data_dir, "/tmp/from-file");
  EXPECT_EQ(p.options->http.port, 1234);
  EXPECT_EQ(p.options->log_level, "warn");
  EXPECT_FALSE(parse({"--config", "/nonexistent/rotaryd.conf"}).options);
}

TEST(Options, HelpAndVersionExitZero) {
  auto p = parse({"--help"});
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_NE(p.message.find("--data-dir"), std::string::npos);
  p = parse({"--version"});
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_NE(p.message.find("rotaryd"), std::string::npos);
}

TEST(Options, TheRigPortsBoundsAndTheExportLimit) {
  auto p = parse({"--max-rigs", "8", "--rig-hello-timeout-ms", "2000", "--rig-min-rate-bytes-s", "4096",
                  "--rig-max-point-mib", "16", "--rig-max-open-points-mib", "64", "--max-exports", "2"});
  ASSERT_TRUE(p.options) << p.message;
  EXPECT_EQ(p.options->max_rigs, 8);
  EXPECT_EQ(p.options->rig_hello_timeout_ms, 2000);
  EXPECT_EQ(p.options->rig_min_rate_bytes_s, 4096);
  EXPECT_EQ(p.options->rig_max_point_mib, 16);
  EXPECT_EQ(p.options->rig_max_open_points_mib, 64);
  EXPECT_EQ(p.options->max_exports, 2);
  for (std::vector<const char*> bad : {std::vector<const char*>{"--max-rigs", "0"},
                                       {"--rig-hello-timeout-ms", "10"},
                                       {"--rig-max-point-mib", "128", "--rig-max-open-points-mib", "64"},
                                       {"--max-exports", "0"}}) {
    const auto q = parse(bad);
    EXPECT_FALSE(q.options) << bad[0];
    EXPECT_NE(q.message.find(bad[0]), std::string::npos) << q.message;
  }
  p = parse({"--restore", "backup.db"});
  ASSERT_TRUE(p.options) << p.message;
  EXPECT_EQ(p.options->restore, "backup.db");
}
