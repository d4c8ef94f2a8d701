// SPDX-License-Identifier: MIT
#include "quadcert/scenario/scenario_toml.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "quadcert/core/data_dir.h"
#include "quadcert/core/format.h"
#include "quadcert/scenario/toml_reader.h"

namespace qc {
namespace {

// ---------------------------------------------------------------------------------------------
// The schema: one entry per scenario key, in the order the writer prints them.
// ---------------------------------------------------------------------------------------------

using Vec3 = std::array<double, 3>;

enum class Kind {
  kNumber,   ///< double; a TOML float or integer
  kInteger,  ///< int; a TOML integer
  kSeed,     ///< std::uint64_t; a TOML integer >= 0
  kString,   ///< free text
  kEnum,     ///< one of a fixed set of strings (checked by the library's parse_* function)
  kVector3,  ///< array of 3 numbers
  kBase,     ///< [scenario] base: selects the built-in scenario the file starts from
};

struct Field {
  std::string table;  ///< dotted table path, e.g. "attitude.roll"
  std::string key;    ///< key inside the table, e.g. "beta1"
  Kind kind = Kind::kNumber;
  std::function<double&(Scenario&)> number;
  std::function<int&(Scenario&)> integer;
  std::function<std::uint64_t&(Scenario&)> seed;
  std::function<std::string&(Scenario&)> text;
  std::function<Vec3&(Scenario&)> vector;
  std::function<std::string(const Scenario&)> get_enum;
  std::function<void(Scenario&, const std::string&)> set_enum;

  std::string full() const { return table + "." + key; }
};

/// The allowed values of [scenario] base and the built-ins they stand for.
constexpr const char* kBasePaperSim = "paper-sim";
constexpr const char* kBasePaperExperiment = "paper-experiment";

class Schema {
 public:
  Schema() {
    build();
    for (const auto& f : fields_) {
      by_key_.emplace(f.full(), &f);
      // Every prefix of a field's table is a table (position, position.x, ...).
      std::string path;
      std::istringstream parts(f.table);
      for (std::string part; std::getline(parts, part, '.');) {
        path = path.empty() ? part : path + "." + part;
        tables_.insert(path);
      }
    }
  }

  const std::vector<Field>& fields() const { return fields_; }

  const Field* find(const std::string& full_key) const {
    const auto it = by_key_.find(full_key);
    return it == by_key_.end() ? nullptr : it->second;
  }

  bool is_table(const std::string& path) const { return path.empty() || tables_.count(path) > 0; }

  /// Keys and sub-tables directly inside table `path` ("" = top level), in schema order.
  std::vector<std::string> children(const std::string& path) const {
    std::vector<std::string> out;
    const auto add = [&out](const std::string& name) {
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    };
    for (const auto& f : fields_) {
      if (f.table == path) {
        add(f.key);
      } else if (path.empty() || f.table.rfind(path + ".", 0) == 0) {
        const std::string rest = path.empty() ? f.table : f.table.substr(path.size() + 1);
        add(rest.substr(0, rest.find('.')));
      }
    }
    return out;
  }

  /// "known keys of [attitude.roll]: beta1, beta2, ..." (or "known tables: ..." at the top).
  std::string known_list(const std::string& path) const {
    std::string out = path.empty() ? "known tables: " : "known keys of [" + path + "]: ";
    const auto names = children(path);
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
    return out;
  }

 private:
  void number(const std::string& table, const std::string& key,
              std::function<double&(Scenario&)> access) {
    Field f{table, key, Kind::kNumber, {}, {}, {}, {}, {}, {}, {}};
    f.number = std::move(access);
    fields_.push_back(std::move(f));
  }
  void integer(const std::string& table, const std::string& key,
               std::function<int&(Scenario&)> access) {
    Field f{table, key, Kind::kInteger, {}, {}, {}, {}, {}, {}, {}};
    f.integer = std::move(access);
    fields_.push_back(std::move(f));
  }
  void seed(const std::string& table, const std::string& key,
            std::function<std::uint64_t&(Scenario&)> access) {
    Field f{table, key, Kind::kSeed, {}, {}, {}, {}, {}, {}, {}};
    f.seed = std::move(access);
    fields_.push_back(std::move(f));
  }
  void text(const std::string& table, const std::string& key,
            std::function<std::string&(Scenario&)> access) {
    Field f{table, key, Kind::kString, {}, {}, {}, {}, {}, {}, {}};
    f.text = std::move(access);
    fields_.push_back(std::move(f));
  }
  void vector(const std::string& table, const std::string& key,
              std::function<Vec3&(Scenario&)> access) {
    Field f{table, key, Kind::kVector3, {}, {}, {}, {}, {}, {}, {}};
    f.vector = std::move(access);
    fields_.push_back(std::move(f));
  }
  void enumeration(const std::string& table, const std::string& key,
                   std::function<std::string(const Scenario&)> get,
                   std::function<void(Scenario&, const std::string&)> set) {
    Field f{table, key, Kind::kEnum, {}, {}, {}, {}, {}, {}, {}};
    f.get_enum = std::move(get);
    f.set_enum = std::move(set);
    fields_.push_back(std::move(f));
  }

