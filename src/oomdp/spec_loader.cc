// Spec loading: YAML -> Spec, with every key checked. Each refusal names the file, the line, the
// key and what would be valid, so that a user can mend the spec without reading lfgen's code.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"
#include "base/yaml_reader.h"
#include "oomdp/lf_dynamics_reader.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {

using yaml::Reader;

namespace {

Range read_range(const Reader& r, const YAML::Node& node, const std::string& key) {
  const bool has_values = node["values"].IsDefined();
  const bool has_range = node["range"].IsDefined();
  if (has_values == has_range) {
    r.fail(node, key,
           "give exactly one of range: [lo, hi] (continuous, or integer: true) and "
           "values: [v1, v2, ...] (a discrete set)");
  }
  try {
    if (has_values) {
      const YAML::Node vals = node["values"];
      if (!vals.IsSequence()) r.fail(vals, key + ".values", "must be a list, e.g. [0, 1, 2]");
      if (vals.size() == 0) {
        r.fail(vals, key + ".values", "the discrete set is empty; list at least one value");
      }
      if (node["integer"].IsDefined()) {
        r.fail(node["integer"], key + ".integer", "applies to range: [lo, hi] only");
      }
      if (vals.size() > static_cast<std::size_t>(kMaxDiscreteValues)) {
        r.fail(vals, key + ".values",
               fmt::format("lists {} values, more than the {} a discrete set may hold; use "
                           "range: [lo, hi], integer: true for a long run of integers",
                           vals.size(), kMaxDiscreteValues));
      }
      std::vector<double> v;
      std::set<double> seen;
      for (const auto& x : vals) {
        const double d = r.number(x, key + ".values");
        if (!seen.insert(d).second)
          r.fail(x, key + ".values", fmt::format("{} is listed twice", d));
        v.push_back(d);
      }
      return Range::discrete(std::move(v));
    }
    const YAML::Node rg = node["range"];
    if (!rg.IsSequence() || rg.size() != 2) {
      r.fail(rg, key + ".range", "must be [lo, hi]");
    }
    const bool integer =
        node["integer"].IsDefined() && r.boolean(node["integer"], key + ".integer");
    if (integer) {
      const long long lo = r.integer(rg[0], key + ".range");
      const long long hi = r.integer(rg[1], key + ".range");
      if (lo > hi) r.fail(rg, key + ".range", fmt::format("lo {} > hi {}; write [lo, hi]", lo, hi));
      return Range::integer(lo, hi);
    }
    const double lo = r.number(rg[0], key + ".range");
    const double hi = r.number(rg[1], key + ".range");
    if (lo > hi) r.fail(rg, key + ".range", fmt::format("lo {} > hi {}; write [lo, hi]", lo, hi));
    return Range::continuous(lo, hi);
  } catch (const Error&) {
    throw;
  }
}

std::vector<ObjectClass> read_classes(const Reader& r, const YAML::Node& node) {
  r.require_map(node, "classes", "e.g. classes: {wall: {width: {range: [1.0, 3.0], unit: m}}}");
  if (node.size() > static_cast<std::size_t>(kMaxClasses)) {
    r.fail(node, "classes",
           fmt::format("{} classes, more than the {} a spec may define", node.size(), kMaxClasses));
  }
  std::vector<ObjectClass> classes;
  std::set<std::string> names;
  for (const auto& ckv : node) {
    const auto cname = r.key(ckv.first, "classes");
    const std::string ckey = "classes." + cname;
    if (!names.insert(cname).second) r.fail(ckv.first, ckey, "class defined twice; define it once");
    const YAML::Node params = ckv.second;
    if (!params.IsMap()) r.fail(params, ckey, "must map parameter names to ranges");
    if (params.size() > static_cast<std::size_t>(kMaxParameters)) {
      r.fail(params, ckey,
             fmt::format("{} parameters, more than the {} a class may have", params.size(),
                         kMaxParameters));
    }
    ObjectClass c{cname, {}};
    std::set<std::string> pnames;
    for (const auto& pkv : params) {
      const auto pname = r.key(pkv.first, ckey);
      const std::string pkey = ckey + "." + pname;
      if (!pnames.insert(pname).second) {
        r.fail(pkv.first, pkey, "parameter defined twice; define it once");
      }
      if (pname == "class")
        r.fail(pkv.first, pkey, "'class' is reserved; name the parameter otherwise");
      const YAML::Node pn = pkv.second;
      if (!pn.IsMap()) r.fail(pn, pkey, "must be {range: [lo, hi], unit: ..} or {values: [..]}");
      r.check_keys(pn, pkey, {"range", "values", "integer", "unit"});
      Range range = read_range(r, pn, pkey);
      std::string unit = pn["unit"].IsDefined() ? r.string(pn["unit"], pkey + ".unit") : "";
      c.parameters.push_back({pname, std::move(range), std::move(unit)});
    }
    classes.push_back(std::move(c));
  }
  return classes;
}

ParamRef read_ref(const Reader& r, const YAML::Node& node, const std::string& key,
                  const Domain& domain) {
  const std::string s = r.string(node, key);
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size()) {
    r.fail(node, key,
           fmt::format("{} must name a parameter as class.parameter, e.g. wall.width", quote(s)));
  }
  ParamRef ref{s.substr(0, dot), s.substr(dot + 1)};
  const ObjectClass* c = domain.find_class(ref.cls);
  if (c == nullptr) {
    std::vector<std::string> names;
    for (const auto& k : domain.classes()) names.push_back(k.name);
    r.fail(node, key,
           fmt::format("{} names no class; the classes are: {}", quote(ref.cls), join(names)));
  }
  if (c->find(ref.param) == nullptr) {
    std::vector<std::string> names;
    for (const auto& p : c->parameters) names.push_back(ref.cls + "." + p.name);
    r.fail(node, key,
           fmt::format("{} names no parameter; the parameters of {} are: {}", quote(s),
                       escape(ref.cls), join(names)));
  }
  return ref;
}

