#include "experiment/lf_priced.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "curriculum/beam_search.h"
#include "curriculum/curriculum.h"
#include "experiment/fidelity.h"

namespace lfgen::experiment {

std::shared_ptr<const curriculum::CostModel> load_priced_cost_model(
    const ExperimentConfig& cfg, const curriculum::TaskSpace& space) {
  if (!cfg.has(Condition::kLfPriced)) return nullptr;
  try {
    // A fidelity report (fidelity.json: its "tasks") is fitted here, as lfgen fidelity would.
    const Json j = parse_json(read_file(cfg.cost_model, kMaxInputFileBytes), quote(cfg.cost_model));
    auto m = std::make_shared<const curriculum::CostModel>(
        j.is_object() && j.contains("tasks")
            ? curriculum::fit_cost_model(cost_evidence(j, space.lf_target()), space.lf().lf_domain)
            : curriculum::load_cost_model(cfg.cost_model));
    curriculum::check_cost_model_covers(*m, space);
    return m;
  } catch (const Error& e) {
    throw Error(fmt::format("{}: cost_model: {}", cfg.path, e.what()));
  }
}

Json priced_searches_json(const std::map<std::uint64_t, Json>& searches, Json& timing,
                          long long& lf_steps, double& lf_wall) {
  Json priced = Json::object();
  for (const auto& [seed, j] : searches) {
    const long long steps = j.at("search").value("total_steps", 0LL);
    lf_steps += steps;
    priced[fmt::format("seed_{}", seed)] = Json{{"score", j.value("score", 0LL)},
                                                {"lf_steps", steps},
                                                {"predicted_hf_steps", j.value("hf_cost", 0.0)},
                                                {"no_curriculum", j.value("no_curriculum", false)},
                                                {"tasks", j.at("tasks")}};
    const Json cost = j.value("cost", Json(nullptr));
    if (cost.is_object()) {
      lf_wall += cost.value("wall_seconds", 0.0);
      timing[fmt::format("lf_priced_search_seed_{}", seed)] = cost;
    }
  }
  return priced;
}

std::string priced_searches_markdown(const std::map<std::uint64_t, Json>& searches, bool once) {
  std::string md;
  for (const auto& [seed, j] : searches) {
    std::string tasks;
    for (const auto& t : curriculum::curriculum_from_json(j).sources()) {
      tasks += t.describe() + " -> ";
    }
    md += fmt::format("\nLF priced curriculum{}: {}target (predicted {:.0f} HF steps){}.\n",
                      once ? "" : fmt::format(" (seed {})", seed), tasks, j.value("hf_cost", 0.0),
                      j.value("no_curriculum", false)
                          ? "; no curriculum pays: lf_priced trains from scratch"
                          : "");
  }
  return md;
}

}  // namespace lfgen::experiment
