// The database's upkeep through the real rotaryd: a backup taken while a run goes on
// and restored into an empty data directory with every row; a damaged file found at
// start (nothing written into it, the way back named); health that says the free
// space and the check; warnings for files others can read; a data directory that
// cannot be used, said as what is wrong with it.
#include <sys/stat.h>
#include <unistd.h>

#include <boost/json/serialize.hpp>

#include <fstream>
#include <random>
#include <thread>

#include "tests/integration/daemon_test.hpp"

using namespace rotary;
using namespace rotary::test;
using namespace std::chrono_literals;

namespace {

class StorageTest : public DaemonTest {
 protected:
  std::int64_t import_neutral(client::HttpClient& ops) {
    const auto id = create_gtm(ops);
    const auto r = ops.request("POST", "/api/v1/aircraft/" + std::to_string(id) + "/import?config=BWHV",
                               read_text(gtm_dir() / "rb_neutral.csv"), "text/csv");
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("datasets").at(0).at("id").as_int64();
  }
  static std::string rows(client::HttpClient& c, std::int64_t dataset) {
    const auto r = c.get("/api/v1/datasets/" + std::to_string(dataset) + "/points?format=csv");
    EXPECT_EQ(r.status, 200);
    return r.body;
  }
  int run(const std::string& cmd) {
    return std::system((cmd + " > " + (dir_->path() / "cmd.out").string() + " 2>&1").c_str());
  }
  std::string cmd_output() { return read_text(dir_->path() / "cmd.out"); }
};

}  // namespace

TEST_F(StorageTest, ABackupTakenWhileARunGoesOnRestoresIntoAnEmptyDirectory) {
  auto ops = client("operator");
  const auto dataset = import_neutral(ops);
  const auto cfg = json_of(
      ops.post_json("/api/v1/aircraft/1/configurations", R"({"name":"BWHV-run","components":["B","W","H","V"]})"));
  const auto run = ops.post_json("/api/v1/runs", R"({"configuration_id":)" + std::to_string(cfg.at("id").as_int64()) +
                                                     R"(,"matrix":{"alpha_deg":[0,20,40,60],"beta_deg":[0],)"
                                                     R"("omega_b_2v":[-0.2,0,0.2]},"revolutions":6,"pace":"fast"})");
  ASSERT_EQ(run.status, 202) << run.body;
  const auto during = dir_->path() / "during.db";
  ASSERT_EQ(this->run(std::string(ROTARYCTL_PATH) + " --data-dir " + data_.string() + " backup " + during.string()), 0)
      << cmd_output();
  // The run finishes; a second backup has it all.
  const auto run_id = json_of(run).at("id").as_int64();
  for (int i = 0; i < 600; ++i) {
    if (json_of(ops.get("/api/v1/runs/" + std::to_string(run_id))).at("state") == "completed") break;
    std::this_thread::sleep_for(100ms);
  }
  const auto after = dir_->path() / "after.db";
  ASSERT_EQ(this->run(std::string(ROTARYCTL_PATH) + " --data-dir " + data_.string() + " backup " + after.string()), 0)
      << cmd_output();
  const std::string table = rows(ops, dataset);
  const std::string run_points = ops.get("/api/v1/runs/" + std::to_string(run_id) + "/points").body;
  const std::string token = daemon_->token("operator");

  for (const auto& backup : {during, after}) {
    const auto restored = dir_->path() / ("restored-" + backup.stem().string());
    DaemonProcess restore(restored, {"--restore", backup.string()});
    ASSERT_EQ(restore.run_to_exit(), 0) << restore.output();
    DaemonProcess again(restored);
    again.start();
    client::HttpClient c(again.url());
    c.set_bearer_token(token);  // the tokens are in the database: the same ones work
    EXPECT_EQ(rows(c, dataset), table) << "every row of the import, to the digit";
    if (backup == after) {
      EXPECT_EQ(c.get("/api/v1/runs/" + std::to_string(run_id) + "/points").body, run_points);
    }
    again.signal(SIGTERM);
    EXPECT_EQ(again.wait(), 0);
  }
  // Restoring over a database is refused; so is a file that is not one.
  DaemonProcess over(data_.parent_path() / "restored-after", {"--restore", after.string()});
  EXPECT_EQ(over.run_to_exit(), 1);
  EXPECT_NE(over.output().find("restore only into an empty data directory"), std::string::npos) << over.output();
}

