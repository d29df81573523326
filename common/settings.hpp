// Settings: every options struct lists its fields once (TOML key, command-line flag, meaning,
// bounds) in a Fields table, and everything that reads, checks or prints settings walks that
// table: configuration profiles (config/<component>/*.toml, read with toml++), command-line flags
// (CLI11), bounds checks and `./mbot config show`. The default of a setting lives only in its
// options struct; a profile overrides a handful of fields; a flag overrides the profile.
//
// Profile files (TOML):
//   include = "sim.toml"        # optional: another profile (path relative to this file), read
//   first [slam]                      # one table per component ("slam", "controller",
//   "exploration", ...) resolution = 0.025 [slam.matcher]              # nested options are
//   sub-tables (or dotted keys: matcher.prior_xy) prior_xy = 0.002
// A key the component does not have, a value of the wrong type, an unknown component table or an
// unreadable file is a SettingsError naming the file and the key. Tables of components a program
// does not use are skipped, so one robot profile can serve several processes.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace CLI {
class App;
}

namespace mbot::settings {

struct SettingsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A setting whose value is one of a few names (an enum).
struct Choice {
  std::vector<std::string> names;
  std::function<std::string()> get;
  std::function<void(const std::string&)> set;
};
/// A setting with a setter only (a flag that fills several fields, such as --map-size).
struct Setter {
  std::function<void(double)> set;
};

struct Field {
  std::string key;   ///< TOML key within the component's table; dotted for sub-options
  std::string flag;  ///< command-line flag ("--prior-xy"); empty: profiles only
  std::string doc;   ///< meaning and unit
  std::variant<double*, float*, int*, bool*, uint64_t*, std::string*, Choice, Setter> ref;
  double lo = -HUGE_VAL, hi = HUGE_VAL;  ///< inclusive bounds (numbers)
  bool negated_flag = false;             ///< bool set false by its flag (--no-scan-matching)
};

/// The settings table of one options struct: references into it, so it must not outlive it.
class Fields {
 public:
  Fields& num(const std::string& key, double& v, const std::string& flag, const std::string& doc,
              double lo = -HUGE_VAL, double hi = HUGE_VAL);
  Fields& num(const std::string& key, float& v, const std::string& flag, const std::string& doc,
              double lo = -HUGE_VAL, double hi = HUGE_VAL);
  Fields& num(const std::string& key, int& v, const std::string& flag, const std::string& doc,
              double lo = -HUGE_VAL, double hi = HUGE_VAL);
  Fields& num(const std::string& key, uint64_t& v, const std::string& flag, const std::string& doc);
  Fields& text(const std::string& key, std::string& v, const std::string& flag,
               const std::string& doc);
  /// A bool; its flag sets it to true, or to false with negated = true.
  Fields& flag(const std::string& key, bool& v, const std::string& flag, const std::string& doc,
               bool negated = false);
  Fields& choice(const std::string& key, const std::string& flag, const std::string& doc, Choice c);
  /// A command-line flag without a profile key that sets derived fields (e.g. --map-size).
  Fields& setter(const std::string& flag, const std::string& doc, std::function<void(double)> f,
                 double lo = -HUGE_VAL, double hi = HUGE_VAL);
  /// Fields added from now on are sub-options under prefix (keys prefix.key; "" = top level).
  Fields& under(const std::string& prefix);
  /// Adds one field as it is.
  Fields& add(Field f);
  /// Adds a sub-options table: its keys become prefix.key.
  Fields& nest(const std::string& prefix, const Fields& sub);
  /// Removes the command-line flag of a field (a program that sets it itself).
  Fields& without_flag(const std::string& key);
  /// Keeps the flags of these fields only (a program that reads a few of a component's settings).
  Fields& only_flags(const std::vector<std::string>& keys);

  const std::vector<Field>& list() const { return fields_; }
  const Field* find(const std::string& key) const;
  /// SettingsError for the first number outside its bounds (named by key and flag).
  void check_bounds(const std::string& component) const;

 private:
  Fields& push(Field f);
  std::vector<Field> fields_;
  std::string prefix_;
};

/// The settings of one program: its components' tables, the profiles named by --config, and the
/// flags. Use: bind the components, add_flags(app), parse, then apply() (profiles, then flags).
/// The flags' callbacks refer to this object: it must not move after add_flags.
class Settings {
 public:
  /// component: its table name in profiles ("slam"); fields: its table.
  void bind(const std::string& component, Fields fields);
  /// Registers --config FILE (repeatable, applied in order) and every field's flag on app. Flag
  /// values are held until apply(), so that they override the profiles whatever the order.
  void add_flags(CLI::App& app);
  /// Reads one profile into the bound components (see the file comment).
  void load(const std::string& path);
  /// After parsing: loads the --config profiles (or the default profiles when none was given),
  /// then applies the flags given, then checks every bound.
  void apply(const std::vector<std::string>& default_profiles = {});
  void apply(const std::string& default_profile) {
    apply(std::vector<std::string>{default_profile});
  }
  /// The bound components' names, in order.
  std::vector<std::string> components() const;
  /// The effective settings as a TOML profile, each value with its flag and meaning.
  std::string show() const;

 private:
  struct Bound {
    std::string component;
    Fields fields;
  };
  void load_file(const std::string& path, int depth);
  std::vector<Bound> bound_;
  std::vector<std::string> config_paths_, loaded_;
  std::vector<std::function<void()>> pending_;  ///< the flags given, applied after the profiles
};

/// A profile's file: `name` itself when it exists, else config/NAME or config/NAME.toml under
/// the source tree ("slam/sim" -> config/slam/sim.toml).
std::string resolve_profile(const std::string& name);

/// The component tables that profiles may hold (an unknown one is an error, a typo).
const std::vector<std::string>& known_components();
bool is_known_component(const std::string& name);

}  // namespace mbot::settings