Task read_target(const Reader& r, const YAML::Node& node, const Domain& domain) {
  r.require_map(node, "target", "e.g. target: {goal: craft, objects: {...}}");
  r.check_keys(node, "target", {"goal", "objects"});
  const YAML::Node g = r.require(node, "goal", "target", "give the target task's goal");
  const std::string goal = r.string(g, "target.goal");
  if (!domain.has_goal(goal)) {
    r.fail(g, "target.goal",
           fmt::format("{} is not in goals; valid: {}", quote(goal), join(domain.goals())));
  }
  const YAML::Node objs = r.require(node, "objects", "target", "list the target's objects");
  r.require_map(objs, "target.objects", "e.g. objects: {arena: {class: wall, width: 3.0}}");
  if (objs.size() > static_cast<std::size_t>(kMaxObjects)) {
    r.fail(objs, "target.objects",
           fmt::format("{} objects, more than the {} a task may hold", objs.size(), kMaxObjects));
  }
  std::vector<Object> objects;
  std::set<std::string> names;
  for (const auto& okv : objs) {
    const auto oname = r.key(okv.first, "target.objects");
    const std::string okey = "target.objects." + oname;
    if (!names.insert(oname).second) r.fail(okv.first, okey, "object defined twice");
    const YAML::Node on = okv.second;
    if (!on.IsMap()) r.fail(on, okey, "must be {class: CLASS, PARAM: VALUE, ...}");
    const YAML::Node cn = r.require(on, "class", okey, "name the object's class");
    const std::string cname = r.string(cn, okey + ".class");
    const ObjectClass* c = domain.find_class(cname);
    if (c == nullptr) {
      std::vector<std::string> cs;
      for (const auto& k : domain.classes()) cs.push_back(k.name);
      r.fail(cn, okey + ".class",
             fmt::format("unknown class {}; the classes are: {}", quote(cname), join(cs)));
    }
    std::vector<std::string> allowed{"class"};
    for (const auto& p : c->parameters) allowed.push_back(p.name);
    r.check_keys(on, okey, allowed);
    Object o{oname, cname, {}};
    for (const auto& p : c->parameters) {
      const YAML::Node vn = on[p.name];
      const std::string vkey = okey + "." + p.name;
      if (!vn.IsDefined() || vn.IsNull()) {
        r.fail(on, vkey,
               fmt::format("missing; class {} needs a value for {} in {}", escape(cname),
                           escape(p.name), p.range.describe()));
      }
      const double v = r.number(vn, vkey);
      if (p.range.is_integral() && v != std::floor(v)) {
        r.fail(
            vn, vkey,
            fmt::format("{} is not an integer; valid: {}", quote(vn.Scalar()), p.range.describe()));
      }
      if (!p.range.contains(v)) {
        r.fail(vn, vkey,
               fmt::format("{} is outside its range; valid: {}", quote(vn.Scalar()),
                           p.range.describe()));
      }
      o.values.emplace_back(p.name, v);
    }
    objects.push_back(std::move(o));
  }
  return {goal, std::move(objects)};
}

