// Parsing and validation of campaign spec JSON (docs/spec.md).
#include "spec/campaign_spec.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <set>

#include "common/input_error.h"
#include "spec/json_text_position.h"
#include "spec/nearest_key.h"
#include "common/printable_text.h"
#include "spec/spec_file.h"

namespace rheo {
namespace {

using Json = nlohmann::ordered_json;  // keeps the spec's key order for the sweep

const std::vector<std::string> kTopLevelKeys = {"name", "description", "base", "sweep",
                                                "replicas", "chain"};

// nlohmann's message after its own "... at line L, column C: " prefix, cut short: it
// quotes the token read so far, which may be a whole unterminated megabyte string.
std::string parse_error_detail(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = column == std::string::npos ? column : what.find(": ", column);
  return shortened(colon == std::string::npos ? what : what.substr(colon + 2), 200);
}

// Offset of the first '[' or '{' (outside strings) that opens level `level`, or npos.
std::size_t offset_of_level(const std::string& text, std::size_t level) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth == level) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

// Runs as nlohmann's parse callback. Rejects a key given twice in one object (JSON allows
// it, but the later value would silently win), and nesting deeper than kMaxSpecDepth: the
// parser itself does not recurse, but nlohmann's dump and comparisons do, and 10^5 levels
// overflowed the stack.
class SpecParseGuard {
 public:
  explicit SpecParseGuard(const std::string& text) : text_(text) {}

  bool operator()(int depth, Json::parse_event_t event, Json& parsed) {
    // `depth` of a container's start event: the number of containers around it.
    if ((event == Json::parse_event_t::object_start ||
         event == Json::parse_event_t::array_start) &&
        depth >= static_cast<int>(kMaxSpecDepth)) {
      const std::size_t offset = offset_of_level(text_, kMaxSpecDepth + 1);
      const TextPosition p = text_position(text_, offset == std::string::npos ? 0 : offset);
      throw InputError("spec", fmt::format("line {}, column {}", p.line, p.column),
                       fmt::format("nested more than {} levels deep ('[' and '{{' inside "
                                   "each other); a spec needs 3",
                                   kMaxSpecDepth));
    }
    switch (event) {
      case Json::parse_event_t::object_start:
        objects_.push_back({});
        break;
      case Json::parse_event_t::object_end:
        objects_.pop_back();
        break;
      case Json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!objects_.back().keys.insert(key).second) {
          throw InputError(path_to(key), key, "key given twice in the same object");
        }
        objects_.back().current_key = key;
        break;
      }
      default:
        break;
    }
    return true;
  }

 private:
  struct OpenObject {
    std::set<std::string> keys;
    std::string current_key;
  };
  std::string path_to(const std::string& key) const {
    std::string path;
    for (std::size_t i = 0; i + 1 < objects_.size(); ++i) path += objects_[i].current_key + ".";
    return path + key;
  }
  const std::string& text_;
  std::vector<OpenObject> objects_;
};

// The position of `token` in the text, for errors nlohmann reports without one.
std::string position_of(const std::string& text, const std::string& token) {
  const std::size_t offset = token.empty() ? std::string::npos : text.find(token);
  if (offset == std::string::npos) return "position unknown";
  const TextPosition p = text_position(text, offset);
  return fmt::format("line {}, column {}", p.line, p.column);
}

Json parse_json(const std::string& text, const std::string& source) {
  const std::string in = source.empty() ? "" : " in " + source;
  try {
    return Json::parse(text, SpecParseGuard(text));
  } catch (const Json::parse_error& e) {
    const TextPosition p = text_position(text, e.byte > 0 ? e.byte - 1 : 0);
    throw InputError("spec", fmt::format("line {}, column {}", p.line, p.column),
                     "malformed JSON" + in + ": " + parse_error_detail(e.what()));
  } catch (const Json::out_of_range& e) {
    // Number overflow such as 1e400: the message quotes the number.
    const std::string what = e.what();
    const std::size_t open = what.find('\'');
    const std::size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
    const std::string token =
        close == std::string::npos ? "" : what.substr(open + 1, close - open - 1);
    throw InputError("spec", shortened(token, 60),
                     fmt::format("number is not finite as a double ({}){}",
                                 position_of(text, token), in));
  }
}

void reject_unknown_keys(const Json& object, const std::vector<std::string>& valid,
                         const std::string& prefix) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const auto& name : valid) known = known || key == name;
    if (!known) {
      throw InputError(prefix + key, json_value_text(value), unknown_key_message(key, valid));
    }
  }
}

std::string parse_name(const Json& root) {
  if (!root.contains("name")) {
    throw InputError("name", "(missing)", "a spec needs a name (it names the campaign)");
  }
  const Json& name = root["name"];
  if (!name.is_string()) {
    throw InputError("name", json_value_text(name), "must be a string");
  }
  const std::string text = name.get<std::string>();
  if (text.size() > kMaxNameLength) {
    throw InputError("name", json_value_text(name),
                     fmt::format("is {} characters long, more than {} (it becomes a folder "
                                 "name, and longer ones break file names derived from it)",
                                 text.size(), kMaxNameLength));
  }
  bool safe = !text.empty() && text != "." && text != "..";
  for (char c : text) {
    safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ||
                    c == '-');
  }
  if (!safe) {
    throw InputError("name", json_value_text(name),
                     "may only contain letters, digits, '_', '.' and '-' (it becomes a "
                     "folder name), and may not be '.' or '..'");
  }
  return text;
}

