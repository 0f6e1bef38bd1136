// The HF teacher conditions (teacher_lf, teacher_uniform; experiment/experiment_config.h): which
// tasks the teacher draws from and with what prior. The tasks are the LF search's top m source
// tasks, then the LF target, mapped to HF as the lf_curriculum condition maps its curriculum
// (curriculum::transfer, exact); the run is one HF training run whose episodes each draw their
// task (rl/train.h, TrainTask::mix; rl/teacher.h).
//
// Ranking: every node of the search with at least one source contributes its last source task
// (the one the search tried at that node); nodes rank as the search ranks them
// (curriculum::ranks_before: the order that picks its beam and the HF race's candidates), and a
// task takes the rank of its best node. The top m distinct tasks are the teacher's sources (fewer
// when the search tried fewer). teacher_lf's prior weights are m - r for the source of rank r
// (0 the best) and 1 for the target; teacher_uniform's are all 1.
//
// Time to threshold: the run's steps are every HF step of every task (the target's and the
// sources', interleaved), so the record's offset is 0 and its time to threshold, with the
// metrics of experiment/metrics.h unchanged, counts them all up to the step where the target's
// criterion first holds. summary.json reports, per teacher run, teacher.json (the draws,
// episodes, successes and HF steps per task) and source_steps_hf (the HF steps on source tasks).
#pragma once

#include <string>
#include <vector>

#include "base/json.h"
#include "curriculum/curriculum.h"
#include "experiment/campaign.h"
#include "experiment/experiment_config.h"
#include "oomdp/task.h"
#include "rl/teacher.h"

namespace lfgen::experiment {

// The top `m` source tasks (LF) of a search's curriculum.json (`search.nodes`), best first.
// Throws lfgen::Error for a damaged file.
std::vector<oomdp::Task> top_source_tasks(const Json& search, int m);

// The teacher's tasks as an LF curriculum: the top `m` sources of `search`, then `lf_target`.
curriculum::Curriculum teacher_tasks(const Json& search, int m, const oomdp::Task& lf_target);

// The teacher's config for `condition` with `sources` source tasks; `default_cap`: the cap when
// the keys leave it unset.
rl::TeacherConfig teacher_config(const TeacherKeys& keys, Condition condition, int sources,
                                 long long default_cap);

// Makes `run` (a curriculum's HF run: sources, then the target) the teacher's run of `condition`:
// one task, the target, whose mix holds the sources; `default_cap` as in teacher_config.
void make_teacher_run(StageRun& run, const TeacherKeys& keys, Condition condition,
                      long long default_cap);

// A teacher run's report, when `run_dir` holds its teacher.json: `entry` (its summary.json
// record) gets "teacher" (the file) and "source_steps_hf", and `md` a line "LABEL: TASK: N draws,
// S HF steps; ...; target: ..." (after a heading, for the first).
void add_teacher_report(const std::string& run_dir, const std::string& label, Json& entry,
                        std::string& md);

}  // namespace lfgen::experiment