  void build() {
    // [scenario]
    fields_.push_back(Field{"scenario", "base", Kind::kBase, {}, {}, {}, {}, {}, {}, {}});
    text("scenario", "name", [](Scenario& s) -> std::string& { return s.name; });
    text("scenario", "description", [](Scenario& s) -> std::string& { return s.description; });
    number("scenario", "duration_s", [](Scenario& s) -> double& { return s.duration_s; });
    number("scenario", "sample_period_s", [](Scenario& s) -> double& { return s.sample_period_s; });
    enumeration(
        "scenario", "target_angle_form",
        [](const Scenario& s) { return to_string(s.target_angle_form); },
        [](Scenario& s, const std::string& v) {
          s.target_angle_form = parse_target_angle_form(v);
        });
    enumeration(
        "scenario", "controller", [](const Scenario& s) { return to_string(s.controller); },
        [](Scenario& s, const std::string& v) {
          s.controller = parse_attitude_controller_kind(v);
        });

    // [vehicle]
    const std::string v = "vehicle";
    number(v, "mass_kg", [](Scenario& s) -> double& { return s.vehicle.mass_kg; });
    number(v, "gravity_m_s2", [](Scenario& s) -> double& { return s.vehicle.gravity_m_s2; });
    number(v, "inertia_x_kg_m2", [](Scenario& s) -> double& { return s.vehicle.inertia_kg_m2[0]; });
    number(v, "inertia_y_kg_m2", [](Scenario& s) -> double& { return s.vehicle.inertia_kg_m2[1]; });
    number(v, "inertia_z_kg_m2", [](Scenario& s) -> double& { return s.vehicle.inertia_kg_m2[2]; });
    number(v, "rotor_inertia_kg_m2",
           [](Scenario& s) -> double& { return s.vehicle.rotor_inertia_kg_m2; });
    number(v, "arm_length_m", [](Scenario& s) -> double& { return s.vehicle.rotors.arm_length_m; });
    number(v, "thrust_coeff_N_s2",
           [](Scenario& s) -> double& { return s.vehicle.rotors.thrust_coeff_N_s2; });
    number(v, "drag_coeff_N_m_s2",
           [](Scenario& s) -> double& { return s.vehicle.rotors.drag_coeff_N_m_s2; });
    number(v, "max_rotor_speed_rad_s",
           [](Scenario& s) -> double& { return s.vehicle.rotors.max_speed_rad_s; });

    // [position.x], [position.y], [position.z]
    static const char* const kPositionAxes[3] = {"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string t = std::string("position.") + kPositionAxes[i];
      number(t, "m", [i](Scenario& s) -> double& { return s.position.axis[i].m; });
      number(t, "n", [i](Scenario& s) -> double& { return s.position.axis[i].n; });
      number(t, "k", [i](Scenario& s) -> double& { return s.position.axis[i].k; });
      number(t, "l", [i](Scenario& s) -> double& { return s.position.axis[i].l; });
    }

    // [attitude.roll], [attitude.pitch], [attitude.yaw]
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string t = std::string("attitude.") + axis_name(static_cast<int>(i));
      number(t, "beta1", [i](Scenario& s) -> double& { return s.adrc[i].eso.beta1; });
      number(t, "beta2", [i](Scenario& s) -> double& { return s.adrc[i].eso.beta2; });
      number(t, "b0", [i](Scenario& s) -> double& { return s.adrc[i].eso.b0; });
      number(t, "eso_alpha", [i](Scenario& s) -> double& { return s.adrc[i].eso.alpha; });
      number(t, "delta1", [i](Scenario& s) -> double& { return s.adrc[i].eso.delta1; });
      number(t, "alpha1", [i](Scenario& s) -> double& { return s.adrc[i].nlsef.alpha1; });
      number(t, "sigma1", [i](Scenario& s) -> double& { return s.adrc[i].nlsef.sigma1; });
      number(t, "delta2", [i](Scenario& s) -> double& { return s.adrc[i].nlsef.delta2; });
      number(t, "kp", [i](Scenario& s) -> double& { return s.adrc[i].outer.kp; });
      number(t, "td", [i](Scenario& s) -> double& { return s.adrc[i].outer.td; });
    }