LfGenConfig read_lf_gen(const Reader& r, const YAML::Node& node, const Domain& domain) {
  r.require_map(node, "lf_gen",
                "e.g. lf_gen: {max_cardinality: 10, discretization: {wall.width: 0.25}}");
  r.check_keys(node, "lf_gen", {"max_cardinality", "discretization"});
  LfGenConfig cfg;
  const YAML::Node n = r.require(node, "max_cardinality", "lf_gen",
                                 "give n, the largest parameter cardinality kept as is (e.g. 10)");
  const double nv = r.number(n, "lf_gen.max_cardinality");
  if (nv != std::floor(nv) || nv < 1 || nv > 1e9) {
    r.fail(n, "lf_gen.max_cardinality",
           fmt::format("{} must be a positive integer (at most 1e9)", quote(n.Scalar())));
  }
  cfg.max_cardinality = static_cast<int>(nv);
  const YAML::Node disc = node["discretization"];
  if (disc.IsDefined() && !disc.IsNull()) {
    r.require_map(disc, "lf_gen.discretization",
                  "map class.parameter to X, e.g. {wall.width: 0.25}");
    std::set<std::string> seen;
    for (const auto& kv : disc) {
      const std::string k = r.key(kv.first, "lf_gen.discretization");
      const std::string key = "lf_gen.discretization." + k;
      if (!seen.insert(k).second) r.fail(kv.first, key, "given twice");
      ParamRef ref = read_ref(r, kv.first, key, domain);
      const double x = r.number(kv.second, key);
      if (x <= 0)
        r.fail(kv.second, key, fmt::format("X = {} must be > 0 (HF units per LF unit)", x));
      // An X that LF_Gen uses (the parameter's cardinality is above n) must leave it two cells.
      const Range& range = domain.get_parameter(ref.cls, ref.param).range;
      if (range.cardinality() > cfg.max_cardinality) {
        if (const std::string why = discretization_problem(range, x); !why.empty()) {
          r.fail(kv.second, key, why);
        }
      }
      cfg.discretization[ref] = x;
    }
  }
  // Every parameter whose range is too large for n needs an X.
  for (const auto& c : domain.classes()) {
    for (const auto& p : c.parameters) {
      if (p.range.cardinality() > cfg.max_cardinality &&
          cfg.discretization.count({c.name, p.name}) == 0) {
        const std::string card = std::isinf(p.range.cardinality())
                                     ? std::string("infinite (continuous)")
                                     : fmt::format("{}", p.range.cardinality());
        r.fail(disc.IsDefined() ? disc : node, "lf_gen.discretization",
               fmt::format("{}.{} has cardinality {} > max_cardinality {} and so needs a "
                           "discretization constant X: add {}.{}: X (HF units per LF unit)",
                           escape(c.name), escape(p.name), card, cfg.max_cardinality,
                           escape(c.name), escape(p.name)));
      }
    }
  }
  return cfg;
}

std::vector<Requirement> read_requirement_set(const Reader& r, const YAML::Node& node,
                                              const std::string& key, const Domain& domain) {
  if (!node.IsMap())
    r.fail(node, key, "must map class.parameter to a minimum, e.g. {tree.count: 2}");
  std::vector<Requirement> reqs;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string k = r.key(kv.first, key);
    if (!seen.insert(k).second) r.fail(kv.first, key + "." + k, "given twice; give it once");
    reqs.push_back(
        {read_ref(r, kv.first, key + "." + k, domain), r.number(kv.second, key + "." + k)});
  }
  return reqs;
}

