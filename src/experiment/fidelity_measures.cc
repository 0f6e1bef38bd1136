// The fidelity report's measures (fidelity.h): qualification, transfer gains, the search's ranks
// and the transfer agreement.
#include <cmath>

#include "base/error.h"
#include "experiment/fidelity.h"

namespace lfgen::experiment {

Measured steps_to_threshold(const RunMetrics& m) {
  if (m.censored) return std::nullopt;
  return static_cast<double>(m.time_to_threshold);
}

Measured curriculum_cost(const RunMetrics& m) {
  if (m.censored) return std::nullopt;
  return static_cast<double>(m.time_to_threshold_with_offset());
}

TransferGain transfer_gain(const RunMetrics& with_source, const Measured& scratch,
                           double target_success) {
  TransferGain g;
  g.cost = curriculum_cost(with_source);
  g.helps = qualified_fraction({{g.cost, scratch}}) == 1.0;
  if (g.cost && scratch) {
    g.gain_steps = *scratch - *g.cost;
    if (*scratch > 0) g.ratio = *g.cost / *scratch;
  }
  g.target_success = target_success;
  g.steps = with_source.offset + with_source.time_to_threshold;
  return g;
}

std::vector<Measured> search_ranks(const std::vector<TransferGain>& gains) {
  // beam_search.cc's better(), without its node-id tie break: equal pairs tie.
  auto better = [](const TransferGain& a, const TransferGain& b) {
    if (a.cost.has_value() != b.cost.has_value()) return a.cost.has_value();
    if (a.cost) return *a.cost < *b.cost;
    if (a.target_success != b.target_success) return a.target_success > b.target_success;
    return a.steps < b.steps;
  };
  std::vector<Measured> out;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    double above = 0, equal = 0;
    for (std::size_t j = 0; j < gains.size(); ++j) {
      if (better(gains[j], gains[i])) {
        ++above;
      } else if (!better(gains[i], gains[j])) {
        ++equal;  // i itself included
      }
    }
    out.push_back(above + (equal + 1.0) / 2.0);
  }
  return out;
}

TransferAgreement transfer_agreement(const std::vector<TransferGain>& lf,
                                     const std::vector<TransferGain>& hf, std::uint64_t seed) {
  LFGEN_CHECK(lf.size() == hf.size());
  TransferAgreement a;
  std::vector<Measured> hf_cost;
  for (std::size_t i = 0; i < lf.size(); ++i) {
    hf_cost.push_back(hf[i].cost);
    a.lf_helps += lf[i].helps ? 1 : 0;
    a.hf_helps += hf[i].helps ? 1 : 0;
    a.agree += lf[i].helps == hf[i].helps ? 1 : 0;
  }
  // Gain = scratch - cost with one scratch per fidelity: the gains rank in the reverse order of
  // the costs (in LF of the search's ranks), so their rho is the costs'.
  a.rho = spearman_with_interval(search_ranks(lf), hf_cost, seed);
  return a;
}

double qualified_fraction(const std::vector<FidelityPair>& pairs) {
  if (pairs.empty()) return std::nan("");
  int faster = 0;
  for (const auto& p : pairs) {
    if (p.lf && (!p.hf || *p.lf < *p.hf)) ++faster;
  }
  return static_cast<double>(faster) / static_cast<double>(pairs.size());
}

}  // namespace lfgen::experiment
