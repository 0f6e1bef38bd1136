// A task (paper, Section II-C and II-D): a goal and a set of objects, each an instance of a
// class with one value per parameter of that class. Tasks are immutable values; an env is built
// from one and owns only its episode state.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/json.h"
#include "base/json_parse.h"
#include "oomdp/domain.h"

namespace lfgen::oomdp {

// Most objects a task may hold (a spec's target, a task file). Every sampler, mapping and env
// walks a task's objects; the shipped tasks have 5.
inline constexpr int kMaxObjects = 1000;
// The reader's limits for a document of tasks (a task file, a curriculum, a task from Python):
// no object of it may have more members than a task may hold objects (an object's parameters
// are fewer: kMaxParameters, oomdp/spec.h), so that a task of 400,000 objects is refused as soon as
// its 1001st is read, not after all of them.
inline constexpr JsonLimits kTaskJsonLimits{kMaxObjects, "a task holds at most 1000 objects"};

// An object: its name in the task (e.g. "arena"), its class (e.g. "wall") and its parameter
// values, by parameter name. Values are doubles; integer parameters hold integral doubles.
struct Object {
  std::string name;
  std::string cls;
  std::vector<std::pair<std::string, double>> values;  // in the class's parameter order

  // Throws lfgen::Error when the object has no such parameter.
  double get(const std::string& param) const;
  bool has(const std::string& param) const;
  bool operator==(const Object&) const = default;
};

class Task {
 public:
  Task() = default;
  Task(std::string goal, std::vector<Object> objects);

  const std::string& goal() const { return goal_; }
  const std::vector<Object>& objects() const { return objects_; }
  // nullptr when the task has no object of that name.
  const Object* find(const std::string& object) const;
  // Throws lfgen::Error naming the task's objects.
  const Object& get(const std::string& object) const;
  // Value of `object.param`; throws lfgen::Error when missing.
  double value(const std::string& object, const std::string& param) const;
  // Sum of `param` over all objects of class `cls` (0 when there is none): e.g. the number of
  // trees, whatever the objects holding them are called.
  double class_total(const std::string& cls, const std::string& param) const;
  // The first object of class `cls`, or nullptr.
  const Object* first_of_class(const std::string& cls) const;

  // A copy with one value or the goal changed.
  Task with_value(const std::string& object, const std::string& param, double v) const;
  Task with_goal(std::string goal) const;

  // Checks the task against a domain: a known goal, objects of known classes, every parameter
  // present, of the right type and inside its range, no unknown parameter. Throws lfgen::Error
  // naming the first problem; `what` prefixes the message (e.g. the file it came from).
  void validate(const Domain& domain, const std::string& what = "task") const;

  // Compact one-line description, e.g. "craft arena(width=12,height=12) trees(count=4)".
  std::string describe() const;

  bool operator==(const Task&) const = default;

 private:
  std::string goal_;
  std::vector<Object> objects_;
};

// JSON: {"goal": "...", "objects": {NAME: {"class": "...", PARAM: VALUE, ...}}}
void to_json(Json& j, const Task& t);
// Throws lfgen::Error naming the problem (not an object, a missing or non-string goal or
// class, a key other than "goal" and "objects", a value that is not a number, more than
// kMaxObjects objects).
Task task_from_json(const Json& j);
// A task file's text -> Task; `name` (the file) prefixes every message. The fuzz target
// fuzz/task_fuzz.cc calls this.
Task parse_task(std::string_view json_text, const std::string& name);
// Reads a task file; throws lfgen::Error naming the file on a missing file or bad JSON.
Task load_task(const std::string& path);

}  // namespace lfgen::oomdp
