// Settings tables, profiles and flags: profiles override defaults, flags override profiles
// whatever their order, includes, every kind of bad input is a clear error.
#include "common/settings.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>

namespace mbot::settings {
namespace {

struct Inner {
  double gain = 1.0;
  int count = 3;
};
enum class Kind { kA, kB };
struct Opts {
  double radius = 0.1;
  bool enabled = true;
  uint64_t seed = 7;
  std::string name = "x";
  Kind kind = Kind::kA;
  Inner inner;
};

Fields fields(Opts& o) {
  Fields f;
  f.num("radius", o.radius, "--radius", "m", 0.0, 1.0)
      .flag("enabled", o.enabled, "--disable", "on", true)
      .num("seed", o.seed, "--seed", "seed")
      .text("name", o.name, "--name", "name")
      .choice("kind", "--kind", "kind",
              {{"a", "b"},
               [&o] { return o.kind == Kind::kB ? "b" : "a"; },
               [&o](const std::string& s) { o.kind = s == "b" ? Kind::kB : Kind::kA; }})
      .setter(
          "--both", "sets radius and gain", [&o](double v) { o.radius = o.inner.gain = v; }, 0, 1)
      .under("inner")
      .num("gain", o.inner.gain, "--gain", "gain")
      .num("count", o.inner.count, "", "count", 1, 10);
  return f;
}

class SettingsTest : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// Parses args (after the program name) with --config and every flag, then applies.
  void run(std::vector<std::string> args) {
    cfg_.bind("sim", fields(o_));
    cfg_.add_flags(app_);
    args.insert(args.begin(), "prog");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    app_.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    cfg_.apply();
  }
  std::filesystem::path dir_ =
      std::filesystem::temp_directory_path() / ("settings_test_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  Opts o_;
  Settings cfg_;
  CLI::App app_;
};

TEST_F(SettingsTest, DefaultsStayWithoutProfileOrFlags) {
  run({});
  EXPECT_EQ(o_.radius, 0.1);
  EXPECT_TRUE(o_.enabled);
  EXPECT_EQ(o_.inner.count, 3);
}

TEST_F(SettingsTest, ProfileOverridesAndFlagsOverrideTheProfileInAnyOrder) {
  const auto p = write("p.toml",
                       "[sim]\nradius = 0.5\nkind = \"b\"\nname = \"y\"\n[sim.inner]\ngain = 2\n"
                       "count = 5\n");
  run({"--radius", "0.25", "--config", p, "--disable"});
  EXPECT_EQ(o_.radius, 0.25);     // the flag, although it came before --config
  EXPECT_EQ(o_.inner.gain, 2.0);  // an integer in TOML is a fine double
  EXPECT_EQ(o_.inner.count, 5);
  EXPECT_EQ(o_.kind, Kind::kB);
  EXPECT_EQ(o_.name, "y");
  EXPECT_FALSE(o_.enabled);
}

TEST_F(SettingsTest, IncludeIsReadFirstAndDottedKeysWork) {
  write("base.toml", "[sim]\nradius = 0.5\nseed = 9\n");
  const auto p =
      write("top.toml", "include = \"base.toml\"\n[sim]\nradius = 0.75\ninner.count = 2\n");
  run({"--config", p});
  EXPECT_EQ(o_.radius, 0.75);
  EXPECT_EQ(o_.seed, 9u);
  EXPECT_EQ(o_.inner.count, 2);
}

TEST_F(SettingsTest, TablesOfOtherComponentsAreSkipped) {
  const auto p = write("p.toml", "[slam]\nanything = 1\n[sim]\nradius = 0.5\n");
  run({"--config", p});
  EXPECT_EQ(o_.radius, 0.5);
}

TEST_F(SettingsTest, SetterFlagsFillSeveralFields) {
  run({"--both", "0.5"});
  EXPECT_EQ(o_.radius, 0.5);
  EXPECT_EQ(o_.inner.gain, 0.5);
}

TEST_F(SettingsTest, BadProfilesAreErrorsNamingFileAndKey) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c :
       {Case{"[sim]\nradus = 0.5\n", "unknown setting 'radus'"},
        Case{"[sim]\nradius = \"big\"\n", "sim.radius must be a number"},
        Case{"[sim]\ninner.count = 2.5\n", "inner.count must be an integer"},
        Case{"[sim]\nkind = \"c\"\n", "kind must be one of: a, b"},
        Case{"[simm]\nradius = 1\n", "unknown table [simm]"},
        Case{"[sim]\nradius = 2.0\n", "out of range"}, Case{"[sim\nradius = 2.0\n", "line"},
        Case{"include = \"nowhere.toml\"\n", "cannot open profile"}}) {
    Opts o;
    Settings s;
    s.bind("sim", fields(o));
    const auto p = write("bad.toml", c.text);
    try {
      s.load(p);
      s.apply();
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const SettingsError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST_F(SettingsTest, FlagsOutsideTheirBoundsAreErrorsNamingTheFlag) {
  try {
    run({"--radius", "3"});
    ADD_FAILURE() << "no error";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("--radius"), std::string::npos) << e.what();
  }
}

TEST_F(SettingsTest, ShowPrintsAProfileThatLoadsBackToTheSameSettings) {
  const auto p = write("p.toml", "[sim]\nradius = 0.3\nkind = \"b\"\n[sim.inner]\ngain = 0.1\n");
  run({"--config", p, "--seed", "11"});
  const auto shown = write("shown.toml", cfg_.show());
  Opts back;
  Settings s;
  s.bind("sim", fields(back));
  s.load(shown);
  EXPECT_EQ(back.radius, 0.3);
  EXPECT_EQ(back.kind, Kind::kB);
  EXPECT_EQ(back.inner.gain, 0.1);
  EXPECT_EQ(back.seed, 11u);
  EXPECT_EQ(back.name, "x");
}

TEST(Settings, ProfilesResolveUnderTheSourceConfigFolder) {
  EXPECT_EQ(resolve_profile("slam/sim"), std::string(MBOT_SOURCE_DIR) + "/config/slam/sim.toml");
  EXPECT_EQ(resolve_profile("no/such"), "no/such");
}

}  // namespace
}  // namespace mbot::settings
