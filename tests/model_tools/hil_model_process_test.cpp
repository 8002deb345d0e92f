// The hil-model executable itself, run as a process, its --json parsed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

TEST(HilModelProcess, ResponseReproducesSeed002Motor2PeakAndWritesCsv) {
  // Seed 002 Fig. 17: psi after a unit impulse at the plant input, eq. 57-58 with the Table 5
  // motor, the paper's continuous PID (the defaults): 0.125 rad (paper: 0.12).
  const auto csv = std::filesystem::temp_directory_path() / "hil_model_response_test.csv";
  const std::string robot = "response --plant two_wheeled_robot --plant-config " +
                            std::string(HIL_SOURCE_DIR) +
                            "/config/plants/two_wheeled_robot_paper_motor2.toml"
                            " --states theta_rad,psi_rad,theta_dot_rad_s,psi_dot_rad_s"
                            " --same-duty --output psi_rad --input-scale 8.4 --duration 1";
  const auto r = run(robot + " --csv " + csv.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["peak"].get<double>(), 0.125, 0.0005) << r.out;
  EXPECT_EQ(j["stability"], "stable");
  EXPECT_GT(j["settling_time_s"].get<double>(), j["peak_time_s"].get<double>());
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "time_s,psi_rad");
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, j["samples"].get<std::size_t>());
  std::filesystem::remove(csv);
  // The same loop sampled at 10 ms (eq. 71, output at the sample instant) is unstable.
  const auto d = run(robot + " --ts 0.01 --json");
  ASSERT_EQ(d.status, 0) << d.out;
  const auto dj = nlohmann::json::parse(d.out);
  EXPECT_EQ(dj["stability"], "unstable");
  EXPECT_TRUE(dj["settling_time_s"].is_null());
  // The paper's printed eq. 66 plant as --num/--den: 0.649 rad (Fig. 15).
  const auto e = run("response --num 339.2,0 --den 1,220.8,-390.8,-19250 --json");
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NEAR(nlohmann::json::parse(e.out)["peak"].get<double>(), 0.649, 0.0005) << e.out;
}

TEST(HilModelProcess, ResponseRefusesBadNumbersNamingTheOption) {
  const std::string tf = "response --num 1 --den 1,1 ";
  const auto n = run(tf + "--duration nan");
  EXPECT_EQ(n.status, 2);
  EXPECT_NE(n.out.find("--duration: 'nan' is not a number of seconds in (0, 1000000]"),
            std::string::npos)
      << n.out;
  const auto k = run(tf + "--kd inf");
  EXPECT_EQ(k.status, 2);
  EXPECT_NE(k.out.find("--kd: 'inf' is not a number in"), std::string::npos) << k.out;
  const auto b = run(tf + "--settle-band 0");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("--settle-band: '0' is not a number in (0, 0.5]"), std::string::npos)
      << b.out;
  const auto o = run(tf + "--open-loop --ts 0.01");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("--ts: an open loop has no controller"), std::string::npos) << o.out;
}

}  // namespace

// hil-model identify on a CSV written here: a first-order lag 1/(tau s + 1) sampled through a
// ZOH, y[t] = a y[t-1] + (1 - a) u[t-1] with a = exp(-T/tau), and an input switching at random.
// The ARX111 must be exact, and its continuous equivalent the lag itself.
std::string write_lag_csv(const std::string& name, double tau_s, double ts_s) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream out(path);
  out << "# a comment line, skipped\ntime_s,duty,x_m\n";
  const double a = std::exp(-ts_s / tau_s);
  double y = 0.0, u_prev = 0.0;
  unsigned state = 12345;
  for (int t = 0; t < 600; ++t) {
    y = a * y + (1.0 - a) * u_prev;
    state = state * 1103515245u + 12345u;
    const double u = (state >> 16) % 2 == 0 ? -1.0 : 1.0;
    out << t * ts_s << "," << u << "," << y << "\n";
    u_prev = u;
  }
  return path.string();
}

TEST(HilModelProcess, IdentifyRecoversASampledFirstOrderLagAndItsContinuousForm) {
  const std::string csv = write_lag_csv("hil_identify_lag.csv", 0.05, 0.01);
  const auto r = run("identify --data " + csv +
                     " --input duty --output x_m --time time_s --na 1 --nb 1 --nk 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& m = j["models"][0];
  EXPECT_EQ(m["structure"], "arx111");
  EXPECT_NEAR(j["data"]["sample_time_s"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(m["A"][1].get<double>(), -std::exp(-0.2), 1e-5);
  EXPECT_NEAR(m["B"][1].get<double>(), 1.0 - std::exp(-0.2), 1e-5);
  EXPECT_EQ(m["B"][0].get<double>(), 0.0);  // nk = 1 leading zero, MATLAB's convention
  ASSERT_TRUE(m["continuous_tf"]["defined"].get<bool>()) << m["continuous_tf"].dump();
  const auto& c = m["continuous_tf"];
  EXPECT_NEAR(c["poles"][0]["re"].get<double>(), -20.0, 1e-2);  // -1/tau
  EXPECT_NEAR(c["num"].back().get<double>() / c["den"].back().get<double>(), 1.0, 1e-4);
  EXPECT_GT(m["validation"]["fit_simulation_percent"].get<double>(), 99.9);
}

TEST(HilModelProcess, IdentifyRefusesBadDataNamingFileLineAndColumn) {
  const std::string csv = write_lag_csv("hil_identify_bad.csv", 0.05, 0.01);
  const auto nan_path = std::filesystem::temp_directory_path() / "hil_identify_nan.csv";
  {
    std::ifstream in(csv);
    std::ofstream out(nan_path);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) out << (n == 10 ? "0.08,1,nan" : line) << "\n";
  }
  auto r = run("identify --data " + nan_path.string() + " --input duty --output x_m --time time_s");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("hil_identify_nan.csv:10: column x_m: nan: not finite"), std::string::npos)
      << r.out;
  r = run("identify --data " + csv + " --input duty --output speed --time time_s");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no column 'speed'; the header has time_s, duty, x_m"), std::string::npos)
      << r.out;
  r = run("identify --data " + csv + " --input x_m --output x_m --ts inf");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--ts"), std::string::npos) << r.out;
  r = run("identify --data " + csv + " --input time_s --output x_m --ts 0.01 --na 9:2");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--na 9:2: the range is empty"), std::string::npos) << r.out;
  const auto constant = std::filesystem::temp_directory_path() / "hil_identify_constant.csv";
  {
    std::ofstream out(constant);
    out << "u,y\n";
    for (int t = 0; t < 100; ++t) out << "0.5," << t % 7 << "\n";
  }
  r = run("identify --data " + constant.string() + " --input u --output y --ts 0.01");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("the input u is constant"), std::string::npos) << r.out;
  r = run("identify --data /nonexistent/x.csv --input u --output y --ts 0.01");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/x.csv: cannot open"), std::string::npos) << r.out;
}