    // [pid.roll], [pid.pitch], [pid.yaw]
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string t = std::string("pid.") + axis_name(static_cast<int>(i));
      number(t, "angle_kp", [i](Scenario& s) -> double& { return s.pid[i].angle.kp; });
      number(t, "angle_td", [i](Scenario& s) -> double& { return s.pid[i].angle.td; });
      number(t, "rate_kp", [i](Scenario& s) -> double& { return s.pid[i].rate_kp; });
      number(t, "rate_ki", [i](Scenario& s) -> double& { return s.pid[i].rate_ki; });
      number(t, "rate_kd", [i](Scenario& s) -> double& { return s.pid[i].rate_kd; });
    }

    // [reference]
    const std::string r = "reference";
    number(r, "x_center_m", [](Scenario& s) -> double& { return s.reference.x_center_m; });
    number(r, "x_amplitude_m", [](Scenario& s) -> double& { return s.reference.x_amplitude_m; });
    number(r, "y_center_m", [](Scenario& s) -> double& { return s.reference.y_center_m; });
    number(r, "y_amplitude_m", [](Scenario& s) -> double& { return s.reference.y_amplitude_m; });
    number(r, "z_m", [](Scenario& s) -> double& { return s.reference.z_m; });
    number(r, "angular_rate_rad_s",
           [](Scenario& s) -> double& { return s.reference.angular_rate_rad_s; });
    enumeration(
        r, "yaw_mode", [](const Scenario& s) { return to_string(s.reference.yaw_mode); },
        [](Scenario& s, const std::string& value) {
          s.reference.yaw_mode = parse_yaw_mode(value);
        });
    number(r, "yaw_rad", [](Scenario& s) -> double& { return s.reference.yaw_rad; });

    // [initial]
    vector("initial", "position_m", [](Scenario& s) -> Vec3& { return s.initial.position_m; });
    vector("initial", "velocity_m_s", [](Scenario& s) -> Vec3& { return s.initial.velocity_m_s; });
    vector("initial", "angle_rad", [](Scenario& s) -> Vec3& { return s.initial.angle_rad; });
    vector("initial", "rate_rad_s", [](Scenario& s) -> Vec3& { return s.initial.rate_rad_s; });

    // [integrator]
    enumeration(
        "integrator", "method", [](const Scenario& s) { return to_string(s.integrator.method); },
        [](Scenario& s, const std::string& value) {
          s.integrator.method = parse_integrator_method(value);
        });
    integer("integrator", "substeps", [](Scenario& s) -> int& { return s.integrator.substeps; });
    number("integrator", "abs_tol", [](Scenario& s) -> double& { return s.integrator.abs_tol; });
    number("integrator", "rel_tol", [](Scenario& s) -> double& { return s.integrator.rel_tol; });

