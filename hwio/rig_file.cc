#include "hwio/rig_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <regex>
#include <stdexcept>
#include <set>
#include <vector>

#include "framework/values.h"
#include "blocks/control/guard_program.h"
#include "framework/yaml_reader.h"
#include "hwio/protocol.h"

namespace rigflow::hwio {
namespace {

struct Reader {
  std::string file;
  Scope scope;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw UserError(location_of(node, file), message);
  }
  void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& what) const {
    rigflow::check_keys(node, allowed, file, what);
  }
  // The value of `key` in SI, checked against `dimension` (nullopt: the unit of a port, not known here).
  double number(const YAML::Node& parent, const std::string& key, double fallback, std::optional<Dimension> dimension,
                bool required = false) const {
    const YAML::Node node = parent[key];
    if (!node) {
      if (required) fail(parent, "missing '" + key + "'");
      return fallback;
    }
    return read_scalar(node, scope, file, {key, dimension, ""});
  }
  int integer(const YAML::Node& parent, const std::string& key, int fallback, bool required = false) const {
    const double value = number(parent, key, fallback, dimension::kNone, required);
    // (The range test first: converting a double beyond int's range is undefined.)
    if (!(std::abs(value) < 2147483648.0) || value != std::floor(value))
      fail(parent[key], "'" + key + "' must be an integer");
    return static_cast<int>(value);
  }
  std::string text(const YAML::Node& parent, const std::string& key, const std::string& fallback,
                   bool required = false) const {
    const YAML::Node node = parent[key];
    if (!node) {
      if (required) fail(parent, "missing '" + key + "'");
      return fallback;
    }
    if (!node.IsScalar()) fail(node, "'" + key + "' must be text");
    return node.as<std::string>();
  }
};

RigChannelSpec read_channel(const Reader& reader, const YAML::Node& node, bool actuator) {
  std::vector<std::string> keys = {"channel", "port", "scale", "offset"};
  if (actuator) keys.insert(keys.end(), {"limits", "rate_limit", "safe"});
  if (!actuator) keys.insert(keys.end(), {"name", "limits", "stuck_timeout"});
  reader.check_keys(node, keys, actuator ? "an actuator" : "a sensor");
  RigChannelSpec channel;
  channel.where = location_of(node, reader.file);
  channel.channel = reader.integer(node, "channel", 0, true);
  if (channel.channel < 0 || channel.channel >= kMaxChannels)
    reader.fail(node["channel"], "channel must be in 0.." + std::to_string(kMaxChannels - 1));
  const std::string port = reader.text(node, "port", "", true);
  static const std::regex pattern(R"(^([A-Za-z_][\w/]*)\.([A-Za-z_]\w*)(?:\[(\d+)\])?$)");
  std::smatch match;
  if (!std::regex_match(port, match, pattern))
    reader.fail(node["port"], "'" + port + "' is not of the form block.port or block.port[i]");
  channel.block = match[1];
  channel.port = match[2];
  if (match[3].length() > 9) reader.fail(node["port"], "element index " + std::string(match[3]) + " is out of range");
  channel.element = match[3].matched ? std::stoi(match[3]) : 0;
  // A value in the port's unit; those given with a unit must agree, and the first sets the
  // channel's (see RigChannelSpec::unit).
  const auto in_port_unit = [&](const YAML::Node& value, const std::string& key) {
    const Quantity q = read_quantity(value, reader.scope, reader.file);
    check_dimension(q, {key, channel.unit, ""}, value.Scalar(), location_of(value, reader.file));
    if (!channel.unit && q.dimension.known) {
      channel.unit = q.dimension.dimension;
      channel.unit_key = key;
      channel.unit_text = value.Scalar();
      channel.unit_where = location_of(value, reader.file);
    }
    return q.value;
  };
  channel.scale = node["scale"] ? in_port_unit(node["scale"], "scale") : 1.0;
  if (channel.scale == 0) reader.fail(node["scale"], "'scale' must not be zero");
  channel.offset = node["offset"] ? in_port_unit(node["offset"], "offset") : 0.0;
  if (!actuator) {
    channel.stuck_timeout = reader.number(node, "stuck_timeout", 0.0, dimension::kTime);
    if (channel.stuck_timeout < 0) reader.fail(node["stuck_timeout"], "'stuck_timeout' must not be negative");
    channel.name = reader.text(node, "name", "");
    static const std::regex identifier(R"(^[A-Za-z]\w*$)");
    if (node["name"] && !std::regex_match(channel.name, identifier))
      reader.fail(node["name"], "sensor name '" + channel.name +
                                    "' is not a name (a letter, then letters, digits or '_')");
    if (const YAML::Node limits = node["limits"]) {
      if (!limits.IsSequence() || limits.size() != 2) reader.fail(limits, "'limits' must be [lowest, highest]");
      channel.lowest = in_port_unit(limits[0], "limits");
      channel.highest = in_port_unit(limits[1], "limits");
      if (!(channel.lowest < channel.highest))
        reader.fail(limits, "'limits' of sensor '" + port + "' are reversed: the lowest value comes first");
    }
    return channel;
  }
  // The safety envelope is mandatory: no actuator without limits and a safe value.
  const YAML::Node limits = node["limits"];
  if (!limits) reader.fail(node, "actuator '" + port + "' has no 'limits': the safety envelope is mandatory");
  if (!node["safe"]) reader.fail(node, "actuator '" + port + "' has no 'safe' value: the safety envelope is mandatory");
  if (!limits.IsSequence() || limits.size() != 2) reader.fail(limits, "'limits' must be [lower, upper]");
  // The limits and the safe value are in the port's unit too, and the rate limit in that unit
  // per second.
  channel.lower = in_port_unit(limits[0], "limits");
  channel.upper = in_port_unit(limits[1], "limits");
  if (!(channel.lower < channel.upper)) reader.fail(limits, "'limits' must have lower < upper");
  channel.safe = in_port_unit(node["safe"], "safe");
  if (channel.safe < channel.lower || channel.safe > channel.upper)
    reader.fail(node["safe"], "the safe value lies outside the limits");
  const std::optional<Dimension> rate_unit =
      channel.unit ? std::optional<Dimension>(*channel.unit / dimension::kTime) : std::nullopt;
  channel.rate_limit = reader.number(node, "rate_limit", channel.rate_limit, rate_unit);
  if (!(channel.rate_limit > 0)) reader.fail(node["rate_limit"], "'rate_limit' must be positive");
  return channel;
}

