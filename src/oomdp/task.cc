#include "oomdp/task.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"

namespace lfgen::oomdp {

double Object::get(const std::string& param) const {
  for (const auto& [k, v] : values) {
    if (k == param) return v;
  }
  throw Error(fmt::format("object {} (class {}) has no parameter {}", quote(name), escape(cls),
                          quote(param)));
}

bool Object::has(const std::string& param) const {
  for (const auto& kv : values) {
    if (kv.first == param) return true;
  }
  return false;
}

Task::Task(std::string goal, std::vector<Object> objects)
    : goal_(std::move(goal)), objects_(std::move(objects)) {}

const Object* Task::find(const std::string& object) const {
  for (const auto& o : objects_) {
    if (o.name == object) return &o;
  }
  return nullptr;
}

const Object& Task::get(const std::string& object) const {
  if (const auto* o = find(object)) return *o;
  std::string names;
  for (const auto& o : objects_) names += (names.empty() ? "" : ", ") + escape(o.name);
  throw Error(fmt::format("the task has no object {}; its objects are: {}", quote(object), names));
}

double Task::value(const std::string& object, const std::string& param) const {
  return get(object).get(param);
}

double Task::class_total(const std::string& cls, const std::string& param) const {
  double total = 0.0;
  for (const auto& o : objects_) {
    if (o.cls == cls && o.has(param)) total += o.get(param);
  }
  return total;
}

const Object* Task::first_of_class(const std::string& cls) const {
  for (const auto& o : objects_) {
    if (o.cls == cls) return &o;
  }
  return nullptr;
}

Task Task::with_value(const std::string& object, const std::string& param, double v) const {
  Task t = *this;
  for (auto& o : t.objects_) {
    if (o.name != object) continue;
    for (auto& kv : o.values) {
      if (kv.first == param) {
        kv.second = v;
        return t;
      }
    }
  }
  throw Error(fmt::format("the task has no parameter {}", quote(object + "." + param)));
}

Task Task::with_goal(std::string goal) const {
  Task t = *this;
  t.goal_ = std::move(goal);
  return t;
}

void Task::validate(const Domain& domain, const std::string& what) const {
  if (!domain.has_goal(goal_)) {
    std::string goals;
    for (const auto& g : domain.goals()) goals += (goals.empty() ? "" : ", ") + escape(g);
    throw Error(fmt::format("{}: goal {} is not one of the domain's goals: {}", escape(what),
                            quote(goal_), goals));
  }
  for (const auto& o : objects_) {
    const ObjectClass* c = domain.find_class(o.cls);
    if (c == nullptr) {
      std::string names;
      for (const auto& k : domain.classes()) names += (names.empty() ? "" : ", ") + escape(k.name);
      throw Error(fmt::format("{}: object {} has unknown class {}; the classes are: {}",
                              escape(what), quote(o.name), quote(o.cls), names));
    }
    for (const auto& [k, v] : o.values) {
      if (c->find(k) == nullptr) {
        throw Error(fmt::format("{}: object {} has parameter {}, which class {} does not have",
                                escape(what), quote(o.name), quote(k), quote(o.cls)));
      }
    }
    for (const auto& p : c->parameters) {
      if (!o.has(p.name)) {
        throw Error(fmt::format(
            "{}: object {} (class {}) lacks parameter {}; give it a value in {}", escape(what),
            quote(o.name), escape(o.cls), quote(p.name), p.range.describe()));
      }
      const double v = o.get(p.name);
      if (!p.range.contains(v)) {
        const bool wrong_type = p.range.is_integral() && std::isfinite(v) && v != std::floor(v);
        throw Error(fmt::format(
            "{}: {}.{} = {} is {}; valid: {}", escape(what), escape(o.name), escape(p.name), v,
            wrong_type ? "not an integer" : "outside its range", p.range.describe()));
      }
    }
  }
}

std::string Task::describe() const {
  std::string s = goal_;
  for (const auto& o : objects_) {
    s += " " + o.name + "(";
    for (std::size_t i = 0; i < o.values.size(); ++i) {
      if (i > 0) s += ",";
      s += fmt::format("{}={}", o.values[i].first, o.values[i].second);
    }
    s += ")";
  }
  return s;
}

void to_json(Json& j, const Task& t) {
  j = Json::object();
  j["goal"] = t.goal();
  Json objs = Json::object();
  for (const auto& o : t.objects()) {
    Json oj = Json::object();
    oj["class"] = o.cls;
    for (const auto& [k, v] : o.values) oj[k] = number_json(v);
    objs[o.name] = oj;
  }
  j["objects"] = objs;
}

Task task_from_json(const Json& j) {
  if (!j.is_object() || !j.contains("goal") || !j.contains("objects") ||
      !j.at("objects").is_object()) {
    throw Error(
        "a task must be {\"goal\": \"...\", \"objects\": {NAME: {\"class\": \"...\", PARAM: "
        "VALUE}}}");
  }
  for (const auto& [key, value] : j.items()) {
    if (key != "goal" && key != "objects") {
      const char* note =
          key == "fidelity" ? " (a curriculum says its fidelity once, at its top level)" : "";
      throw Error(fmt::format(
          "a task has the key {}, which tasks do not have; valid: \"goal\", \"objects\"{}",
          quote(key), note));
    }
  }
  if (!j.at("goal").is_string()) throw Error("a task's \"goal\" must be a string");
  if (j.at("objects").size() > static_cast<std::size_t>(kMaxObjects)) {
    throw Error(fmt::format("a task holds {} objects, more than the {} a task may hold",
                            j.at("objects").size(), kMaxObjects));
  }
  std::vector<Object> objects;
  for (const auto& [name, oj] : j.at("objects").items()) {
    if (!oj.is_object() || !oj.contains("class") || !oj.at("class").is_string()) {
      throw Error(fmt::format("task object {} needs \"class\": \"...\"", quote(name)));
    }
    Object o{name, oj.at("class").get<std::string>(), {}};
    for (const auto& [k, v] : oj.items()) {
      if (k == "class") continue;
      if (!v.is_number()) {
        throw Error(
            fmt::format("task object {}: parameter {} must be a number", quote(name), quote(k)));
      }
      o.values.emplace_back(k, v.get<double>());
    }
    objects.push_back(std::move(o));
  }
  return {j.at("goal").get<std::string>(), std::move(objects)};
}

Task parse_task(std::string_view json_text, const std::string& name) {
  const std::string what = "task file " + quote(name);
  const Json j = parse_json(json_text, what, kTaskJsonLimits);
  try {
    return task_from_json(j);
  } catch (const Error& e) {
    throw Error(what + ": " + e.what());
  }
}

Task load_task(const std::string& path) {
  return parse_task(read_file(path, kMaxInputFileBytes), path);
}

}  // namespace lfgen::oomdp