    // [disturbance] and its sub-tables
    seed("disturbance", "seed", [](Scenario& s) -> std::uint64_t& { return s.disturbance.seed; });
    const std::string f = "disturbance.force";
    vector(f, "constant_N", [](Scenario& s) -> Vec3& { return s.disturbance.force.constant_N; });
    vector(f, "sine_amplitude_N",
           [](Scenario& s) -> Vec3& { return s.disturbance.force.sine_amplitude_N; });
    number(f, "sine_frequency_hz",
           [](Scenario& s) -> double& { return s.disturbance.force.sine_frequency_hz; });
    number(f, "sine_phase_rad",
           [](Scenario& s) -> double& { return s.disturbance.force.sine_phase_rad; });
    vector(f, "gust_amplitude_N",
           [](Scenario& s) -> Vec3& { return s.disturbance.force.gust_amplitude_N; });
    number(f, "gust_start_s",
           [](Scenario& s) -> double& { return s.disturbance.force.gust_start_s; });
    number(f, "gust_duration_s",
           [](Scenario& s) -> double& { return s.disturbance.force.gust_duration_s; });
    vector(f, "turbulence_intensity_N",
           [](Scenario& s) -> Vec3& { return s.disturbance.force.turbulence_intensity_N; });
    number(f, "turbulence_correlation_time_s", [](Scenario& s) -> double& {
      return s.disturbance.force.turbulence_correlation_time_s;
    });
    const std::string tq = "disturbance.torque";
    vector(tq, "constant_Nm",
           [](Scenario& s) -> Vec3& { return s.disturbance.torque.constant_Nm; });
    vector(tq, "sine_amplitude_Nm",
           [](Scenario& s) -> Vec3& { return s.disturbance.torque.sine_amplitude_Nm; });
    number(tq, "sine_frequency_hz",
           [](Scenario& s) -> double& { return s.disturbance.torque.sine_frequency_hz; });
    const std::string nz = "disturbance.noise";
    vector(nz, "angle_std_rad",
           [](Scenario& s) -> Vec3& { return s.disturbance.noise.angle_std_rad; });
    vector(nz, "rate_std_rad_s",
           [](Scenario& s) -> Vec3& { return s.disturbance.noise.rate_std_rad_s; });
    const std::string mm = "disturbance.mismatch";
    number(mm, "mass_scale",
           [](Scenario& s) -> double& { return s.disturbance.mismatch.mass_scale; });
    vector(mm, "inertia_scale",
           [](Scenario& s) -> Vec3& { return s.disturbance.mismatch.inertia_scale; });

    // [bounds]
    number("bounds", "max_position_error_m",
           [](Scenario& s) -> double& { return s.bounds.max_position_error_m; });
    number("bounds", "max_rate_rad_s",
           [](Scenario& s) -> double& { return s.bounds.max_rate_rad_s; });
    number("bounds", "max_tilt_deg", [](Scenario& s) -> double& { return s.bounds.max_tilt_deg; });
    number("bounds", "max_observer_rate_rad_s",
           [](Scenario& s) -> double& { return s.bounds.max_observer_rate_rad_s; });
    number("bounds", "max_observer_disturbance_rad_s2",
           [](Scenario& s) -> double& { return s.bounds.max_observer_disturbance_rad_s2; });
    number("bounds", "max_torque_command_Nm",
           [](Scenario& s) -> double& { return s.bounds.max_torque_command_Nm; });

    // [output]
    integer("output", "decimation", [](Scenario& s) -> int& { return s.output.decimation; });
  }

  std::vector<Field> fields_;
  std::map<std::string, const Field*> by_key_;
  std::set<std::string> tables_;
};

/// The schema is immutable metadata, built once.
const Schema& schema() {
  static const Schema instance;
  return instance;
}

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

std::string location(const std::string& source, const toml::source_region& region) {
  return toml_location(source, region);
}

std::string describe_type(const toml::node& node) { return describe_toml_type(node); }

std::optional<double> as_number(const toml::node& node) { return toml_number(node); }

std::string element_key(const std::string& key, std::size_t index) {
  return key + "[" + std::to_string(index) + "]";
}

/// The "allowed values" part of a parse_* message ("must be one of ..."), so that the message
/// can name the scenario key whatever key the library function names.
std::string allowed_part(const std::string& message) {
  const auto pos = message.find(": must be");
  return pos == std::string::npos ? message : message.substr(pos + 2);
}

/// Reads one scenario: the scenario so far and where each key was last set.
class Reader {
 public:
  Reader(std::string source, Scenario start) : source_(std::move(source)), s_(std::move(start)) {}

  /// Applies every key of a parsed file (after [scenario] base, which the caller handled).
  void read_table(const toml::table& table, const std::string& path) {
    // toml::table iterates in key order; report problems in file order instead.
    std::vector<std::pair<const toml::key*, const toml::node*>> entries;
    for (auto&& [k, node] : table) entries.emplace_back(&k, &node);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      const auto& pa = a.first->source().begin;
      const auto& pb = b.first->source().begin;
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    for (const auto& [k, node] : entries) {
      const std::string full =
          path.empty() ? std::string(k->str()) : path + "." + std::string(k->str());
      const std::string where = location(source_, k->source());
      if (const Field* field = schema().find(full)) {
        if (field->kind == Kind::kBase) continue;
        assign(*field, *node, where, location(source_, node->source()), std::nullopt, true);
      } else if (schema().is_table(full)) {
        const auto* sub = node->as_table();
        if (sub == nullptr) {
          throw ScenarioError(where + ": " + full + ": expected a table, got " +
                              describe_type(*node));
        }
        read_table(*sub, full);
      } else {
        throw ScenarioError(where + ": unknown key '" + full + "' (" + schema().known_list(path) +
                            ")");
      }
    }
  }