TEST_F(StorageTest, ADamagedDatabaseIsFoundAtStartAndNotWrittenInto) {
  auto ops = client("operator");
  import_neutral(ops);
  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0);
  const auto db = data_ / "rotary.db";
  const auto size = std::filesystem::file_size(db);
  ASSERT_GT(size, 64u * 4096u) << "big enough that its middle is data";
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    std::mt19937 rng(7);
    std::string junk(4096, '\0');
    for (auto& ch : junk) ch = static_cast<char>(rng());
    f.seekp(static_cast<std::streamoff>((size / 2) / 4096 * 4096));
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const auto before = std::filesystem::last_write_time(db);
  DaemonProcess damaged(data_);
  EXPECT_EQ(damaged.run_to_exit(), 1);
  const auto out = damaged.output();
  EXPECT_NE(out.find("is damaged"), std::string::npos) << out;
  EXPECT_NE(out.find("--restore"), std::string::npos) << "names the way back: " << out;
  EXPECT_EQ(std::filesystem::last_write_time(db), before) << "nothing was written into it";
  daemon_.reset();
}

TEST_F(StorageTest, HealthSaysTheFreeSpaceAndTheCheckAndStartWarnsOfReadableFiles) {
  auto anyone = client("");
  auto h = json_of(anyone.get("/api/v1/health"));
  EXPECT_GT(h.at("disk_free_bytes").as_int64(), 0);
  EXPECT_EQ(h.at("integrity").at("kind"), "quick_check");
  EXPECT_EQ(h.at("integrity").at("ok"), true);
  EXPECT_TRUE(h.at("database_readers").is_object());
  struct stat st {};
  ASSERT_EQ(::stat(data_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0077, 0u) << "a new data directory is its owner's alone";
  ASSERT_EQ(::stat((data_ / "rotary.db").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0077, 0u) << "so is a new database";
  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0);
  std::filesystem::permissions(data_ / "tokens.json", std::filesystem::perms(0644));
  daemon_->start();
  std::this_thread::sleep_for(1200ms);  // the file log is flushed every second
  EXPECT_NE(daemon_->output().find("can be read by other users"), std::string::npos) << daemon_->output();
  auto admin = client("admin");
  const auto check = admin.request("POST", "/api/v1/admin/check");
  ASSERT_EQ(check.status, 200) << check.body;
  EXPECT_EQ(json_of(check).at("ok"), true);
  h = json_of(client("").get("/api/v1/health"));
  EXPECT_EQ(h.at("integrity").at("kind"), "integrity_check");
}

TEST_F(StorageTest, ADataDirectoryThatCannotBeUsedIsSaidAsWhatIsWrong) {
  const auto file = dir_->path() / "a-file";
  write_text(file, "x");
  DaemonProcess not_dir(file);
  EXPECT_EQ(not_dir.run_to_exit(), 1);
  EXPECT_NE(not_dir.output().find("exists and is not a directory"), std::string::npos) << not_dir.output();
  if (::getuid() == 0) GTEST_SKIP() << "root may write into any directory: the not-writable case cannot be shown";
  const auto locked = dir_->path() / "locked";
  std::filesystem::create_directory(locked);
  std::filesystem::permissions(locked, std::filesystem::perms(0500));
  DaemonProcess ro(locked);
  EXPECT_EQ(ro.run_to_exit(), 1);
  EXPECT_NE(ro.output().find("is not writable by this user"), std::string::npos) << ro.output();
  std::filesystem::permissions(locked, std::filesystem::perms(0700));
}

TEST_F(StorageTest, ARunWhoseRawDataWouldNotFitIsRefusedBeforeItIsQueued) {
  auto ops = client("operator");
  const auto aircraft = create_gtm(ops);
  const auto cfg = json_of(ops.post_json("/api/v1/aircraft/" + std::to_string(aircraft) + "/configurations",
                                         R"({"name":"BWHV","components":["B","W","H","V"]})"));
  // A thousand revolutions at Ω̄ = 0.01 (the arm at about 0.2 rad/s) sampled at 50 kHz:
  // some 40 GB a point, 80 points — beyond any disk a test runs on.
  const auto r = ops.post_json("/api/v1/runs", R"({"configuration_id":)" + std::to_string(cfg.at("id").as_int64()) +
                                                   R"(,"matrix":{"alpha_deg":[0,10,20,30,40,50,60,70],"beta_deg":[0],)"
                                                   R"("omega_b_2v":[0.01,0.02,0.03,0.04,0.05,-0.01,-0.02,-0.03,-0.04,)"
                                                   R"(-0.05]},"revolutions":1000,"sample_rate_hz":50000})");
  expect_problem(r, 507);
  EXPECT_NE(r.body.find("would not fit"), std::string::npos) << r.body;
  EXPECT_EQ(json_of(ops.get("/api/v1/runs")).at("runs").as_array().size(), 0u) << "nothing was queued";
}