// arm_when's condition refers to sensors by their `name`; anything else it names that is not
// a function (a name before '(') or muParser's constants is an error placed at the condition.
void check_condition_names(const Reader& reader, const YAML::Node& node, const std::vector<RigChannelSpec>& sensors) {
  const std::string text = node.Scalar();
  static const std::regex word(R"([A-Za-z_]\w*)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), word); it != std::sregex_iterator(); ++it) {
    const std::string name = it->str();
    const std::size_t after = text.find_first_not_of(" \t", static_cast<std::size_t>(it->position() + it->length()));
    const auto before = static_cast<unsigned char>(it->position() > 0 ? text[it->position() - 1] : ' ');
    const bool number_exponent = std::isdigit(before) != 0;  // the `e` of 1e-3
    if (number_exponent || (after != std::string::npos && text[after] == '(')) continue;
    if (name == "and" || name == "or" || name == "_pi" || name == "_e") continue;
    if (std::any_of(sensors.begin(), sensors.end(), [&](const RigChannelSpec& s) { return s.name == name; })) continue;
    std::string known;
    for (const auto& sensor : sensors)
      if (!sensor.name.empty()) known += (known.empty() ? "" : ", ") + sensor.name;
    reader.fail(node, "'arm_when' refers to '" + name + "', which is not the name of a sensor" +
                          (known.empty() ? std::string(" (no sensor has a 'name')")
                                         : " (the sensors are named " + known + ")"));
  }
}

RigArmCondition read_arm_condition(const Reader& reader, const YAML::Node& node,
                                   const std::vector<RigChannelSpec>& sensors) {
  if (!node.IsMap()) reader.fail(node, "'arm_when' must be {condition: ..., dwell: ..., disarm_when_lost: ...}");
  reader.check_keys(node, {"condition", "dwell", "disarm_when_lost"}, "arm_when");
  RigArmCondition arm;
  arm.condition = reader.text(node, "condition", "", true);
  arm.where = location_of(node["condition"], reader.file);
  check_condition_names(reader, node["condition"], sensors);
  try {
    GuardProgram program;
    for (const auto& sensor : sensors)
      if (!sensor.name.empty()) program.add_variable(sensor.name);
    program.add_condition(arm.condition, 0.0, "'arm_when'");
    GuardEvaluator compiled(program);  // muParser reads every expression now
  } catch (const std::invalid_argument& e) {
    reader.fail(node["condition"],
                std::string("'arm_when' must be a condition (comparisons joined by 'and' and 'or'): ") + e.what());
  }
  arm.dwell = reader.number(node, "dwell", 0.0, dimension::kTime, true);
  if (arm.dwell < 0) reader.fail(node["dwell"], "'dwell' must not be negative");
  if (const YAML::Node lost = node["disarm_when_lost"]) {
    if (!lost.IsScalar() || (lost.Scalar() != "true" && lost.Scalar() != "false"))
      reader.fail(lost, "'disarm_when_lost' must be true or false");
    arm.disarm_when_lost = lost.Scalar() == "true";
  }
  return arm;
}

