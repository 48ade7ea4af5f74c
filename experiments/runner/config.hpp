// Reading experiment TOML files with errors that name the file, line and key.
//
//   cmglab::Config cfg = cmglab::Config::Load("experiments/torque_generation.toml");
//   auto sim = cfg.Table("simulation");
//   double dt = sim.Number("dt", 0.001, cmglab::Range::Positive());
//   cfg.Finish();   // throws ConfigError for any key that was never read
//
// Every key read is marked; Finish() reports the first unknown key. ConfigError carries a
// message of the form "FILE:LINE:COL: key 'simulation.dt': must be > 0 (got -1)".
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace cmglab {

// TEXT with every control character written as an escape (\n, \r, \t, \xNN), so that an error
// quoting the input (a TOML string holding a newline, a character the parser saw) stays one line.
std::string EscapeControlCharacters(const std::string& text);

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what)
      : std::runtime_error(EscapeControlCharacters(what)) {}
};

// Thrown by Finish() of a Config marked SetValidateOnly() once every key was read and valid: an
// experiment runner (which reads the whole file, then calls Finish(), then computes) stops there.
// Deliberately not a std::exception, so that no handler for errors takes it for one.
struct ConfigValidated {};

struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  static Range Any() { return {}; }
  static Range Positive() { return {0, 1e308, true, false}; }
  static Range NonNegative() { return {0, 1e308, false, false}; }
  static Range Closed(double a, double b) { return {a, b, false, false}; }
  static Range Open(double a, double b) { return {a, b, true, true}; }
};

class ConfigTable {
 public:
  // Required unless a default is given. Throw ConfigError naming file:line and key.
  double Number(const std::string& key, std::optional<double> def = std::nullopt,
                Range range = Range::Any()) const;
  long long Integer(const std::string& key, std::optional<long long> def = std::nullopt,
                    long long lo = 0, long long hi = (1LL << 62)) const;
  bool Bool(const std::string& key, std::optional<bool> def = std::nullopt) const;
  std::string String(const std::string& key, std::optional<std::string> def = std::nullopt) const;
  std::vector<double> Numbers(const std::string& key, std::optional<std::vector<double>> def,
                              int expected_size = -1) const;
  std::vector<std::string> Strings(const std::string& key,
                                   std::optional<std::vector<std::string>> def) const;
  bool Has(const std::string& key) const;
  bool IsString(const std::string& key) const;  // present and a string
  // A sub-table; an absent optional sub-table reads as empty (all defaults).
  ConfigTable Table(const std::string& key, bool required = false) const;
  // Where this table is: "FILE:LINE:COL" or "FILE".
  std::string Where(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  friend class Config;
  struct Shared;
  ConfigTable(std::shared_ptr<Shared> s, const toml::table* t, std::string path)
      : shared_(std::move(s)), table_(t), path_(std::move(path)) {}
  const toml::node* Get(const std::string& key) const;
  std::string Full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::shared_ptr<Shared> shared_;
  const toml::table* table_;  // null for an absent optional table
  std::string path_;
};

class Config {
 public:
  // Throws ConfigError for a missing or unparsable file ("FILE:LINE:COL: parse error: …").
  static Config Load(const std::string& file);
  static Config Parse(const std::string& text, const std::string& name);
  ConfigTable Root() const;
  const std::string& file() const;
  // Throws ConfigError for the first key (in file order) that was never read; with
  // SetValidateOnly(), throws ConfigValidated when every key was read.
  void Finish() const;
  void SetValidateOnly(bool on = true);

 private:
  std::shared_ptr<ConfigTable::Shared> shared_;
};

}  // namespace cmglab
