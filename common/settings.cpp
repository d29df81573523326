// Settings tables, profiles and flags (see settings.hpp).
#include "common/settings.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <memory>

namespace mbot::settings {

namespace {

std::string flag_part(const Field& f) { return f.flag.empty() ? "" : " (" + f.flag + ")"; }

std::string value_text(const Field& f) {
  return std::visit(
      [](const auto& r) -> std::string {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, double*> || std::is_same_v<T, float*>) {
          const std::string s = fmt::format("{}", *r);
          return s.find_first_of(".eEn") == std::string::npos ? s + ".0" : s;
        } else if constexpr (std::is_same_v<T, bool*>) {
          return *r ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string*>) {
          return fmt::format("\"{}\"", *r);
        } else if constexpr (std::is_same_v<T, Choice>) {
          return fmt::format("\"{}\"", r.get());
        } else if constexpr (std::is_same_v<T, Setter>) {
          return "";
        } else {
          return fmt::format("{}", *r);
        }
      },
      f.ref);
}

void check_range(const Field& f, double v, const std::string& where) {
  if (!std::isfinite(v) && std::isfinite(f.lo) && std::isfinite(f.hi))
    throw SettingsError(fmt::format("{}{}{} must be a finite number", where, f.key, flag_part(f)));
  if (v < f.lo || v > f.hi)
    throw SettingsError(fmt::format("{}{}{} = {} is out of range [{}, {}]", where, f.key,
                                    flag_part(f), v, f.lo, f.hi));
}

/// Sets one field from a TOML node; SettingsError naming where on a type mismatch.
void set_from_node(const Field& f, const toml::node& n, const std::string& where) {
  const std::string what = where + f.key;
  std::visit(
      [&](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, double*> || std::is_same_v<T, float*>) {
          const auto v = n.value<double>();
          if (!v || !(n.is_floating_point() || n.is_integer()))
            throw SettingsError(what + " must be a number");
          *r = static_cast<std::remove_pointer_t<T>>(*v);
        } else if constexpr (std::is_same_v<T, int*> || std::is_same_v<T, uint64_t*>) {
          if (!n.is_integer()) throw SettingsError(what + " must be an integer");
          const int64_t v = *n.value<int64_t>();
          if (std::is_same_v<T, uint64_t*> && v < 0) throw SettingsError(what + " must be >= 0");
          *r = static_cast<std::remove_pointer_t<T>>(v);
        } else if constexpr (std::is_same_v<T, bool*>) {
          if (!n.is_boolean()) throw SettingsError(what + " must be true or false");
          *r = *n.value<bool>();
        } else if constexpr (std::is_same_v<T, std::string*>) {
          if (!n.is_string()) throw SettingsError(what + " must be a string");
          *r = *n.value<std::string>();
        } else if constexpr (std::is_same_v<T, Choice>) {
          const auto v = n.value<std::string>();
          if (!v || std::find(r.names.begin(), r.names.end(), *v) == r.names.end())
            throw SettingsError(
                fmt::format("{} must be one of: {}", what, fmt::join(r.names, ", ")));
          r.set(*v);
        } else {
          throw SettingsError(what + " is a command-line flag only");
        }
      },
      f.ref);
}

/// Walks a TOML table, dotted keys for sub-tables, setting every field; unknown keys are errors.
void apply_table(const Fields& fields, const toml::table& t, const std::string& prefix,
                 const std::string& where) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      apply_table(fields, *sub, key, where);
      continue;
    }
    const Field* f = fields.find(key);
    if (!f || std::holds_alternative<Setter>(f->ref))
      throw SettingsError(
          fmt::format("{}: unknown setting '{}' (--help or ./mbot config show "
                      "lists them)",
                      where.substr(0, where.size() - 1), key));
    set_from_node(*f, node, where);
  }
}

}  // namespace

bool is_known_component(const std::string& name) {
  const auto& k = known_components();
  return std::find(k.begin(), k.end(), name) != k.end();
}

