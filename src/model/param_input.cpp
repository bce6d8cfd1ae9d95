// Reading, checking and writing parameter sets: presets, TOML config files and section.key=value overrides.
#include "model/param_input.hpp"

#include "model/modes.hpp"

#include <toml++/toml.h>

#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

namespace vs {
namespace {

// A parameter set under construction: contact.kstar stays pending until every other value is known.
struct Draft {
  Params p;
  std::optional<double> kstar;
};

// The values a key accepts: a closed range [lo, hi] (its ends physically sane and far from overflow in the modal
// solver), a point on the body, a damping ratio or a mode count.
enum class Rule { Range, OnBody, DampingRatio, ModeCount };

// One settable key: its place in the TOML file, unit, rule (with its range), exclusive partner and accessors.
struct Key {
  std::string_view section, name, unit;
  Rule rule;
  double lo, hi;                               // the range of Rule::Range
  std::string_view partner;                    // the other key of an exclusive pair, or empty
  std::optional<double> (*get)(const Params&); // nullopt where the key is not part of the resolved set
  void (*set)(Draft&, double);

  std::string full() const { return std::string(section) + "." + std::string(name); } // "section.name"
};

// Reads the double member Field of the member Part of a Params.
template <auto Part, auto Field> std::optional<double> get_field(const Params& p) {
  return (p.*Part).*Field;
}

// Writes the double member Field of the member Part of a draft's Params.
template <auto Part, auto Field> void set_field(Draft& d, double v) {
  (d.p.*Part).*Field = v;
}

// The key of a plain double member p.*Part.*Field with values in [lo, hi].
template <auto Part, auto Field>
constexpr Key field(std::string_view section, std::string_view name, std::string_view unit, double lo, double hi) {
  return Key{section, name, unit, Rule::Range, lo, hi, {}, &get_field<Part, Field>, &set_field<Part, Field>};
}

// The key of a plain double member p.*Part.*Field checked by a rule without a range.
template <auto Part, auto Field>
constexpr Key field(std::string_view section, std::string_view name, std::string_view unit, Rule rule) {
  return Key{section, name, unit, rule, 0, 0, {}, &get_field<Part, Field>, &set_field<Part, Field>};
}

// The excitation amplitude if it is held as the given kind.
std::optional<double> amplitude_as(const Params& p, AmplitudeKind kind) {
  return p.excitation.kind == kind ? std::optional(p.excitation.value) : std::nullopt;
}

// Every key, grouped by section in file order. The ranges hold every real material and test rig (rubber to diamond,
// micrometres to 100 m) and keep the modal solver's products (E b h^3, omega^2 m, ...) far inside double range.
constexpr std::array kKeys{
    field<&Params::beam1, &Beam::E>("beam1", "E", "Pa", 1e5, 1e13),
    field<&Params::beam1, &Beam::rho>("beam1", "rho", "kg/m^3", 1, 1e5),
    field<&Params::beam1, &Beam::b>("beam1", "b", "m", 1e-6, 10),
    field<&Params::beam1, &Beam::h>("beam1", "h", "m", 1e-6, 10),
    field<&Params::beam1, &Beam::L>("beam1", "L", "m", 1e-4, 100),
    field<&Params::beam2, &Beam::E>("beam2", "E", "Pa", 1e5, 1e13),
    field<&Params::beam2, &Beam::rho>("beam2", "rho", "kg/m^3", 1, 1e5),
    field<&Params::beam2, &Beam::b>("beam2", "b", "m", 1e-6, 10),
    field<&Params::beam2, &Beam::h>("beam2", "h", "m", 1e-6, 10),
    field<&Params::beam2, &Beam::L>("beam2", "L", "m", 1e-4, 100),
    field<&Params::body, &Body::Lm>("body", "Lm", "m", 1e-6, 100),
    field<&Params::body, &Body::m>("body", "m", "kg", 1e-9, 1e6),
    field<&Params::body, &Body::J>("body", "J", "kg m^2", 1e-18, 1e6),
    Key{"contact", "k", "N/m", Rule::Range, 0, 1e13, "kstar", &get_field<&Params::contact, &Contact::k>,
        [](Draft& d, double v) {
          d.p.contact.k = v;
          d.kstar.reset();
        }},
    Key{"contact", "kstar", "", Rule::Range, 0, 1e6, "k",
        [](const Params&) -> std::optional<double> { return std::nullopt; }, [](Draft& d, double v) { d.kstar = v; }},
    field<&Params::contact, &Contact::a>("contact", "a", "m", Rule::OnBody),
    field<&Params::contact, &Contact::c>("contact", "c", "m", -1, 1),
    field<&Params::damping, &Damping::xi0>("damping", "xi0", "", Rule::DampingRatio),
    field<&Params::damping, &Damping::xi1>("damping", "xi1", "", Rule::DampingRatio),
    Key{"excitation", "accel", "m/s^2", Rule::Range, 1e-6, 1e6, "disp",
        [](const Params& p) { return amplitude_as(p, AmplitudeKind::Acceleration); },
        [](Draft& d, double v) {
          d.p.excitation = {AmplitudeKind::Acceleration, v};
        }},
    Key{"excitation", "disp", "m", Rule::Range, 1e-12, 1, "accel",
        [](const Params& p) { return amplitude_as(p, AmplitudeKind::Displacement); },
        [](Draft& d, double v) {
          d.p.excitation = {AmplitudeKind::Displacement, v};
        }},
    Key{"model", "modes", "", Rule::ModeCount, 0, 0, "",
        [](const Params& p) -> std::optional<double> { return p.modes; },
        [](Draft& d, double v) { d.p.modes = static_cast<int>(v); }},
};

// Shortest text that reads back as exactly v.
std::string number_text(double v) {
  std::array<char, 32> buf;
  const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr;
  return std::string(buf.data(), end);
}

// v as a TOML float literal that reads back exactly.
std::string toml_float(double v) {
  std::string text = number_text(v);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

// Comma-separated list of the distinct sections.
std::string section_list() {
  std::string list;
  std::string_view last;
  for (const Key& key : kKeys)
    if (key.section != last) {
      list += (list.empty() ? "" : ", ") + std::string(key.section);
      last = key.section;
    }
  return list;
}

// Throws ParamError unless section names a known section.
void require_section(std::string_view section) {
  for (const Key& key : kKeys)
    if (key.section == section) return;
  throw ParamError("unknown section [" + std::string(section) + "]; valid sections: " + section_list());
}

// The key section.name, or ParamError listing the valid keys of the section.
const Key& lookup(std::string_view section, std::string_view name) {
  require_section(section);
  std::string names;
  for (const Key& key : kKeys)
    if (key.section == section) {
      if (key.name == name) return key;
      names += (names.empty() ? "" : ", ") + std::string(key.name);
    }
  throw ParamError("unknown key " + std::string(section) + "." + std::string(name) + "; valid keys of [" +
                   std::string(section) + "]: " + names);
}

// Throws ParamError "key = value: what (unit)".
[[noreturn]] void reject(const Key& key, const std::string& value, const std::string& what) {
  std::string message = key.full() + " = " + value + ": " + what;
  if (!key.unit.empty()) message += " (" + std::string(key.unit) + ")";
  throw ParamError(message);
}

// The allowed number of modes per state, as text.
std::string mode_range() {
  return "[1, " + std::to_string(kMaxModes) + "]";
}

// Throws ParamError unless v obeys the key's rule; p supplies the body length for contact.a.
void check(const Key& key, double v, const Params& p) {
  const auto fail = [&](const std::string& what) { reject(key, number_text(v), what); };
  switch (key.rule) {
  case Rule::Range:
    if (!(v >= key.lo && v <= key.hi)) fail("must be in [" + number_text(key.lo) + ", " + number_text(key.hi) + "]");
    break;
  case Rule::OnBody:
    if (!(v >= 0 && v <= p.body.Lm)) fail("must be in [0, body.Lm] = [0, " + number_text(p.body.Lm) + "]");
    break;
  case Rule::DampingRatio:
    if (!(v >= 0 && v < 1)) fail("must be in [0, 1)");
    break;
  case Rule::ModeCount:
    if (!(v >= 1 && v <= kMaxModes)) fail("must be in " + mode_range());
    break;
  }
}

// A mode count as given (text for the message): an integer that fits an int; its range is validate's.
double integer_value(const Key& key, std::optional<long long> n, const std::string& text) {
  if (!n || *n < INT_MIN || *n > INT_MAX) reject(key, text, "must be an integer in " + mode_range());
  return static_cast<double>(*n);
}

// The value of one --set override, parsed for its key.
double parse_number(const Key& key, std::string_view text) {
  std::string_view digits = text;
  if (digits.starts_with('+') && !digits.substr(1).starts_with('-')) digits.remove_prefix(1);
  const char* end = digits.data() + digits.size();
  if (key.rule == Rule::ModeCount) {
    long long n = 0;
    const auto r = std::from_chars(digits.data(), end, n);
    const bool whole = r.ec == std::errc{} && r.ptr == end;
    return integer_value(key, whole ? std::optional(n) : std::nullopt, std::string(text));
  }
  double v = 0;
  const auto r = std::from_chars(digits.data(), end, v);
  if (r.ec != std::errc{} || r.ptr != end) reject(key, std::string(text), "must be a number");
  return v;
}

// A TOML node as it would appear in the file.
std::string node_text(const toml::node& node) {
  std::ostringstream os;
  node.visit([&os](const auto& n) { os << n; });
  return os.str();
}

// The value of one TOML entry, read for its key.
double toml_number(const Key& key, const toml::node& node) {
  if (key.rule == Rule::ModeCount) {
    const auto* n = node.as_integer();
    return integer_value(key, n ? std::optional<long long>(n->get()) : std::nullopt, node_text(node));
  }
  if (const auto* n = node.as_integer()) return static_cast<double>(n->get());
  if (const auto* x = node.as_floating_point()) return x->get();
  reject(key, node_text(node), "must be a number");
}

// s without surrounding blanks.
std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// The values given by one source (the config file, or all --set overrides), in order.
struct Source {
  std::string name;
  std::vector<std::pair<const Key*, double>> values;
};

// Runs f; a ParamError it throws gets the file and line of where in front.
template <class F> decltype(auto) located(const std::string& path, const toml::source_region& where, F f) {
  try {
    return f();
  } catch (const ParamError& e) {
    throw ParamError(path + ", line " + std::to_string(where.begin.line) + ": " + e.what());
  }
}

// The entries of a TOML config file.
Source read_config(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) throw ParamError("config file '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(st)) // a directory, a FIFO or a device would hang or read without end
    throw ParamError("config file '" + path + "': not a regular file");
  constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;
  if (std::filesystem::file_size(path, ec) > kMaxConfigBytes)
    throw ParamError("config file '" + path + "': larger than 1 MiB, not a parameter file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParamError("cannot open config file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw ParamError(path + ", line " + std::to_string(at.line) + ", column " + std::to_string(at.column) +
                     ": invalid TOML: " + std::string(e.description()));
  }
  Source source{"config file '" + path + "'", {}};
  for (auto&& section_entry : root) {
    const toml::key& section = section_entry.first;
    const toml::node& node = section_entry.second;
    const toml::table& table = located(path, section.source(), [&]() -> const toml::table& {
      require_section(section.str());
      if (!node.is_table())
        throw ParamError(std::string(section.str()) + " must be a section [" + std::string(section.str()) + "], not " +
                         node_text(node));
      return *node.as_table();
    });
    for (auto&& entry : table) {
      const toml::key& name = entry.first;
      const toml::node& value = entry.second;
      source.values.push_back(located(path, name.source(), [&] {
        const Key& key = lookup(section.str(), name.str());
        return std::pair{&key, toml_number(key, value)};
      }));
    }
  }
  return source;
}

// The "section.key=value" overrides, in order.
Source read_sets(const std::vector<std::string>& sets) {
  Source source{"the --set overrides", {}};
  for (const std::string& item : sets) {
    const std::string_view text = item;
    const auto eq = text.find('=');
    const auto dot = text.find('.');
    if (eq == std::string_view::npos || dot > eq) throw ParamError("--set '" + item + "': expected section.key=value");
    const Key& key = lookup(trim(text.substr(0, dot)), trim(text.substr(dot + 1, eq - dot - 1)));
    source.values.emplace_back(&key, parse_number(key, trim(text.substr(eq + 1))));
  }
  return source;
}

// Applies one source's values in order; both keys of an exclusive pair in one source is an error.
void apply(Draft& d, const Source& source) {
  for (const auto& [key, v] : source.values) {
    for (const auto& given : source.values)
      if (given.first->section == key->section && given.first->name == key->partner)
        throw ParamError(key->full() + " and " + given.first->full() + " are both given in " + source.name +
                         "; give only one");
    key->set(d, v);
  }
}

// The named preset; empty is paper2007.
Params preset(const std::string& name) {
  if (name.empty() || name == "paper2007") return paper2007();
  std::string list;
  for (const std::string& known : preset_names()) list += (list.empty() ? "" : ", ") + known;
  throw ParamError("unknown preset '" + name + "'; valid presets: " + list);
}

} // namespace

Params load_params(const std::string& preset_name, const std::string& config_path,
                   const std::vector<std::string>& sets) {
  Draft d{preset(preset_name), std::nullopt};
  if (!config_path.empty()) apply(d, read_config(config_path));
  apply(d, read_sets(sets));
  if (d.kstar) {
    check(lookup("contact", "kstar"), *d.kstar, d.p);
    validate(d.p);
    d.p.contact.k = *d.kstar * static_centroid_stiffness(d.p);
  }
  validate(d.p);
  return d.p;
}

void validate(const Params& p) {
  for (const Key& key : kKeys)
    if (const auto v = key.get(p)) check(key, *v, p);
}

std::string to_toml(const Params& p) {
  std::string out = "# vibrosweep parameter set (SI units)\n";
  std::string_view section;
  for (const Key& key : kKeys) {
    const auto v = key.get(p);
    if (!v) continue;
    if (key.section != section) {
      section = key.section;
      out += "\n[" + std::string(section) + "]\n";
    }
    out += std::string(key.name) + " = " + (key.rule == Rule::ModeCount ? number_text(*v) : toml_float(*v));
    if (!key.unit.empty()) out += " # " + std::string(key.unit);
    out += "\n";
  }
  return out;
}

} // namespace vs
