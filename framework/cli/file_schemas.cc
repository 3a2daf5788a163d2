// The schemas of rig files (hwio/rig_file.cc) and sweep files (framework/sweep/sweep_spec.cc).
// Neither has a registry to generate from, so their keys are written out here, in the readers'
// order. Two ctests keep them honest: scripts/schema_keys.py compares the keys allowed at each
// level with the readers' own lists (from their "unknown key" errors), and
// scripts/validate_schema.py validates every rig and sweep file in the repository.
#include "framework/cli/json_schema.h"

namespace rigflow::cli {

namespace {

using schema::quantity;
using schema::text;

Json ref(const std::string& definition) { return Json::object().set("$ref", "#/definitions/" + definition); }

Json one_of_words(const std::vector<std::string>& words, const std::string& description) {
  return Json::object().set("enum", Json::strings(words)).set("description", description);
}

// read_channel: a sensor or an actuator, bound to a port of the replaced blocks.
Json channel_schema(bool actuator) {
  Json channel = schema::closed_object(actuator ? "an actuator: raw = round((value - offset) / scale), inside its "
                                                  "safety envelope (limits, rate_limit, safe)"
                                                : "a sensor: value = raw * scale + offset");
  channel["properties"]
      .set("channel", Json::object().set("type", Json::strings({"integer", "string"})).set("description", "the channel number on the rig"))
      .set("port", Json::object()
                       .set("type", Json::strings({"string"}))
                       .set("pattern", R"(^[A-Za-z_][\w/]*\.[A-Za-z_]\w*(\[[0-9]+\])?$)")
                       .set("description", "the port it binds: block.port or block.port[i]"))
      .set("scale", quantity("SI units per count, in the port's unit. Default: 1"))
      .set("offset", quantity("the value at raw 0, in the port's unit. Default: 0"));
  Json required = Json::strings({"channel", "port"});
  if (actuator) {
    channel["properties"]
        .set("limits", Json::object()
                           .set("type", Json::strings({"array"}))
                           .set("items", Json::object().set("type", Json::strings({"number", "string"})))
                           .set("minItems", 2)
                           .set("maxItems", 2)
                           .set("description", "[lower, upper] in the port's unit; mandatory"))
        .set("rate_limit", quantity("largest change per second, in the port's unit per second"))
        .set("safe", quantity("the value the firmware applies on a fault; mandatory, inside the limits"));
    required.push("limits").push("safe");
  } else {
    channel["properties"]
        .set("name", Json::object()
                         .set("type", Json::strings({"string"}))
                         .set("pattern", R"(^[A-Za-z]\w*$)")
                         .set("description", "how arm_when refers to this sensor"))
        .set("limits", Json::object()
                           .set("type", Json::strings({"array"}))
                           .set("items", Json::object().set("type", Json::strings({"number", "string"})))
                           .set("minItems", 2)
                           .set("maxItems", 2)
                           .set("description", "[lowest, highest] in the port's unit: outside them while armed, "
                                               "a safety stop"))
        .set("stuck_timeout", quantity("a sensor unchanged this long is a fault; a time (s). "
                                       "Default: 0 (not checked)"));
  }
  return channel.set("required", required);
}

Json transport_schema() {
  Json transport = schema::closed_object("how the host reaches the rig: udp (address, port) or serial (device)");
  transport["properties"]
      .set("type", one_of_words({"udp", "serial"}, "the link"))
      .set("device", text("serial: the device, e.g. /dev/ttyUSB0"))
      .set("baud", Json::object().set("type", Json::strings({"integer", "string"})).set("description", "serial: the baud rate. Default: 115200"))
      .set("address", text("udp: the rig's address. Default: 127.0.0.1"))
      .set("port", Json::object().set("type", Json::strings({"integer", "string"})).set("description", "udp: the rig's port"))
      .set("host_port", Json::object().set("type", Json::strings({"integer", "string"})).set("description", "udp: the host's port. Default: any"))
      .set("host_address", text("udp: the host's address. Default: 127.0.0.1"));
  transport.set("required", Json::strings({"type"}));
  const auto needs = [](const char* type, const char* key) {
    return Json::object()
        .set("if", Json::object()
                       .set("properties", Json::object().set("type", Json::object().set("const", type)))
                       .set("required", Json::strings({"type"})))
        .set("then", Json::object().set("required", Json::strings({key})));
  };
  return transport.set("allOf", Json::array({needs("serial", "device"), needs("udp", "port")}));
}

Json arm_when_schema() {
  Json arm = schema::closed_object("the host sends safe, unarmed commands until the condition has held for the dwell");
  arm["properties"]
      .set("condition", text("comparisons of expressions over the sensors' names, joined by and / or"))
      .set("dwell", quantity("how long the condition must hold before arming; a time (s)"))
      .set("disarm_when_lost", Json::object()
                                   .set("type", Json::strings({"boolean"}))
                                   .set("description", "armed and the condition fails: a safety stop. Default: false"));
  return arm.set("required", Json::strings({"condition", "dwell"}));
}

// `twin:` (rt --twin, hwio/rig_twin.h).
Json twin_schema() {
  Json alarm = schema::closed_object("a residual |measured - modelled| above a bound for a time");
  alarm["properties"]
      .set("channel", text("the sensor's name"))
      .set("above", quantity("the bound, in the channel's unit"))
      .set("for", quantity("how long the residual must stay above; a time (s). Default: 0"))
      .set("stop", Json::object()
                       .set("type", Json::strings({"boolean"}))
                       .set("description", "true: safe values and stop; false (default): a warning"));
  alarm.set("required", Json::strings({"channel", "above"}));
  Json twin = schema::closed_object("the model beside the rig: when it is put back on the measured state, and its alarms");
  twin["properties"]
      .set("resync", Json::object()
                         .set("type", Json::strings({"number", "string"}))
                         .set("description", "a time (s) between resets to the measured state, or 'never' (default)"))
      .set("command_delay", Json::object()
                                .set("type", Json::strings({"integer"}))
                                .set("description", "ticks from sending a command to its acting on the rig. Default: 0"))
      .set("alarms", Json::object()
                         .set("type", Json::strings({"array"}))
                         .set("items", alarm)
                         .set("description", "checked on armed ticks"));
  return twin;
}

Json list_of(const std::string& definition, const std::string& description) {
  return Json::object().set("type", Json::strings({"array"})).set("items", ref(definition)).set("description", description);
}

}  // namespace

Json rig_schema() {
  Json root = schema::document("rigflow rig file", "rig", "A rig file: the hardware a diagram runs against (docs/rig.md).");
  root.set("type", Json::strings({"object"}));
  root["properties"] = Json::object();
  root["properties"]
      .set("rigflow_rig", schema::version("the rig file format version: 1"))
      .set("name", text("the rig's name"))
      .set("description", text("what the rig is"))
      .set("transport", ref("transport"))
      .set("period", quantity("the control period; a time (s)"))
      .set("replaces", Json::object()
                           .set("type", Json::strings({"array"}))
                           .set("items", Json::object().set("type", Json::strings({"string", "number", "boolean"})))
                           .set("description", "the blocks the rig stands in for"))
      .set("sensors", list_of("sensor", "values read from the rig, each bound to an output port of a replaced block"))
      .set("actuators", list_of("actuator", "commands sent to the rig, each bound to an input port"))
      .set("watchdog", quantity("the firmware stops the motors when commands stop this long; a time (s)"))
      .set("sensor_timeout", quantity("the host stops when sensor frames stop this long; a time (s)"))
      .set("heartbeat", quantity("the host's keep-alive interval, shorter than the watchdog; a time (s)"))
      .set("max_consecutive_overruns", Json::object()
                                           .set("type", Json::strings({"integer", "string"}))
                                           .set("description", "control periods in a row that may overrun"))
      .set("arm_when", ref("arm_when"))
      .set("max_saturated", quantity("an actuator clipped by its envelope longer than this is a safety stop; "
                                     "a time (s). Default: no limit"))
      .set("twin", twin_schema());
  root.set("additionalProperties", false);
  root.set("required", Json::strings({"rigflow_rig", "transport"}));
  root.set("definitions", Json::object()
                              .set("transport", transport_schema())
                              .set("arm_when", arm_when_schema())
                              .set("sensor", channel_schema(false))
                              .set("actuator", channel_schema(true)));
  return root;
}

namespace {

// read_variable: exactly one of grid, list, uniform, normal.
Json variable_schema() {
  const auto range = [](const std::string& description, const std::vector<std::string>& keys) {
    Json kind = schema::closed_object(description);
    for (const auto& key : keys) kind["properties"].set(key, quantity(""));
    return kind.set("required", Json::strings(keys));
  };
  Json variable = schema::closed_object("grid, list, uniform or normal; the values share one dimension");
  variable["properties"]
      .set("grid", range("count values evenly from 'from' to 'to'", {"from", "to", "count"}))
      .set("list", schema::quantity_list("the values"))
      .set("uniform", range("uniformly distributed (design: random or latin_hypercube)", {"low", "high"}))
      .set("normal", range("normally distributed (design: random or latin_hypercube)", {"mean", "std"}));
  return variable.set("minProperties", 1).set("maxProperties", 1);
}

// read_metric: one kind per metric; `settled` takes its target, band and time.
Json metric_schema() {
  const std::string signal = "^\\s*" + schema::endpoint_pattern(false) + "\\s*$";
  const Json endpoint = Json::object().set("type", Json::strings({"string"})).set("pattern", signal);
  const auto kind = [](const std::string& name, Json value, const std::string& description) {
    Json metric = schema::closed_object(description);
    metric["properties"].set(name, std::move(value));
    return metric.set("required", Json::strings({name}));
  };
  Json settled = kind("settled", endpoint, "the time after which the signal stays within band of target");
  settled["properties"]
      .set("target", schema::quantity_list("the value (or one per element) it settles to, in the signal's unit"))
      .set("band", quantity("the half-width of the band, in the signal's unit"))
      .set("by", quantity("counted as settled only if it settles by this time; a time (s)"));
  settled.set("required", Json::strings({"settled", "target", "band", "by"}));
  return Json::object().set("oneOf", Json::array({kind("final", endpoint, "the signal's last value"),
                                                  kind("max_abs", endpoint, "the largest magnitude of the signal"),
                                                  settled,
                                                  kind("changes", endpoint, "how often the signal changes"),
                                                  kind("events", Json::object(), "how many events the solver located"),
                                                  kind("value", text("an expression over the run's results"), "a value computed from the run")}));
}

}  // namespace

Json sweep_schema() {
  Json root = schema::document("rigflow sweep file", "sweep", "A sweep file: many runs of one diagram (docs/sweep.md).");
  root.set("type", Json::strings({"object"}));
  root.set("properties", Json::object()
                             .set("rigflow_sweep", schema::version("the sweep file format version: 1"))
                             .set("diagram", text("the diagram to run, relative to this file"))
                             .set("t_end", quantity("the end time of every run, instead of the diagram's; a time (s)"))
                             .set("variables", Json::object()
                                                   .set("type", Json::strings({"object"}))
                                                   .set("minProperties", 1)
                                                   .set("additionalProperties", ref("variable"))
                                                   .set("description", "the swept variables, by name"))
                             .set("design", one_of_words({"grid", "random", "latin_hypercube"},
                                                         "grid: every combination; random, latin_hypercube: 'samples' draws"))
                             .set("samples", quantity("the number of runs of a random or latin_hypercube design"))
                             .set("seed", quantity("the seed of the random designs"))
                             .set("set", Json::object()
                                             .set("type", Json::strings({"object"}))
                                             .set("additionalProperties", schema::quantity_list("an expression over the variables, or a list of them"))
                                             .set("description", "diagram parameters (name) or block parameters (block.key) set in every run"))
                             .set("metrics", Json::object()
                                                 .set("type", Json::strings({"object"}))
                                                 .set("minProperties", 1)
                                                 .set("additionalProperties", ref("metric"))
                                                 .set("description", "what each run reports, by name")));
  root.set("additionalProperties", false);
  root.set("required", Json::strings({"rigflow_sweep", "diagram", "variables", "metrics"}));
  root.set("definitions", Json::object().set("variable", variable_schema()).set("metric", metric_schema()));
  return root;
}

}  // namespace rigflow::cli
