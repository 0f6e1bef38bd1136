// The HF teacher's side of train() (internal to src/rl/train.cc; TrainTask::mix, rl/train.h):
// the teacher of a mixed task, its batch's slot envs, its state in checkpoints and teacher.json.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/random.h"
#include "rl/teacher.h"
#include "rl/teacher_env.h"
#include "rl/train.h"

namespace lfgen::rl::training {

// config.json's record of a task's teacher: its config and its sources' records.
inline Json mix_record(const TaskMix& mix) {
  Json sources = Json::array();
  for (const auto& m : mix.sources) sources.push_back(m.record);
  return Json{{"config", mix.teacher.to_json()}, {"sources", sources}};
}

class TeacherRun {
 public:
  // The teacher of `target` (whose mix is set), from `state` (TaskTeacher::to_json; null: new).
  TeacherRun(const TrainTask& target, std::uint64_t run_seed, const Json& state) {
    for (const auto& s : target.mix->sources) tasks_.push_back(&s);
    tasks_.push_back(&target);
    std::vector<int> limits;
    for (const TrainTask* t : tasks_) {
      LFGEN_CHECK(t->make_env);
      limits.push_back(t->make_env()->max_episode_steps());
    }
    TeacherConfig c = target.mix->teacher;
    c.seed = derive_seed(run_seed, 0x7EAC);
    teacher_ = TaskTeacher(std::move(c), std::move(limits));
    if (!state.is_null()) teacher_.load_json(state);
  }

  TaskTeacher& teacher() { return teacher_; }
  int target() const { return teacher_.target(); }
  const TrainTask& task(int i) const { return *tasks_[i]; }

  // Forgets the slots of the batch being replaced (call before making the next one's).
  void begin_batch() { slots_.clear(); }
  // One slot env for the next batch, from one env of every task (each readied by `ready`).
  template <class Ready>
  std::unique_ptr<env::Env> make_slot(const Ready& ready) {
    std::vector<std::unique_ptr<env::Env>> envs;
    envs.reserve(tasks_.size());
    for (const TrainTask* t : tasks_) {
      envs.push_back(t->make_env());
      ready(*t, *envs.back());
    }
    TeacherSlot* slot = nullptr;
    auto e = make_teacher_env(std::move(envs), &teacher_, &slot);
    slots_.push_back(slot);
    return e;
  }
  // The task of slot i's last ended episode.
  int ended_task(int slot) const { return slots_[slot]->ended_task(); }
  // The batch goes: every running episode is dropped.
  void drop_running() {
    for (TeacherSlot* s : slots_) s->drop_running();
  }

  // teacher.json's content.
  Json report() const {
    std::vector<std::string> names;
    for (const TrainTask* t : tasks_) names.push_back(t->name);
    return teacher_.report(names);
  }

 private:
  std::vector<const TrainTask*> tasks_;  // the sources, then the target
  TaskTeacher teacher_;
  std::vector<TeacherSlot*> slots_;  // the current batch's (owned by its VecEnv)
};

}  // namespace lfgen::rl::training