  /// Applies one `key=value` override.
  void apply_override(const std::string& text) {
    const std::string where = "--set " + text;
    const auto eq = text.find('=');
    if (eq == std::string::npos) throw ScenarioError(where + ": expected key=value");
    const std::string key = trim(text.substr(0, eq));
    const std::string raw = trim(text.substr(eq + 1));

    std::string base_key = key;
    std::optional<std::size_t> index;
    if (!key.empty() && key.back() == ']') {
      const auto open = key.rfind('[');
      const std::string digits =
          open == std::string::npos ? "" : key.substr(open + 1, key.size() - open - 2);
      std::size_t value = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
      if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size()) {
        throw ScenarioError(where + ": '" + key + "': expected key[index] with index 0, 1 or 2");
      }
      base_key = key.substr(0, open);
      index = value;
    }

    const Field* field = schema().find(base_key);
    if (field == nullptr) {
      if (schema().is_table(base_key)) {
        throw ScenarioError(where + ": '" + base_key + "' is a table, not a key (" +
                            schema().known_list(base_key) + ")");
      }
      throw ScenarioError(where + ": unknown key '" + base_key + "' (" +
                          schema().known_list(known_prefix(base_key)) + ")");
    }
    if (field->kind == Kind::kBase) {
      throw ScenarioError(where + ": " + base_key +
                          " can only be set in a scenario file (it selects the built-in "
                          "scenario that the file's keys modify)");
    }
    if (index && field->kind != Kind::kVector3) {
      throw ScenarioError(where + ": " + base_key + " is not an array");
    }