RigTwinSpec read_twin(const Reader& reader, const YAML::Node& node, const std::vector<RigChannelSpec>& sensors) {
  if (!node.IsMap()) reader.fail(node, "'twin' must be {resync: ..., alarms: [...]}");
  reader.check_keys(node, {"resync", "command_delay", "alarms"}, "twin");
  RigTwinSpec twin;
  if (const YAML::Node resync = node["resync"]) {
    twin.resync_where = location_of(resync, reader.file);
    if (!(resync.IsScalar() && resync.Scalar() == "never")) {
      twin.resync = reader.number(node, "resync", 0.0, dimension::kTime);
      if (!(twin.resync > 0) || !std::isfinite(twin.resync))
        reader.fail(resync, "'resync' must be a positive time or 'never'");
    }
  }
  twin.command_delay = reader.integer(node, "command_delay", 0);
  if (twin.command_delay < 0 || twin.command_delay > 1000)
    reader.fail(node["command_delay"], "'command_delay' must be a whole number of ticks in 0..1000");
  const YAML::Node alarms = node["alarms"];
  if (!alarms) return twin;
  if (!alarms.IsSequence()) reader.fail(alarms, "'alarms' must be a list of {channel, above, for, stop}");
  for (const YAML::Node& item : alarms) {
    if (!item.IsMap()) reader.fail(item, "an alarm is {channel: NAME, above: VALUE, for: TIME, stop: true|false}");
    reader.check_keys(item, {"channel", "above", "for", "stop"}, "a twin alarm");
    RigTwinAlarm alarm;
    alarm.where = location_of(item, reader.file);
    const std::string name = reader.text(item, "channel", "", true);
    for (std::size_t s = 0; s < sensors.size(); ++s)
      if (sensors[s].name == name) alarm.sensor = static_cast<int>(s);
    if (alarm.sensor < 0) reader.fail(item["channel"], "a twin alarm's channel '" + name + "' is not the name of a sensor");
    alarm.above = reader.number(item, "above", 0.0, sensors[alarm.sensor].unit, true);
    if (!(alarm.above > 0) || !std::isfinite(alarm.above)) reader.fail(item["above"], "'above' must be positive");
    alarm.duration = reader.number(item, "for", 0.0, dimension::kTime);
    if (!(alarm.duration >= 0) || !std::isfinite(alarm.duration))
      reader.fail(item["for"], "'for' must be a time >= 0");
    if (const YAML::Node stop = item["stop"]) {
      if (!stop.IsScalar() || (stop.Scalar() != "true" && stop.Scalar() != "false"))
        reader.fail(stop, "'stop' must be true or false");
      alarm.stop = stop.Scalar() == "true";
    }
    twin.alarms.push_back(alarm);
  }
  return twin;
}

void read_transport(const Reader& reader, const YAML::Node& root, RigTransportSpec& transport_spec) {
  const YAML::Node transport = root["transport"];
  if (!transport) reader.fail(root, "missing 'transport'");
  reader.check_keys(transport, {"type", "device", "baud", "address", "port", "host_port", "host_address"},
                    "the transport");
  transport_spec.type = reader.text(transport, "type", "", true);
  if (transport_spec.type == "serial") {
    transport_spec.device = reader.text(transport, "device", "", true);
    transport_spec.baud = reader.integer(transport, "baud", 115200);
  } else if (transport_spec.type == "udp") {
    transport_spec.address = reader.text(transport, "address", "127.0.0.1");
    transport_spec.port = reader.integer(transport, "port", 0, true);
    transport_spec.host_port = reader.integer(transport, "host_port", 0);
    transport_spec.host_address = reader.text(transport, "host_address", "127.0.0.1");
  } else {
    reader.fail(transport["type"], "transport type '" + transport_spec.type + "' is not 'udp' or 'serial'");
  }
}

// The sensors or the actuators, each entry read on its own. False when one could not be read.
bool read_channels(const Reader& reader, const YAML::Node& root, const char* section, RigSpec& rig,
                   ErrorList& errors) {
  const YAML::Node list = root[section];
  if (!list) return true;
  if (!list.IsSequence()) {
    errors.note(UserError(location_of(list, reader.file), std::string("'") + section + "' must be a list"));
    return false;
  }
  const bool actuators = section[0] == 'a';
  bool all_read = true;
  std::set<int> used;
  for (const auto& item : list)
    all_read &= errors.attempt([&] {
      RigChannelSpec channel = read_channel(reader, item, actuators);
      if (!used.insert(channel.channel).second)
        reader.fail(item, "channel " + std::to_string(channel.channel) + " is used twice in '" + section + "'");
      const auto same_name = [&](const RigChannelSpec& other) { return other.name == channel.name; };
      if (!channel.name.empty() && std::any_of(rig.sensors.begin(), rig.sensors.end(), same_name))
        reader.fail(item["name"], "sensor name '" + channel.name + "' is used twice");
      (actuators ? rig.actuators : rig.sensors).push_back(channel);
    });
  return all_read;
}

}  // namespace

