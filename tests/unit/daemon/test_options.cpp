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
