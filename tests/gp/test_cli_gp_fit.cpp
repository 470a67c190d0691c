// End-to-end: what `maxinfo gp` does with data of any scale, a fit that ends on a bound of its
// search box, and columns beyond what a fit can scale.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "../cli/cli_helpers.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

nlohmann::json summary_of(const fs::path& run) {
  return nlohmann::json::parse(read_file(run / "summary.json"));
}

// x, y = scale · (sin(3x) + 0.3x + noise), noise uniform in ±0.2: 40 points on [0, 4].
void write_scaled(const fs::path& file, double scale) {
  std::ofstream f(file);
  f.precision(17);
  f << "x,y\n";
  std::mt19937 gen(5);  // a fixed stream: the same numbers everywhere
  for (int i = 0; i < 40; ++i) {
    const double x = 0.1 * i, noise = 0.4 * (static_cast<double>(gen()) / 4294967296.0 - 0.5);
    f << x << "," << scale * (std::sin(3 * x) + 0.3 * x + noise) << "\n";
  }
}

// y of amplitude 1000 fits: the fit is on standardised y, so the lengthscale is that of the
// unscaled data and the outputscale and noise 10^6 times theirs (it once stopped at the box's
// outputscale 1e4 and reported success).
TEST(CliGpFit, DataOfAmplitudeAThousandFitsLikeTheUnscaledData) {
  TempDir dir("gp-scale");
  write_scaled(dir.path() / "one.csv", 1.0);
  write_scaled(dir.path() / "big.csv", 1000.0);
  for (const char* name : {"one", "big"}) {
    const CommandOutput r =
        run_maxinfo("gp --quiet --kernel matern52 --data " + dir.str(std::string(name) + ".csv") +
                    " --out " + dir.str(std::string("run-") + name));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("warning"))) << name;
  }
  const nlohmann::json a = summary_of(dir.path() / "run-one"),
                       b = summary_of(dir.path() / "run-big");
  EXPECT_TRUE(b["fit"]["at_bounds"].empty()) << b["fit"]["at_bounds"].dump();
  const double la = a["lengthscales"][0], lb = b["lengthscales"][0];
  EXPECT_NEAR(lb, la, 1e-4 * la);
  const double sa = a["outputscale"], sb = b["outputscale"];
  EXPECT_NEAR(sb / sa, 1e6, 1e-4 * 1e6);
  EXPECT_GT(sb, 1e4);  // beyond the natural-unit box the fit once stopped at
  const double na = a["noise_variance"], nb = b["noise_variance"];
  EXPECT_NEAR(nb / na, 1e6, 1e-4 * 1e6);
}

// A fit that ends on a bound of its box says so, on stderr and in summary.json; noise-free data
// (noise at its lower bound) fits rather than failing at every start.
TEST(CliGpFit, AFitEndingOnABoundWarnsAndListsIt) {
  TempDir dir("gp-bound");
  const CommandOutput r =
      run_maxinfo("gp --quiet --set synthetic.noise_sd=0 --out " + dir.str("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: the fit ended on a bound of its search box"));
  EXPECT_THAT(r.output, HasSubstr("noise_variance = "));
  const nlohmann::json s = summary_of(dir.path() / "run");
  ASSERT_EQ(s["fit"]["at_bounds"].size(), 1u) << s["fit"].dump();
  EXPECT_EQ(s["fit"]["at_bounds"][0]["parameter"], "noise_variance");
  EXPECT_EQ(s["fit"]["at_bounds"][0]["side"], "lower");
  EXPECT_LT(static_cast<double>(s["rmse_at_data"]), 1e-3);
  // the default noisy data fits inside the box: no warning, an empty list
  const CommandOutput d = run_maxinfo("gp --quiet --out " + dir.str("default"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_THAT(d.output, ::testing::Not(HasSubstr("warning")));
  EXPECT_TRUE(summary_of(dir.path() / "default")["fit"]["at_bounds"].empty());
}

// Columns a fit cannot scale are refused up front by name (y near 1e180 once blamed "kernel
// outputscale"), with exit 2 and no folder.
TEST(CliGpFit, ColumnsBeyondADoublesScaleAreRefusedByName) {
  TempDir dir("gp-huge");
  write_scaled(dir.path() / "huge.csv", 1e180);
  {
    std::ofstream f(dir.path() / "wide.csv");
    f << "x,y\n-1e308,1\n0,2\n1e308,3\n";
  }
  struct Case {
    std::string file, message;
  };
  for (const Case& c :
       {Case{"huge.csv", "column 'y' of '" + dir.str("huge.csv") + "': its standard deviation is"},
        Case{"wide.csv",
             "column 'x' of '" + dir.str("wide.csv") +
                 "': its values span from -1e+308 to 1e+308, beyond a double's range"}}) {
    const CommandOutput r =
        run_maxinfo("gp --quiet --data " + dir.str(c.file) + " --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.file;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("outputscale must"))) << c.file;
    EXPECT_FALSE(fs::exists(dir.path() / "x")) << c.file;
  }
}

}  // namespace
}  // namespace maxinfo::testing