const std::vector<std::string>& known_components() {
  static const std::vector<std::string> k = {
      "slam",     "controller", "exploration", "planner", "sim",   "firmware", "mission",
      "forklift", "detector",   "camera",      "task",    "lidar", "board",    "viewer"};
  return k;
}

Fields& Fields::num(const std::string& key, double& v, const std::string& flag,
                    const std::string& doc, double lo, double hi) {
  return push({key, flag, doc, &v, lo, hi});
}
Fields& Fields::num(const std::string& key, float& v, const std::string& flag,
                    const std::string& doc, double lo, double hi) {
  return push({key, flag, doc, &v, lo, hi});
}
Fields& Fields::num(const std::string& key, int& v, const std::string& flag, const std::string& doc,
                    double lo, double hi) {
  return push({key, flag, doc, &v, lo, hi});
}
Fields& Fields::num(const std::string& key, uint64_t& v, const std::string& flag,
                    const std::string& doc) {
  return push({key, flag, doc, &v});
}
Fields& Fields::text(const std::string& key, std::string& v, const std::string& flag,
                     const std::string& doc) {
  return push({key, flag, doc, &v});
}
Fields& Fields::flag(const std::string& key, bool& v, const std::string& flag,
                     const std::string& doc, bool negated) {
  Field f{key, flag, doc, &v};
  f.negated_flag = negated;
  return push(std::move(f));
}
Fields& Fields::choice(const std::string& key, const std::string& flag, const std::string& doc,
                       Choice c) {
  return push({key, flag, doc, std::move(c)});
}
Fields& Fields::setter(const std::string& flag, const std::string& doc,
                       std::function<void(double)> f, double lo, double hi) {
  return push({"", flag, doc, Setter{std::move(f)}, lo, hi});
}
Fields& Fields::add(Field f) {
  fields_.push_back(std::move(f));
  return *this;
}

Fields& Fields::under(const std::string& prefix) {
  prefix_ = prefix;
  return *this;
}

Fields& Fields::push(Field f) {
  if (!prefix_.empty() && !f.key.empty()) f.key = prefix_ + "." + f.key;
  fields_.push_back(std::move(f));
  return *this;
}

Fields& Fields::nest(const std::string& prefix, const Fields& sub) {
  for (Field f : sub.fields_) {
    if (!f.key.empty()) f.key = prefix + "." + f.key;
    fields_.push_back(std::move(f));
  }
  return *this;
}
Fields& Fields::without_flag(const std::string& key) {
  for (auto& f : fields_)
    if (f.key == key) f.flag.clear();
  return *this;
}

Fields& Fields::only_flags(const std::vector<std::string>& keys) {
  for (auto& f : fields_)
    if (std::find(keys.begin(), keys.end(), f.key) == keys.end()) f.flag.clear();
  return *this;
}

const Field* Fields::find(const std::string& key) const {
  for (const auto& f : fields_)
    if (!f.key.empty() && f.key == key) return &f;
  return nullptr;
}

void Fields::check_bounds(const std::string& component) const {
  const std::string where = component.empty() ? "" : component + ".";
  for (const auto& f : fields_) {
    if (const auto* d = std::get_if<double*>(&f.ref)) check_range(f, **d, where);
    if (const auto* i = std::get_if<int*>(&f.ref)) check_range(f, **i, where);
    if (const auto* x = std::get_if<float*>(&f.ref)) check_range(f, **x, where);
  }
}

void Settings::bind(const std::string& component, Fields fields) {
  if (!is_known_component(component))
    throw std::logic_error("settings: unknown component " + component);
  bound_.push_back({component, std::move(fields)});
}

std::vector<std::string> Settings::components() const {
  std::vector<std::string> c;
  for (const auto& b : bound_) c.push_back(b.component);
  return c;
}