    // The value as TOML; for a string key, unquoted text is taken as the string.
    std::optional<toml::table> parsed;
    std::string parse_problem;
    try {
      const std::string document = "v = " + raw;
      parsed = toml::parse(std::string_view(document), std::string_view("--set"));
      if (parsed->size() != 1) {
        parse_problem = "more than one value";
        parsed.reset();
      }
    } catch (const toml::parse_error& e) {
      parse_problem = std::string(e.description());
    }
    const bool wants_string = field->kind == Kind::kString || field->kind == Kind::kEnum;
    if (wants_string && (!parsed || !(*parsed)["v"].is_string())) {
      parsed = toml::table{};
      parsed->insert("v", raw);
    }
    if (!parsed) {
      throw ScenarioError(where + ": " + key + ": cannot read '" + raw + "' as a TOML value (" +
                          parse_problem + ")");
    }
    assign(*field, *parsed->get("v"), where, where, index, false);
  }

  /// Validates; a failure is reported at the place that set the offending key.
  Scenario finish() {
    try {
      s_.validate();
    } catch (const ScenarioError&) {
      throw;
    } catch (const InvalidInput& e) {
      throw ScenarioError(at_origin(e, origin_, source_));
    }
    return s_;
  }

 private:
  static std::string trim(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) return "";
    const auto last = text.find_last_not_of(" \t");
    return text.substr(first, last - first + 1);
  }

  /// The longest prefix of `key` that is a known table ("" = top level).
  static std::string known_prefix(const std::string& key) {
    std::string path = key;
    while (!path.empty()) {
      const auto dot = path.rfind('.');
      path = dot == std::string::npos ? "" : path.substr(0, dot);
      if (schema().is_table(path)) return path;
    }
    return "";
  }

  [[noreturn]] void type_error(const std::string& where, const std::string& key,
                               const std::string& expected, const toml::node& node) const {
    throw ScenarioError(where + ": " + key + ": expected " + expected + ", got " +
                        describe_type(node));
  }

  double read_number(const std::string& where, const std::string& key,
                     const toml::node& node) const {
    const auto value = as_number(node);
    if (!value) type_error(where, key, "a number", node);
    return *value;
  }

  /// Sets `field` (or its element `index`) from `node`. `key_where` locates the key (used in
  /// messages about the key), `value_where` the value (recorded for validate's messages).
  void assign(const Field& field, const toml::node& node, const std::string& key_where,
              const std::string& value_where, std::optional<std::size_t> index, bool from_file) {
    const std::string key = field.full();
    switch (field.kind) {
      case Kind::kBase:
        return;
      case Kind::kNumber:
        field.number(s_) = read_number(key_where, key, node);
        break;
      case Kind::kInteger: {
        const auto* i = node.as_integer();
        if (i == nullptr) type_error(key_where, key, "an integer", node);
        const std::int64_t value = i->get();
        if (value < INT_MIN || value > INT_MAX) {
          throw ScenarioError(key_where + ": " + key + " = " + std::to_string(value) +
                              ": must fit in a 32-bit integer");
        }
        field.integer(s_) = static_cast<int>(value);
        break;
      }
      case Kind::kSeed: {
        const auto* i = node.as_integer();
        if (i == nullptr) type_error(key_where, key, "an integer", node);
        if (i->get() < 0) {
          throw ScenarioError(key_where + ": " + key + " = " + std::to_string(i->get()) +
                              ": must be an integer >= 0");
        }
        field.seed(s_) = static_cast<std::uint64_t>(i->get());
        break;
      }
      case Kind::kString: {
        const auto* str = node.as_string();
        if (str == nullptr) type_error(key_where, key, "a string", node);
        field.text(s_) = str->get();
        break;
      }
      case Kind::kEnum: {
        const auto* str = node.as_string();
        if (str == nullptr) type_error(key_where, key, "a string", node);
        try {
          field.set_enum(s_, str->get());
        } catch (const InvalidInput& e) {
          throw ScenarioError(key_where + ": " + key + " = \"" + str->get() +
                              "\": " + allowed_part(e.what()));
        }
        break;
      }
      case Kind::kVector3: {
        if (index) {
          if (*index >= 3) {
            throw ScenarioError(key_where + ": " + element_key(key, *index) +
                                ": index out of range (the array has 3 elements)");
          }
          field.vector(s_)[*index] = read_number(key_where, element_key(key, *index), node);
          origin_[element_key(key, *index)] = value_where;
          return;
        }
        const auto* array = node.as_array();
        if (array == nullptr || array->size() != 3) {
          type_error(key_where, key, "an array of 3 numbers", node);
        }
        Vec3 value{};
        for (std::size_t j = 0; j < 3; ++j) {
          const toml::node& element = *array->get(j);
          const std::string element_where =
              from_file ? location(source_, element.source()) : key_where;
          value[j] = read_number(element_where, element_key(key, j), element);
          origin_[element_key(key, j)] = element_where;
        }
        field.vector(s_) = value;
        break;
      }
    }
    origin_[key] = value_where;
  }

  std::string source_;
  Scenario s_;
  std::map<std::string, std::string> origin_;  ///< key -> where it was last set
};

/// The built-in scenario a file starts from: [scenario] base, "paper-sim" when absent.
Scenario base_scenario(const toml::table& file, const std::string& source) {
  const toml::node* node = nullptr;
  if (const auto* scenario_table = file.get_as<toml::table>("scenario")) {
    node = scenario_table->get("base");
  }
  if (node == nullptr) return paper_sim_scenario();
  const std::string where = location(source, node->source());
  const auto* name = node->as_string();
  if (name == nullptr) {
    throw ScenarioError(where + ": scenario.base: expected a string, got " + describe_type(*node));
  }
  if (name->get() == kBasePaperSim) return paper_sim_scenario();
  if (name->get() == kBasePaperExperiment) return paper_experiment_scenario();
  throw ScenarioError(where + ": scenario.base = \"" + name->get() + "\": must be one of \"" +
                      kBasePaperSim + "\", \"" + kBasePaperExperiment + "\"");
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

/// Shortest text that reads back as exactly `value` (std::to_chars), as a TOML float.
std::string format_double(double value) {
  std::string text = format_number(value, "nan");
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";  // 1400 -> 1400.0
  return text;
}

std::string format_string(const std::string& value) {
  std::string out = "\"";
  for (const char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// Largest seed a TOML integer (signed 64-bit) can hold.
constexpr std::uint64_t kMaxWritableSeed = static_cast<std::uint64_t>(INT64_MAX);

}  // namespace

std::string resolve_scenario_path(const std::string& name_or_file) {
  namespace fs = std::filesystem;
  const std::string suffix = ".toml";
  const bool is_path =
      name_or_file.find('/') != std::string::npos ||
      (name_or_file.size() >= suffix.size() &&
       name_or_file.compare(name_or_file.size() - suffix.size(), suffix.size(), suffix) == 0);
  // The error_code overloads: a name the file system refuses (too long, a component that is a
  // file) is a name that is not found, never a filesystem_error escaping the reader.
  std::error_code ec;
  if (is_path) {
    if (!fs::is_regular_file(fs::status(name_or_file, ec))) {
      const bool plain_absence = !ec || ec == std::errc::no_such_file_or_directory;
      throw ScenarioError(name_or_file + ": scenario file not found" +
                          (plain_absence ? "" : " (" + ec.message() + ")"));
    }
    return name_or_file;
  }
  if (name_or_file.empty()) throw ScenarioError("empty scenario name");
  // The data folder's scenarios (core/data_dir.h: QUADCERT_DATA_DIR, then share/quadcert near
  // the binary), then ./scenarios.
  std::vector<fs::path> folders;
  if (const auto data = find_data_dir()) folders.push_back(*data / "scenarios");
  folders.push_back(fs::path(".") / "scenarios");
  for (const auto& folder : folders) {
    const fs::path candidate = folder / (name_or_file + suffix);
    if (fs::is_regular_file(fs::status(candidate, ec))) return candidate.string();
  }
  std::set<std::string> available;
  for (const auto& folder : folders) {
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() == suffix) available.insert(it->path().stem().string());
    }
  }
  std::string list;
  for (const auto& name : available) list += (list.empty() ? "" : ", ") + name;
  std::string tried;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    tried += (i == 0 ? "" : " or ") + (folders[i] / (name_or_file + suffix)).string();
  }
  throw ScenarioError("unknown scenario '" + name_or_file + "': no " + tried +
                      " (available: " + (list.empty() ? "none" : list) + ")");
}