CurriculumSpec read_curriculum(const Reader& r, const YAML::Node& node, const Domain& domain) {
  CurriculumSpec cs;
  if (!node.IsDefined() || node.IsNull()) return cs;
  r.require_map(node, "curriculum", "see docs/reference.md, 'The spec file'");
  r.check_keys(node, "curriculum",
               {"requires", "non_decreasing", "unique_goals", "beam", "budget"});
  if (const YAML::Node req = node["requires"]; req.IsDefined()) {
    r.require_map(req, "curriculum.requires", "map each goal to its minimum requirements");
    std::set<std::string> seen;
    for (const auto& gkv : req) {
      const std::string goal = r.key(gkv.first, "curriculum.requires");
      const std::string gkey = "curriculum.requires." + goal;
      if (!domain.has_goal(goal)) {
        r.fail(gkv.first, gkey,
               fmt::format("{} is not in goals; valid: {}", quote(goal), join(domain.goals())));
      }
      if (!seen.insert(goal).second) r.fail(gkv.first, gkey, "given twice; give it once");
      GoalRequirements gr;
      const YAML::Node any = gkv.second["any"];
      if (gkv.second.IsMap() && any.IsDefined()) {
        r.check_keys(gkv.second, gkey, {"any"});
        if (!any.IsSequence()) r.fail(any, gkey + ".any", "must be a list of requirement sets");
        for (const auto& alt : any)
          gr.any_of.push_back(read_requirement_set(r, alt, gkey + ".any", domain));
      } else {
        gr.any_of.push_back(read_requirement_set(r, gkv.second, gkey, domain));
      }
      cs.requirements[goal] = std::move(gr);
    }
  }
  if (const YAML::Node nd = node["non_decreasing"]; nd.IsDefined()) {
    if (!nd.IsSequence())
      r.fail(nd, "curriculum.non_decreasing", "must be a list of class.parameter");
    for (const auto& x : nd)
      cs.non_decreasing.push_back(read_ref(r, x, "curriculum.non_decreasing", domain));
  }
  if (const YAML::Node u = node["unique_goals"]; u.IsDefined()) {
    cs.unique_goals = r.boolean(u, "curriculum.unique_goals");
  }
  auto positive = [&](const YAML::Node& parent, const std::string& name, const std::string& where,
                      long long min) {
    const YAML::Node n = parent[name];
    const long long v = r.integer(n, where + "." + name);
    if (v < min) r.fail(n, where + "." + name, fmt::format("{} must be an integer >= {}", v, min));
    return v;
  };
  if (const YAML::Node b = node["beam"]; b.IsDefined()) {
    r.require_map(b, "curriculum.beam", "e.g. beam: {candidates: 15, width: 4, depth: 3}");
    r.check_keys(b, "curriculum.beam", {"candidates", "width", "depth"});
    // Clamped before the int cast; check_search_limits below names the limit.
    auto small = [](long long v) { return static_cast<int>(std::min<long long>(v, 1 << 30)); };
    if (b["candidates"].IsDefined())
      cs.candidates = small(positive(b, "candidates", "curriculum.beam", 1));
    if (b["width"].IsDefined()) cs.beam_width = small(positive(b, "width", "curriculum.beam", 1));
    if (b["depth"].IsDefined()) cs.depth = small(positive(b, "depth", "curriculum.beam", 0));
  }
  if (const std::string why = search_limits_problem(cs.candidates, cs.beam_width, cs.depth);
      !why.empty()) {
    r.fail(node["beam"], "curriculum.beam", why);
  }
  if (const YAML::Node b = node["budget"]; b.IsDefined()) {
    r.require_map(b, "curriculum.budget",
                  "e.g. budget: {source_steps: 200000, target_steps: 1000000}");
    r.check_keys(b, "curriculum.budget", {"source_steps", "target_steps"});
    for (const char* k : {"source_steps", "target_steps"}) {
      if (!b[k].IsDefined()) continue;
      const long long v = positive(b, k, "curriculum.budget", 1);
      if (const std::string why = step_budget_problem(v); !why.empty()) {
        r.fail(b[k], std::string("curriculum.budget.") + k, why);
      }
      (std::string(k) == "source_steps" ? cs.source_steps : cs.target_steps) = v;
    }
  }
  return cs;
}

