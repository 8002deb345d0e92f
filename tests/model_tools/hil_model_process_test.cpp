// The hil-model executable itself, run as a process, its --json parsed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Run {
  int status;  // the exit code (128 + signal when killed)
  std::string out;
};

Run run(const std::string& args) {
  const std::string cmd = std::string(HIL_MODEL_EXE) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), static_cast<int>(buf.size()), pipe.get()) != nullptr)
    out += buf.data();
  const int wait_status = pclose(pipe.release());
  const int status = WIFEXITED(wait_status)     ? WEXITSTATUS(wait_status)
                     : WIFSIGNALED(wait_status) ? 128 + WTERMSIG(wait_status)
                                                : -1;
  return {status, out};
}

TEST(HilModelProcess, LqrOnThePublishedMatrices) {
  const auto r =
      run("lqr --A \"0,1,0;41.5995,-0.0792,7.1793;0,0,-66.8094\" --B \"0;-47.3114;440.2752\" "
          "--ts 0.005 --q 100,1,1 --r 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const double phi[3][3] = {{1.0005, 0.0050, 0.0001}, {0.2080, 1.0001, 0.0305}, {0, 0, 0.7160}};
  const double gamma[3] = {-0.0005, -0.2011, 1.8714};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["Phi"][i][k].get<double>(), phi[i][k], 0.5e-4);
    EXPECT_NEAR(j["Gamma"][i][0].get<double>(), gamma[i], 0.5e-4);
  }
  const double published[3] = {-55.4067, -8.5226, -0.5919};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["K"][0][i].get<double>() / published[i], 1.0, 1e-3) << r.out;
  }
}

TEST(HilModelProcess, C2dOfTheBytronicsPendulum) {
  const auto r = run("c2d --num 1 --den -0.0264,0,1 --ts 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["tf"]["num"][0].get<double>(), -0.001895, 0.5e-6);
  EXPECT_NEAR(j["tf"]["num"][1].get<double>(), -0.001895, 0.5e-6);
}

TEST(HilModelProcess, TfOfTheRobotPresetAndLinearize) {
  const std::string preset =
      std::string(HIL_SOURCE_DIR) + "/config/plants/two_wheeled_robot_paper.toml";
  const auto r = run("tf --plant two_wheeled_robot --plant-config " + preset +
                     " --states theta_rad,psi_rad,theta_dot_rad_s,psi_dot_rad_s --same-duty"
                     " --output psi_rad --input-scale 8.4 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // The paper's two simplifications on: our model gives the paper's eq. 57-58 result.
  EXPECT_NEAR(j["tf"]["num"][0].get<double>() / 188.55, 1.0, 1e-3);
  EXPECT_NEAR(j["tf"]["den"][3].get<double>() / -10716.8, 1.0, 1e-3);
  const auto l = run("linearize --plant rwp --plant-config " + std::string(HIL_SOURCE_DIR) +
                     "/config/plants/rwp_paper_simplified.toml --states 0,1,3 --json");
  ASSERT_EQ(l.status, 0) << l.out;
  const auto lj = nlohmann::json::parse(l.out);
  EXPECT_NEAR(lj["A"][1][0].get<double>(), 41.5995, 1e-4);
  EXPECT_NEAR(lj["A"][2][2].get<double>(), -51.2101, 1e-4);
}

TEST(HilModelProcess, SimPrintsSimulatedSecondsPerWallSecond) {
  const auto r = run("sim --plant rwp --plant-config " + std::string(HIL_SOURCE_DIR) +
                     "/config/plants/rwp.toml --duration 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"].get<int>(), 10000);
  EXPECT_GT(j["sim_seconds_per_wall_second"].get<double>(), 0.0);
}

TEST(HilModelProcess, BadInputNamesTheOption) {
  const auto r = run("lqr --A \"0,1;x,0\" --B \"0;1\" --ts 0.01");
  EXPECT_EQ(r.status, 2);  // usage (README, exit codes)
  EXPECT_NE(r.out.find("--A"), std::string::npos) << r.out;
  const auto q = run("lqr --A \"0,1;1,0\" --B \"0;1\" --ts 0.01 --q 1,2,3");
  EXPECT_EQ(q.status, 2);
  EXPECT_NE(q.out.find("--q has 3 entries; allowed exactly 2"), std::string::npos) << q.out;
  // Issue 15: B / 0 printed inf and nan (null in the JSON) and exited 0.
  const auto z = run("linearize --plant rwp --input-scale 0 --json");
  EXPECT_EQ(z.status, 2);
  EXPECT_NE(z.out.find("--input-scale: '0' is not a number in (0, inf)"), std::string::npos)
      << z.out;
}

TEST(HilModelProcess, DeprecatedPresetOptionStillWorksWithANote) {
  const auto r = run("sim --plant cart_pendulum --preset " + std::string(HIL_SOURCE_DIR) +
                     "/config/plants/cart_pendulum.toml --duration 0.5");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("--preset is deprecated; use --plant-config"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CartPendulumController on cart_pendulum"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max |pendulum angle from upright|"), std::string::npos) << r.out;
}

TEST(HilModelProcess, UnknownPlantIsRefusedListingTheRegistryNames) {
  const auto r = run("sim --plant cart_pole --plant-config x.toml");
  EXPECT_EQ(r.status, 2);  // usage (README, exit codes)
  EXPECT_NE(r.out.find("rwp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("two_wheeled_robot"), std::string::npos) << r.out;
}

}  // namespace