Scenario load_scenario(const std::string& name_or_file, const std::vector<std::string>& overrides) {
  const std::string path = resolve_scenario_path(name_or_file);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, overrides);
}

Scenario parse_scenario(const std::string& toml_text, const std::string& source,
                        const std::vector<std::string>& overrides) {
  const toml::table file = parse_toml<ScenarioError>(toml_text, source);
  Reader reader(source, base_scenario(file, source));
  reader.read_table(file, "");
  for (const auto& text : overrides) reader.apply_override(text);
  return reader.finish();
}

std::string scenario_to_toml(const Scenario& scenario) {
  if (scenario.disturbance.seed > kMaxWritableSeed) {
    throw InvalidInput("disturbance.seed = " + std::to_string(scenario.disturbance.seed) +
                       ": must be <= " + std::to_string(kMaxWritableSeed) +
                       " to be written as a TOML integer");
  }
  Scenario s = scenario;  // the accessors take a mutable Scenario
  std::string out = "# quadcert scenario: every key (see scenarios/README.md)\n";
  std::string table;
  for (const Field& f : schema().fields()) {
    if (f.kind == Kind::kBase) continue;
    if (f.table != table) {
      table = f.table;
      out += "\n[" + table + "]\n";
    }
    std::string value;
    switch (f.kind) {
      case Kind::kBase:
        break;
      case Kind::kNumber:
        value = format_double(f.number(s));
        break;
      case Kind::kInteger:
        value = std::to_string(f.integer(s));
        break;
      case Kind::kSeed:
        value = std::to_string(f.seed(s));
        break;
      case Kind::kString:
        value = format_string(f.text(s));
        break;
      case Kind::kEnum:
        value = format_string(f.get_enum(s));
        break;
      case Kind::kVector3: {
        const Vec3& v = f.vector(s);
        value = "[" + format_double(v[0]) + ", " + format_double(v[1]) + ", " +
                format_double(v[2]) + "]";
        break;
      }
    }
    out += f.key + " = " + value + "\n";
  }
  return out;
}

std::map<std::string, double> scenario_numbers(const Scenario& scenario) {
  Scenario s = scenario;  // the accessors take a mutable Scenario
  std::map<std::string, double> out;
  for (const Field& f : schema().fields()) {
    if (f.kind == Kind::kNumber) out.emplace(f.full(), f.number(s));
  }
  return out;
}

void set_scenario_number(Scenario& scenario, const std::string& key, double value) {
  const Field* f = schema().find(key);
  if (f == nullptr || f->kind != Kind::kNumber) {
    throw ScenarioError(key +
                        ": not a number key of the scenario (scenarios/README.md lists them)");
  }
  f->number(scenario) = value;
}

}  // namespace qc