Spec read_spec(const Reader& r, const YAML::Node& root) {
  if (!root.IsMap())
    r.fail(root, "(top level)",
           "a spec must be a YAML mapping with domain:, goals:, classes:, target:, lf_gen:");
  r.check_keys(root, "",
               {"domain", "envs", "goals", "classes", "target", "lf_gen", "curriculum", "env",
                "lf_dynamics"});
  Spec spec;
  spec.path = r.file();
  const std::string name =
      r.string(r.require(root, "domain", "", "name the domain, e.g. domain: crafter"), "domain");

  std::map<std::string, std::string> envs;
  if (const YAML::Node e = root["envs"]; e.IsDefined()) {
    r.require_map(e, "envs", "e.g. envs: {hf: crafter_turtlebot, lf: crafter_grid}");
    r.check_keys(e, "envs", {"hf", "lf"});
    for (const auto& kv : e) {
      const std::string fid = r.key(kv.first, "envs");
      envs[fid] = r.string(kv.second, "envs." + fid);
    }
  }

  const YAML::Node gn =
      r.require(root, "goals", "", "list the goals, e.g. goals: [navigate, craft]");
  if (!gn.IsSequence() || gn.size() == 0) r.fail(gn, "goals", "must be a non-empty list of names");
  if (gn.size() > static_cast<std::size_t>(kMaxGoals)) {
    r.fail(gn, "goals",
           fmt::format("{} goals, more than the {} a domain may have", gn.size(), kMaxGoals));
  }
  std::vector<std::string> goals;
  for (const auto& g : gn) {
    std::string s = r.string(g, "goals");
    if (std::find(goals.begin(), goals.end(), s) != goals.end())
      r.fail(g, "goals", quote(s) + " is listed twice");
    goals.push_back(std::move(s));
  }

  auto classes = read_classes(r, r.require(root, "classes", "", "define the domain's classes"));
  spec.domain = Domain(name, std::move(envs), std::move(goals), std::move(classes));
  spec.target =
      read_target(r, r.require(root, "target", "", "give the HF target task"), spec.domain);
  spec.lf_gen = read_lf_gen(
      r,
      r.require(root, "lf_gen", "",
                "give LF_Gen's inputs: lf_gen: {max_cardinality: n, discretization: {..}}"),
      spec.domain);
  spec.curriculum = read_curriculum(r, root["curriculum"], spec.domain);
  if (!spec.curriculum.meets_requirements(spec.target)) {
    r.fail(root["target"], "target",
           "the target task does not meet its goal's requirements under curriculum.requires");
  }

  if (const YAML::Node e = root["env"]; e.IsDefined()) {
    r.require_map(e, "env", "e.g. env: {lf: {max_steps: 100}, hf: {max_steps: 600}}");
    r.check_keys(e, "env", {"hf", "lf"});
    for (const auto& fkv : e) {
      const std::string fid = r.key(fkv.first, "env");
      const YAML::Node opts = fkv.second;
      if (!opts.IsMap()) r.fail(opts, "env." + fid, "must map option names to numbers");
      auto& out = spec.env_options[fid];
      std::set<std::string> seen;
      for (const auto& okv : opts) {
        const std::string k = r.key(okv.first, "env." + fid);
        if (!seen.insert(k).second) r.fail(okv.first, "env." + fid + "." + k, "given twice");
        out[k] = r.number(okv.second, "env." + fid + "." + k);
        spec.env_option_lines[fid][k] = okv.first.Mark().line + 1;
      }
    }
  }
  if (const YAML::Node d = root["lf_dynamics"]; d.IsDefined() && !d.IsNull()) {
    spec.lf_dynamics = read_lf_dynamics(r, d, spec.domain);
    // The declaration names its env's options: refuse any other under env: lf: here, so that
    // every command (generate first) refuses it with its line.
    const auto lf = spec.domain.envs().find("lf");
    const YAML::Node e = root["env"];
    const YAML::Node opts = e.IsDefined() && e.IsMap() ? e["lf"] : YAML::Node();
    if (lf != spec.domain.envs().end() && lf->second == "declared_grid" && opts.IsDefined() &&
        opts.IsMap()) {
      const std::vector<std::string> valid = spec.lf_dynamics->option_names();
      for (const auto& okv : opts) {
        const std::string k = okv.first.Scalar();
        if (std::find(valid.begin(), valid.end(), k) == valid.end()) {
          r.fail(okv.first, "env.lf." + k,
                 fmt::format("declared_grid has no option {}; the declaration's options are: {}",
                             quote(k), join(valid)));
        }
      }
    }
  }
  return spec;
}

}  // namespace

