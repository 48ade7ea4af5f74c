#include "config.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace cmglab {

struct ConfigTable::Shared {
  std::string file;
  toml::table root;
  std::set<const toml::node*> used;
  bool validate_only = false;
};

namespace {
std::string Loc(const std::string& file, const toml::node* n) {
  std::ostringstream os;
  os << file;
  if (n && n->source().begin.line > 0)
    os << ":" << n->source().begin.line << ":" << n->source().begin.column;
  return os.str();
}
std::string Num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}
}  // namespace

const toml::node* ConfigTable::Get(const std::string& key) const {
  if (!table_) return nullptr;
  const toml::node* n = table_->get(key);
  if (n) shared_->used.insert(n);
  return n;
}

bool ConfigTable::Has(const std::string& key) const { return table_ && table_->contains(key); }

bool ConfigTable::IsString(const std::string& key) const {
  const toml::node* n = table_ ? table_->get(key) : nullptr;
  return n && n->is_string();
}

std::string ConfigTable::Where(const std::string& key) const {
  const toml::node* n = (!key.empty() && table_) ? table_->get(key) : table_;
  return Loc(shared_->file, n);
}

void ConfigTable::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(Where(key) + ": key '" + Full(key) + "': " + what);
}

double ConfigTable::Number(const std::string& key, std::optional<double> def, Range r) const {
  const toml::node* n = Get(key);
  double v;
  if (!n) {
    if (!def) Fail(key, "missing (a number is required)");
    return *def;
  }
  if (auto d = n->value_exact<double>())
    v = *d;
  else if (auto i = n->value_exact<int64_t>())
    v = static_cast<double>(*i);
  else
    Fail(key, "must be a number");
  if (!std::isfinite(v)) Fail(key, "must be finite (got " + Num(v) + ")");
  const bool lo_ok = r.lo_open ? v > r.lo : v >= r.lo;
  const bool hi_ok = r.hi_open ? v < r.hi : v <= r.hi;
  if (!lo_ok || !hi_ok) {
    std::string range =
        std::string(r.lo_open ? "(" : "[") + Num(r.lo) + ", " + Num(r.hi) + (r.hi_open ? ")" : "]");
    if (r.hi >= 1e308) range = std::string(r.lo_open ? "> " : ">= ") + Num(r.lo);
    Fail(key, "must be " + range + " (got " + Num(v) + ")");
  }
  return v;
}

long long ConfigTable::Integer(const std::string& key, std::optional<long long> def, long long lo,
                               long long hi) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (!def) Fail(key, "missing (an integer is required)");
    return *def;
  }
  auto i = n->value_exact<int64_t>();
  if (!i) Fail(key, "must be an integer");
  if (*i < lo || *i > hi)
    Fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                  std::to_string(*i) + ")");
  return *i;
}

bool ConfigTable::Bool(const std::string& key, std::optional<bool> def) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (!def) Fail(key, "missing (true or false is required)");
    return *def;
  }
  auto b = n->value_exact<bool>();
  if (!b) Fail(key, "must be true or false");
  return *b;
}

std::string ConfigTable::String(const std::string& key, std::optional<std::string> def) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (!def) Fail(key, "missing (a string is required)");
    return *def;
  }
  auto s = n->value_exact<std::string>();
  if (!s) Fail(key, "must be a string");
  return *s;
}

std::vector<double> ConfigTable::Numbers(const std::string& key,
                                         std::optional<std::vector<double>> def,
                                         int expected_size) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (!def) Fail(key, "missing (an array of numbers is required)");
    return *def;
  }
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "must be an array of numbers");
  std::vector<double> v;
  for (const auto& e : *a) {
    if (auto d = e.value_exact<double>())
      v.push_back(*d);
    else if (auto i = e.value_exact<int64_t>())
      v.push_back(static_cast<double>(*i));
    else
      Fail(key, "element " + std::to_string(v.size() + 1) + " is not a number");
    if (!std::isfinite(v.back()))
      Fail(key, "element " + std::to_string(v.size()) + " is not finite");
  }
  if (expected_size >= 0 && static_cast<int>(v.size()) != expected_size)
    Fail(key,
         "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(v.size()));
  return v;
}

std::vector<std::string> ConfigTable::Strings(const std::string& key,
                                              std::optional<std::vector<std::string>> def) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (!def) Fail(key, "missing (an array of strings is required)");
    return *def;
  }
  const toml::array* a = n->as_array();
  if (!a) Fail(key, "must be an array of strings");
  std::vector<std::string> v;
  for (const auto& e : *a) {
    auto s = e.value_exact<std::string>();
    if (!s) Fail(key, "element " + std::to_string(v.size() + 1) + " is not a string");
    v.push_back(*s);
  }
  return v;
}

ConfigTable ConfigTable::Table(const std::string& key, bool required) const {
  const toml::node* n = Get(key);
  if (!n) {
    if (required) Fail(key, "missing (a table is required)");
    return ConfigTable(shared_, nullptr, Full(key));
  }
  const toml::table* t = n->as_table();
  if (!t) Fail(key, "must be a table");
  return ConfigTable(shared_, t, Full(key));
}

std::string EscapeControlCharacters(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\r') {
      out += "\\r";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

Config Config::Parse(const std::string& text, const std::string& name) {
  Config c;
  c.shared_ = std::make_shared<ConfigTable::Shared>();
  c.shared_->file = name;
  try {
    c.shared_->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": parse error: " << e.description();  // ConfigError escapes what toml++ quotes
    throw ConfigError(os.str());
  }
  return c;
}

Config Config::Load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open experiment file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), file);
}

void Config::SetValidateOnly(bool on) { shared_->validate_only = on; }

ConfigTable Config::Root() const { return ConfigTable(shared_, &shared_->root, ""); }
const std::string& Config::file() const { return shared_->file; }

namespace {
struct Unused {
  toml::source_position pos;  // of the key itself
  std::string key;
};
void FindUnused(const toml::table& t, const std::string& path,
                const std::set<const toml::node*>& used, std::vector<Unused>* out) {
  for (const auto& [k, v] : t) {
    const std::string full =
        path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
    if (!used.count(&v)) {
      out->push_back({k.source().begin, full});
      continue;
    }
    if (const toml::table* sub = v.as_table()) FindUnused(*sub, full, used, out);
  }
}
}  // namespace

void Config::Finish() const {
  std::vector<Unused> unused;
  FindUnused(shared_->root, "", shared_->used, &unused);
  if (unused.empty()) {
    if (shared_->validate_only) throw ConfigValidated{};
    return;
  }
  // Report the first one in file order (tables iterate in key order).
  auto first = unused.front();
  for (const auto& u : unused) {
    if (u.pos.line < first.pos.line ||
        (u.pos.line == first.pos.line && u.pos.column < first.pos.column))
      first = u;
  }
  throw ConfigError(shared_->file + ":" + std::to_string(first.pos.line) + ":" +
                    std::to_string(first.pos.column) + ": unknown key '" + first.key + "'");
}

}  // namespace cmglab