int parse_replicas(const Json& root) {
  if (!root.contains("replicas")) return 1;
  const Json& replicas = root["replicas"];
  const std::string text = json_value_text(replicas);
  if (!replicas.is_number()) {
    throw InputError("replicas", text, "must be an integer >= 1");
  }
  const double x = replicas.get<double>();
  if (!std::isfinite(x) || x != std::floor(x) || x < 1 ||
      x > static_cast<double>(kMaxCampaignPoints)) {
    throw InputError("replicas", text,
                     fmt::format("must be an integer >= 1 and <= {}", kMaxCampaignPoints));
  }
  return static_cast<int>(x);
}

const Json& require_object(const Json& root, const std::string& key) {
  const Json& object = root[key];
  if (!object.is_object()) {
    throw InputError(key, json_value_text(object),
                     fmt::format("must be an object of key: value, not a {}",
                                 object.type_name()));
  }
  return object;
}

std::vector<SweepAxis> parse_sweep(const Json& sweep) {
  reject_unknown_keys(sweep, parameter_key_names(), "sweep.");
  std::vector<SweepAxis> axes;
  for (const auto& [name, list] : sweep.items()) {
    const std::string field = "sweep." + name;
    if (!list.is_array()) {
      throw InputError(field, json_value_text(list),
                       fmt::format("must be a list of values, not a {}", list.type_name()));
    }
    if (list.empty()) {
      throw InputError(field, "[]", "an empty sweep list gives no points; remove the key "
                                    "or give at least one value");
    }
    SweepAxis axis{name, {}};
    const ParameterKey& key = *find_parameter_key(name);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_field = fmt::format("{}[{}]", field, i);
      const ParameterValue value = parse_parameter_value(key, list[i], item_field);
      for (const auto& earlier : axis.values) {
        if (earlier == value) {
          throw InputError(item_field, json_value_text(list[i]),
                           "value already in this sweep list (it would repeat points)");
        }
      }
      axis.values.push_back(value);
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// The chain key: a string naming a parameter key (validate_campaign_points checks that it
// is swept and fits the points' control); "phi" when not given.
std::string parse_chain(const Json& root) {
  if (!root.contains("chain")) return "phi";
  const Json& chain = root["chain"];
  if (!chain.is_string())
    throw InputError("chain", json_value_text(chain),
                     "must be the name of a swept key, such as \"phi\"");
  const std::string key = chain.get<std::string>();
  if (!find_parameter_key(key))
    throw InputError("chain", json_value_text(chain),
                     unknown_key_message(key, parameter_key_names()));
  return key;
}

CampaignSpec parse_spec(const std::string& text, const std::string& source) {
  const Json root = parse_json(text, source);
  if (!root.is_object()) {
    throw InputError("spec", json_value_text(root),
                     fmt::format("a spec is a JSON object, not a {}", root.type_name()));
  }
  reject_unknown_keys(root, kTopLevelKeys, "");

  CampaignSpec spec;
  spec.name = parse_name(root);
  if (root.contains("description")) {
    if (!root["description"].is_string()) {
      throw InputError("description", json_value_text(root["description"]),
                       "must be a string");
    }
    spec.description = root["description"].get<std::string>();
  }
  spec.replicas = parse_replicas(root);

  if (!root.contains("base")) {
    throw InputError("base", "(missing)", "a spec needs a base object of parameter values");
  }
  const Json& base = require_object(root, "base");
  reject_unknown_keys(base, parameter_key_names(), "base.");
  for (const auto& [name, value] : base.items()) {
    set_parameter(spec.base, name,
                  parse_parameter_value(*find_parameter_key(name), value, "base." + name));
  }
  if (root.contains("sweep")) spec.sweep = parse_sweep(require_object(root, "sweep"));
  spec.chain = parse_chain(root);

  for (const auto& key : parameter_keys()) {
    if (!key.required || base.contains(key.name) || root.value("sweep", Json::object())
                                                         .contains(key.name)) {
      continue;
    }
    throw InputError(std::string("base.") + key.name, "(missing)",
                     fmt::format("required key '{}' is missing; set it in base or sweep",
                                 key.name));
  }
  validate_campaign_points(spec);
  return spec;
}

}  // namespace

CampaignSpec parse_campaign_spec(const std::string& text) { return parse_spec(text, ""); }

CampaignSpec parse_campaign_spec(const std::string& text, const std::string& source) {
  return parse_spec(text, source);
}

CampaignSpec load_campaign_spec(const std::string& path) {
  return parse_spec(read_spec_file(path), path);
}

}  // namespace rheo