// Every setting is read on its own, so that the file's mistakes are reported together (up to
// kMaxErrorsReported); what depends on a setting that failed is not judged again.
RigSpec load_rig_text(const std::string& text, const std::string& file) {
  const YAML::Node root = parse_yaml_text(text, file, YamlFileKind::kRig);
  Reader reader{file, {}};
  if (!root.IsMap()) reader.fail(root, "the rig file must be a mapping");
  ErrorList errors;
  rigflow::check_keys(root,
                      {"rigflow_rig", "name", "description", "transport", "period", "replaces", "sensors",
                       "actuators", "watchdog", "sensor_timeout", "heartbeat", "max_consecutive_overruns",
                       "arm_when", "max_saturated", "twin"},
                      file, "the rig file", errors);
  if (!root["rigflow_rig"] || !root["rigflow_rig"].IsScalar() || root["rigflow_rig"].Scalar() != "1")
    errors.note(UserError(location_of(root, file), "a rig file starts with 'rigflow_rig: 1' (the schema version)"));
  RigSpec rig;
  rig.file = file;
  errors.attempt([&] { rig.name = reader.text(root, "name", "rig"); });
  errors.attempt([&] { read_transport(reader, root, rig.transport); });
  errors.attempt([&] {
    rig.period = reader.number(root, "period", rig.period, dimension::kTime);
    if (!(rig.period > 0)) reader.fail(root["period"], "'period' must be positive");
  });
  errors.attempt([&] {
    const YAML::Node replaces = root["replaces"];
    if (!replaces) return;
    if (!replaces.IsSequence()) reader.fail(replaces, "'replaces' must be a list of block names");
    for (const auto& name : replaces) {
      if (!name.IsScalar()) reader.fail(name, "'replaces' must be a list of block names");
      rig.replaces.push_back(name.Scalar());
    }
  });
  const bool sensors_read = read_channels(reader, root, "sensors", rig, errors);
  read_channels(reader, root, "actuators", rig, errors);
  const bool watchdog_read = errors.attempt([&] {
    rig.watchdog = reader.number(root, "watchdog", rig.watchdog, dimension::kTime);
    if (!(rig.watchdog > 0)) reader.fail(root["watchdog"], "'watchdog' must be positive");
  });
  errors.attempt([&] {
    rig.sensor_timeout = reader.number(root, "sensor_timeout", rig.sensor_timeout, dimension::kTime);
    if (!(rig.sensor_timeout > 0)) reader.fail(root["sensor_timeout"], "'sensor_timeout' must be positive");
  });
  if (watchdog_read)  // the heartbeat is judged against the watchdog
    errors.attempt([&] {
      rig.heartbeat = reader.number(root, "heartbeat", std::min(rig.heartbeat, rig.watchdog / 2), dimension::kTime);
      if (!(rig.heartbeat > 0) || rig.heartbeat >= rig.watchdog)
        reader.fail(root["heartbeat"] ? root["heartbeat"] : root,
                    "'heartbeat' must be positive and shorter than the watchdog (the firmware stops streaming to a "
                    "host it has not heard from for a watchdog time)");
    });
  errors.attempt([&] {
    rig.max_consecutive_overruns = reader.integer(root, "max_consecutive_overruns", rig.max_consecutive_overruns);
    if (rig.max_consecutive_overruns < 1) reader.fail(root["max_consecutive_overruns"], "must be at least 1");
  });
  errors.attempt([&] {
    rig.max_saturated = reader.number(root, "max_saturated", rig.max_saturated, dimension::kTime);
    if (!(rig.max_saturated > 0)) reader.fail(root["max_saturated"], "'max_saturated' must be positive");
  });
  // Both name sensors: with one of them unread, an unknown name would only follow from it.
  if (sensors_read) {
    if (const YAML::Node arm = root["arm_when"])
      errors.attempt([&] { rig.arm_when = read_arm_condition(reader, arm, rig.sensors); });
    if (const YAML::Node twin = root["twin"]) errors.attempt([&] { rig.twin = read_twin(reader, twin, rig.sensors); });
  }
  errors.throw_if_any();
  return rig;
}

double apply_envelope(const RigChannelSpec& channel, double value, double last, double period) {
  if (!std::isfinite(value)) value = channel.safe;
  value = std::clamp(value, channel.lower, channel.upper);
  const double step = channel.rate_limit * period;
  return std::clamp(value, last - step, last + step);
}

RigSpec load_rig_file(const std::string& path) {
  return load_rig_text(read_yaml_file_text(path, YamlFileKind::kRig, {path, 0, 0}), path);
}

}  // namespace rigflow::hwio