void Settings::add_flags(CLI::App& app) {
  app.add_option("--config", config_paths_,
                 "settings profile (TOML; repeatable, applied in order; flags override it)");
  for (const auto& b : bound_) {
    for (const auto& f : b.fields.list()) {
      if (f.flag.empty()) continue;
      const std::string doc = f.doc + (f.key.empty() ? "" : " [" + b.component + "." + f.key + "]");
      std::visit(
          [&](const auto& r) {
            using T = std::decay_t<decltype(r)>;
            if constexpr (std::is_same_v<T, bool*>) {
              bool* p = r;
              const bool value = !f.negated_flag;
              app.add_flag_function(
                  f.flag,
                  [this, p, value](std::int64_t) { pending_.push_back([=] { *p = value; }); }, doc);
            } else if constexpr (std::is_same_v<T, Choice>) {
              Choice c = r;
              app.add_option_function<std::string>(
                     f.flag,
                     [this, c](const std::string& v) { pending_.push_back([=] { c.set(v); }); },
                     doc)
                  ->check(CLI::IsMember(c.names));
            } else if constexpr (std::is_same_v<T, Setter>) {
              Setter s = r;
              const Field fc = f;
              app.add_option_function<double>(
                  f.flag,
                  [this, s, fc](double v) {
                    pending_.push_back([=] {
                      check_range(fc, v, "");
                      s.set(v);
                    });
                  },
                  doc);
            } else {
              using V = std::remove_pointer_t<T>;
              V* p = r;
              app.add_option_function<V>(
                  f.flag, [this, p](const V& v) { pending_.push_back([=] { *p = v; }); }, doc);
            }
          },
          f.ref);
    }
  }
}

std::string resolve_profile(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::exists(name)) return name;
  const fs::path dir = fs::path(MBOT_SOURCE_DIR) / "config";
  for (const fs::path& p : {dir / name, dir / (name + ".toml")})
    if (fs::exists(p)) return p.string();
  return name;  // load_file reports it
}

void Settings::load(const std::string& path) { load_file(resolve_profile(path), 0); }

void Settings::load_file(const std::string& path, int depth) {
  if (depth > 8) throw SettingsError(path + ": includes nest too deep (a cycle?)");
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    if (!std::filesystem::exists(path)) throw SettingsError(path + ": cannot open profile");
    throw SettingsError(
        fmt::format("{}: {} (line {})", path, e.description(), e.source().begin.line));
  }
  if (const auto* inc = t.get("include")) {
    const auto s = inc->value<std::string>();
    if (!s) throw SettingsError(path + ": include must be a file name");
    load_file((std::filesystem::path(path).parent_path() / *s).string(), depth + 1);
  }
  for (const auto& [k, node] : t) {
    const std::string name(k.str());
    if (name == "include") continue;
    if (!is_known_component(name))
      throw SettingsError(fmt::format("{}: unknown table [{}] (components: {})", path, name,
                                      fmt::join(known_components(), ", ")));
    const auto* table = node.as_table();
    if (!table) throw SettingsError(fmt::format("{}: {} must be a table", path, name));
    for (const auto& b : bound_)
      if (b.component == name) apply_table(b.fields, *table, "", path + ": " + name + ".");
  }
  loaded_.push_back(path);
}

void Settings::apply(const std::vector<std::string>& default_profiles) {
  if (config_paths_.empty())
    for (const auto& p : default_profiles)
      if (!p.empty()) load(p);
  for (const auto& p : config_paths_) load(p);
  for (const auto& f : pending_) f();
  pending_.clear();
  for (const auto& b : bound_) b.fields.check_bounds(b.component);
}

std::string Settings::show() const {
  std::string out;
  if (!loaded_.empty()) out += fmt::format("# profiles: {}\n", fmt::join(loaded_, ", "));
  for (const auto& b : bound_) {
    out += fmt::format("\n[{}]\n", b.component);
    for (const auto& f : b.fields.list()) {
      if (f.key.empty()) continue;
      std::string line = fmt::format("{} = {}", f.key, value_text(f));
      std::string note = f.doc;
      if (!f.flag.empty()) note += "; " + f.flag;
      if (const auto* c = std::get_if<Choice>(&f.ref))
        note += "; " + fmt::format("{}", fmt::join(c->names, "|"));
      out += fmt::format("{:<40} # {}\n", line, note);
    }
  }
  return out;
}

}  // namespace mbot::settings