bool CurriculumSpec::meets_requirements(const Task& task) const {
  auto it = requirements.find(task.goal());
  if (it == requirements.end() || it->second.any_of.empty()) return true;
  for (const auto& alt : it->second.any_of) {
    bool ok = true;
    for (const auto& req : alt) {
      // A small tolerance so that values mapped from LF (k * v) meet bounds they sit on.
      if (task.class_total(req.ref.cls, req.ref.param) < req.min - 1e-9) ok = false;
    }
    if (ok) return true;
  }
  return false;
}

std::string search_limits_problem(long long candidates, long long beam_width, long long depth) {
  auto over = [](const char* what, long long v, long long limit) {
    return fmt::format("{} = {} is more than lfgen searches (at most {})", what, v, limit);
  };
  if (candidates > kMaxCandidates) return over("candidates", candidates, kMaxCandidates);
  if (beam_width > kMaxBeamWidth) return over("width", beam_width, kMaxBeamWidth);
  if (depth > kMaxDepth) return over("depth", depth, kMaxDepth);
  if (candidates * beam_width > kMaxBeamBreadth) {
    return fmt::format(
        "candidates x width = {} x {} is more than the {} policies a search may hold at once",
        candidates, beam_width, kMaxBeamBreadth);
  }
  return "";
}

namespace {

// Removes floating-point dust before ceil/floor/round: 0.4 / 0.05 = 8.000000000000002.
double snap(double x) {
  const double r = std::round(x);
  return std::fabs(x - r) < 1e-9 ? r : x;
}

}  // namespace

std::string discretization_problem(const Range& range, double x) {
  if (!(x > 0) || !std::isfinite(x)) {
    return fmt::format("X = {} must be a finite number > 0 (HF units per LF unit)", x);
  }
  const double lo = std::ceil(snap(range.lo() / x));
  const double hi = std::floor(snap(range.hi() / x));
  // LF values are integers held in doubles: past 2^53 they would no longer be exact.
  if (std::fabs(lo) > 9e15 || std::fabs(hi) > 9e15) {
    return fmt::format(
        "X = {} makes the LF range [{}, {}] / X reach beyond 9e15 cells; choose a larger X", x,
        range.lo(), range.hi());
  }
  if (hi - lo + 1 >= 2) return "";
  const std::string which = lo > hi ? "no LF cell (no integer in [lo, hi] / X)"
                                    : fmt::format("a single LF cell ({}, HF {})", lo, lo * x);
  return fmt::format(
      "X = {} is far beyond the range [{}, {}]: it leaves {}, so that every HF value of the "
      "parameter would be one LF value; choose an X of at most (hi - lo) / 2 = {}",
      x, range.lo(), range.hi(), which, (range.hi() - range.lo()) / 2);
}

Range discretized_range(const Range& range, double x) {
  LFGEN_CHECK(discretization_problem(range, x).empty());
  return Range::integer(static_cast<std::int64_t>(std::ceil(snap(range.lo() / x))),
                        static_cast<std::int64_t>(std::floor(snap(range.hi() / x))));
}

double lf_cell(double hf_value, double x) {
  return std::round(snap(hf_value / x));
}

std::string step_budget_problem(long long steps) {
  if (steps <= kMaxSteps) return "";
  return fmt::format("{} steps is more than a task's budget may be (at most 1e15)", steps);
}

Spec parse_spec(const std::string& yaml_text, const std::string& name) {
  Reader r(name);
  const YAML::Node root = yaml::load(yaml_text, name, "a spec", kMaxSpecBytes);
  try {
    return read_spec(r, root);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", escape(name), e.mark.line + 1, escape(e.msg)));
  }
}

Spec load_spec(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(
        fmt::format("spec file {} does not exist: check the path (shipped specs are in "
                    "src/domains/*/*.yaml)",
                    quote(path)));
  }
  return parse_spec(read_file(path, kMaxSpecBytes), path);
}

}  // namespace lfgen::oomdp
