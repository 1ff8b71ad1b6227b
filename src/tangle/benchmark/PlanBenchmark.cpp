#include "tangle/benchmark/PlanBenchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tangle/scene/ProblemCatalog.h"
#include "tangle/validation/PlanValidator.h"

#ifndef TANGLE_BUILD_TYPE
#define TANGLE_BUILD_TYPE "unknown"
#endif
#ifndef TANGLE_VERSION
#define TANGLE_VERSION "unknown"
#endif

namespace tangle::benchmark {

Stats statsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::optional<PaperRow> paperRow(const std::string& problem) {
  // The reference results are data of the problem classes (their manifests), read once.
  static const std::map<std::string, PaperRow> rows = [] {
    std::map<std::string, PaperRow> out;
    // A broken manifest is reported where problems are resolved; its class has no references here.
    std::vector<tangle::scene::SceneError> unreadable;
    for (const auto& c : tangle::scene::bundledProblemClasses(&unreadable))
      for (const auto& p : c.problems)
        if (p.reference) out[p.name] = {p.reference->time_mean_s, p.reference->time_std_s, p.reference->grasp_count};
    return out;
  }();
  const auto it = rows.find(problem);
  if (it == rows.end()) return std::nullopt;
  return it->second;
}

std::vector<Summary> summarize(const std::vector<RunRecord>& runs) {
  std::vector<Summary> out;
  std::vector<std::vector<const RunRecord*>> groups;
  for (const auto& r : runs) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const Summary& s) { return s.problem == r.problem && s.strategy == r.strategy; });
    if (it == out.end()) {
      out.push_back({});
      out.back().problem = r.problem;
      out.back().strategy = r.strategy;
      groups.emplace_back();
      it = out.end() - 1;
    }
    groups[static_cast<std::size_t>(it - out.begin())].push_back(&r);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    Summary& s = out[i];
    std::vector<double> times, grasps, switches, validated, motion;
    for (const auto* r : groups[i]) {
      ++s.runs;
      s.successes += r->success;
      s.valid += r->valid;
      times.push_back(r->time_s);
      s.object_s += r->object_s;
      s.following_s += r->following_s;
      s.arm_planning_s += r->arm_planning_s;
      s.validation_s += r->validation_s;
      s.arm_planner_calls += static_cast<double>(r->arm_planner_calls);
      s.ik_calls += static_cast<double>(r->ik_calls);
      s.backtracks += static_cast<double>(r->backtracks);
      if (r->valid) {
        grasps.push_back(static_cast<double>(r->grasps));
        switches.push_back(static_cast<double>(r->grasp_switches));
        validated.push_back(r->time_s + r->validation_s);
        motion.push_back(r->execution_s);
      }
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, s.runs));
    for (double* x : {&s.object_s, &s.following_s, &s.arm_planning_s, &s.validation_s, &s.arm_planner_calls,
                      &s.ik_calls, &s.backtracks})
      *x /= n;
    s.time_s = statsOf(times);
    s.validated_s = statsOf(validated);
    s.motion_s = statsOf(motion);
    s.grasps = statsOf(grasps);
    s.grasp_switches = statsOf(switches);
  }
  return out;
}

Machine thisMachine() {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      m.cpu = line.substr(line.find(':') + 2);
      break;
    }
  if (m.cpu.empty()) m.cpu = "unknown";
  m.cores = std::thread::hardware_concurrency();
  m.build_type = TANGLE_BUILD_TYPE;
  m.version = TANGLE_VERSION;
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  m.date = buf;
  return m;
}

RunRecord runOnce(const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
                  const manipulation::GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                  manipulation::Strategy strategy, std::uint32_t seed, const manipulation::ManipulationSettings& base) {
  manipulation::ManipulationSettings settings = base;
  settings.search.strategy = strategy;
  settings.seed = seed;
  const auto r = manipulation::planManipulation(problem, model, grasps, std::move(roadmap), settings);
  RunRecord rec;
  rec.problem = problem.name;
  rec.scene = problem.scene->name;
  rec.strategy = manipulation::toString(strategy);
  rec.seed = seed;
  rec.success = r.success();
  const auto& st = r.plan.stats;
  rec.time_s = st.total_time_s;
  rec.object_s = st.object_planning_time_s;
  rec.following_s = st.following_time_s;
  rec.arm_planning_s = st.arm_planning_time_s;
  rec.grasps = st.grasps;
  rec.grasp_switches = st.grasp_switches;
  rec.backtracks = st.backtracks;
  rec.arm_planner_calls = st.arm_planner_calls;
  rec.ik_calls = st.ik_calls;
  rec.threads = st.threads;
  rec.validation_s = st.validation_time_s;
  rec.status = manipulation::toString(r.status);
  if (!r.success()) {
    rec.reason = std::string(manipulation::toString(r.status)) + ": " + r.reason;
    return rec;
  }
  rec.execution_s = r.plan.duration();
  rec.stopping_segments = st.stopping_segments;
  if (settings.validate) {  // the planner ran the validator already: a success passed it
    rec.valid = true;
    rec.max_velocity_ratio = r.validation.max_velocity_ratio;
    rec.max_acceleration_ratio = r.validation.max_acceleration_ratio;
    return rec;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = validation::validatePlan(r.plan, problem, model);
  rec.validation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.valid = report.valid();
  rec.max_velocity_ratio = report.max_velocity_ratio;
  rec.max_acceleration_ratio = report.max_acceleration_ratio;
  if (!rec.valid) rec.reason = "invalid: " + report.violations.front().kind + ": " + report.violations.front().message;
  return rec;
}

namespace {

nlohmann::json statsJson(const Stats& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
}

}  // namespace

nlohmann::json runJson(const RunRecord& r) {
  return {{"problem", r.problem},
          {"scene", r.scene},
          {"strategy", r.strategy},
          {"seed", r.seed},
          {"success", r.success},
          {"valid", r.valid},
          {"status", r.status},
          {"reason", r.reason},
          {"time_s", r.time_s},
          {"grasps", r.grasps},
          {"grasp_switches", r.grasp_switches},
          {"backtracks", r.backtracks},
          {"arm_planner_calls", r.arm_planner_calls},
          {"ik_calls", r.ik_calls},
          {"threads", r.threads},
          {"breakdown_s",
           {{"object", r.object_s},
            {"following", r.following_s},
            {"arm_planning", r.arm_planning_s},
            {"validation", r.validation_s}}},
          {"motion",
           {{"execution_s", r.execution_s},
            {"stopping_segments", r.stopping_segments},
            {"max_velocity_ratio", r.max_velocity_ratio},
            {"max_acceleration_ratio", r.max_acceleration_ratio}}}};
}

RunRecord runFromJson(const nlohmann::json& j) {
  RunRecord r;
  r.problem = j.at("problem").get<std::string>();
  r.scene = j.value("scene", std::string());
  r.strategy = j.at("strategy").get<std::string>();
  r.seed = j.at("seed").get<std::uint32_t>();
  r.success = j.at("success").get<bool>();
  r.valid = j.at("valid").get<bool>();
  r.status = j.value("status", std::string());
  r.reason = j.value("reason", std::string());
  r.time_s = j.at("time_s").get<double>();
  r.grasps = j.value("grasps", std::size_t{0});
  r.grasp_switches = j.value("grasp_switches", std::size_t{0});
  r.backtracks = j.value("backtracks", std::size_t{0});
  r.arm_planner_calls = j.value("arm_planner_calls", std::size_t{0});
  r.ik_calls = j.value("ik_calls", std::size_t{0});
  r.threads = j.value("threads", std::size_t{1});
  if (const auto b = j.find("breakdown_s"); b != j.end()) {
    r.object_s = b->value("object", 0.0);
    r.following_s = b->value("following", 0.0);
    r.arm_planning_s = b->value("arm_planning", 0.0);
    r.validation_s = b->value("validation", 0.0);
  }
  if (const auto m = j.find("motion"); m != j.end()) {
    r.execution_s = m->value("execution_s", 0.0);
    r.stopping_segments = m->value("stopping_segments", std::size_t{0});
    r.max_velocity_ratio = m->value("max_velocity_ratio", 0.0);
    r.max_acceleration_ratio = m->value("max_acceleration_ratio", 0.0);
  }
  return r;
}

nlohmann::json toJson(const Machine& machine, const std::vector<Summary>& summaries,
                      const std::vector<RunRecord>& runs) {
  nlohmann::json j;
  j["format"] = "tangle-bench";
  j["version"] = 1;
  j["machine"] = {{"cpu", machine.cpu},
                  {"cores", machine.cores},
                  {"build_type", machine.build_type},
                  {"date", machine.date},
                  {"tangle", machine.version}};
  auto& results = j["results"] = nlohmann::json::array();
  for (const auto& s : summaries) {
    nlohmann::json r = {
        {"problem", s.problem},
        {"strategy", s.strategy},
        {"runs", s.runs},
        {"successes", s.successes},
        {"valid", s.valid},
        {"time_s", statsJson(s.time_s)},
        {"validated_s", statsJson(s.validated_s)},
        {"motion_s", statsJson(s.motion_s)},
        {"grasps", {{"mean", s.grasps.mean}, {"max", s.grasps.max}}},
        {"grasp_switches", {{"mean", s.grasp_switches.mean}, {"max", s.grasp_switches.max}}},
        {"breakdown_s",
         {{"object", s.object_s},
          {"following", s.following_s},
          {"arm_planning", s.arm_planning_s},
          {"validation", s.validation_s}}},
        {"counts",
         {{"arm_planner_calls", s.arm_planner_calls}, {"ik_calls", s.ik_calls}, {"backtracks", s.backtracks}}}};
    if (const auto p = paperRow(s.problem))
      r["paper"] = {{"time_mean_s", p->time_mean_s},
                    {"time_std_s", p->time_std_s},
                    {"grasps", p->grasps},
                    {"speedup", s.time_s.mean > 0 ? p->time_mean_s / s.time_s.mean : 0.0}};
    results.push_back(std::move(r));
  }
  auto& rs = j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) rs.push_back(runJson(r));
  return j;
}

std::string toCsv(const std::vector<RunRecord>& runs) {
  std::ostringstream o;
  o << "problem,scene,strategy,seed,success,valid,time_s,object_s,following_s,arm_planning_s,validation_s,grasps,grasp_"
       "switches,backtracks,"
       "arm_planner_calls,ik_calls,reason\n";
  for (const auto& r : runs) {
    std::string reason = r.reason;
    std::replace(reason.begin(), reason.end(), '"', '\'');
    o << r.problem << ',' << r.scene << ',' << r.strategy << ',' << r.seed << ',' << r.success << ',' << r.valid << ','
      << r.time_s << ',' << r.object_s << ',' << r.following_s << ',' << r.arm_planning_s << ',' << r.validation_s
      << ',' << r.grasps << ',' << r.grasp_switches << ',' << r.backtracks << ',' << r.arm_planner_calls << ','
      << r.ik_calls << ",\"" << reason << "\"\n";
  }
  return o.str();
}

std::string table(const Machine& machine, const std::vector<Summary>& summaries) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "machine: %s, %u cores; build %s; tangle %s; %s\n", machine.cpu.c_str(),
                machine.cores, machine.build_type.c_str(), machine.version.c_str(), machine.date.c_str());
  o << line;
  o << "                          ------------------- tangle -------------------   ----- reference (paper, Table I) "
       "-----\n";
  std::snprintf(line, sizeof line, "%-14s %-7s %7s %8s %7s %8s %7s %8s   %8s %7s %11s %7s\n", "problem", "strategy",
                "success", "mean s", "std s", "median s", "grasps", "switches", "mean s", "std s", "grasp count",
                "ratio");
  o << line;
  for (const auto& s : summaries) {
    const auto p = paperRow(s.problem);
    char success[32];
    std::snprintf(success, sizeof success, "%zu/%zu", s.valid, s.runs);
    std::snprintf(line, sizeof line, "%-14s %-7s %7s %8.2f %7.2f %8.2f %7.2f %8.2f   ", s.problem.c_str(),
                  s.strategy.c_str(), success, s.time_s.mean, s.time_s.std, s.time_s.median, s.grasps.mean,
                  s.grasp_switches.mean);
    o << line;
    if (p)
      std::snprintf(line, sizeof line, "%8.1f %7.1f %11.0f %6.0fx\n", p->time_mean_s, p->time_std_s, p->grasps,
                    s.time_s.mean > 0 ? p->time_mean_s / s.time_s.mean : 0.0);
    else  // a problem without the paper's numbers (not one of its four) shows none
      std::snprintf(line, sizeof line, "%8s %7s %11s %7s\n", "-", "-", "-", "-");
    o << line;
  }
  o << "grasps: grasps used, the first included; switches: handovers and put-downs. The paper's column is headed \"Avg "
       "grasp count\" and its\n"
       "caption says \"number of grasp switches\"; it does not say which it counts. The ratio (reference mean / our "
       "mean) mixes\n"
       "hardware, implementation and collision models (a 2013 MoveIt stack against ours); like with like is lazy "
       "against\n"
       "paper strategy in this run.\n";
  o << "\nwhat a user waits for (medians of the valid runs, seconds): the plan, the plan checked by the validator, "
       "the robot's motion\n";
  std::snprintf(line, sizeof line, "%-14s %-7s %9s %10s %9s\n", "problem", "strategy", "planned", "validated",
                "motion");
  o << line;
  for (const auto& s : summaries) {
    std::snprintf(line, sizeof line, "%-14s %-7s %9.2f %10.2f %9.1f\n", s.problem.c_str(), s.strategy.c_str(),
                  s.time_s.median, s.validated_s.median, s.motion_s.median);
    o << line;
  }
  o << "\nwhere the time goes (means per run, seconds; calls per run)\n";
  std::snprintf(line, sizeof line, "%-14s %-7s %8s %10s %9s %11s %10s %9s %10s\n", "problem", "strategy", "object",
                "following", "arm plan", "validation", "arm calls", "IK calls", "backtracks");
  o << line;
  for (const auto& s : summaries) {
    std::snprintf(line, sizeof line, "%-14s %-7s %8.3f %10.3f %9.3f %11.3f %10.1f %9.0f %10.1f\n", s.problem.c_str(),
                  s.strategy.c_str(), s.object_s, s.following_s, s.arm_planning_s, s.validation_s, s.arm_planner_calls,
                  s.ik_calls, s.backtracks);
    o << line;
  }
  return o.str();
}

std::string svgPlot(const Machine& machine, const std::vector<RunRecord>& runs, const std::vector<Summary>& summaries) {
  // Left: planning time per problem and strategy on a log axis (0.01 s .. 1000 s), box = quartiles,
  // whiskers = min/max, line = median; the paper's mean as a red diamond. Right: grasps used.
  const double W = 980, H = 460, top = 50, bottom = 380, left = 70, mid = 600, right_left = 660, right_right = 960;
  std::vector<std::string> problems, strategies;
  for (const auto& s : summaries) {
    if (std::find(problems.begin(), problems.end(), s.problem) == problems.end()) problems.push_back(s.problem);
    if (std::find(strategies.begin(), strategies.end(), s.strategy) == strategies.end())
      strategies.push_back(s.strategy);
  }
  const char* colours[] = {"#3b7dd8", "#e08a1e", "#4caf50", "#9c27b0"};
  auto ylog = [&](double t) {
    const double lo = std::log10(0.01), hi = std::log10(1000.0);
    const double v = std::clamp(std::log10(std::max(t, 1e-3)), lo, hi);
    return bottom - (v - lo) / (hi - lo) * (bottom - top);
  };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n";
  o << "<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << left
    << "' y='22' font-size='15'>tangle bench: planning time per problem (log scale) and grasps used</text>\n";
  o << "<text x='" << left << "' y='40' fill='#555'>" << machine.cpu << ", " << machine.cores << " cores, "
    << machine.build_type << ", " << machine.date << "; red diamonds: the paper's Table I</text>\n";
  for (const char* t : {"0.01", "0.1", "1", "10", "100", "1000"}) {
    const double y = ylog(std::stod(t));
    o << "<line x1='" << left << "' x2='" << mid << "' y1='" << y << "' y2='" << y << "' stroke='#ddd'/>\n";
    o << "<text x='" << left - 8 << "' y='" << y + 4 << "' text-anchor='end'>" << t << " s</text>\n";
  }
  const double slot = (mid - left) / static_cast<double>(std::max<std::size_t>(1, problems.size()));
  const double box = slot / static_cast<double>(strategies.size() + 1) * 0.7;
  for (std::size_t p = 0; p < problems.size(); ++p) {
    const double x0 = left + slot * static_cast<double>(p);
    o << "<text x='" << x0 + slot / 2 << "' y='" << bottom + 18 << "' text-anchor='middle'>" << problems[p]
      << "</text>\n";
    for (std::size_t k = 0; k < strategies.size(); ++k) {
      std::vector<double> t;
      for (const auto& r : runs)
        if (r.problem == problems[p] && r.strategy == strategies[k]) t.push_back(r.time_s);
      if (t.empty()) continue;
      std::sort(t.begin(), t.end());
      auto q = [&](double f) {
        const double i = f * static_cast<double>(t.size() - 1);
        const auto a = static_cast<std::size_t>(std::floor(i)), b = static_cast<std::size_t>(std::ceil(i));
        return t[a] + (t[b] - t[a]) * (i - static_cast<double>(a));
      };
      const double cx = x0 + slot * static_cast<double>(k + 1) / static_cast<double>(strategies.size() + 1);
      const char* c = colours[k % 4];
      o << "<line x1='" << cx << "' x2='" << cx << "' y1='" << ylog(t.front()) << "' y2='" << ylog(t.back())
        << "' stroke='" << c << "'/>\n";
      o << "<rect x='" << cx - box / 2 << "' y='" << ylog(q(0.75)) << "' width='" << box << "' height='"
        << std::max(1.0, ylog(q(0.25)) - ylog(q(0.75))) << "' fill='" << c << "' fill-opacity='0.35' stroke='" << c
        << "'/>\n";
      o << "<line x1='" << cx - box / 2 << "' x2='" << cx + box / 2 << "' y1='" << ylog(q(0.5)) << "' y2='"
        << ylog(q(0.5)) << "' stroke='" << c << "' stroke-width='2'/>\n";
    }
    if (const auto row = paperRow(problems[p])) {
      const double y = ylog(row->time_mean_s), cx = x0 + slot / 2;
      o << "<path d='M" << cx << ' ' << y - 6 << " L" << cx + 6 << ' ' << y << " L" << cx << ' ' << y + 6 << " L"
        << cx - 6 << ' ' << y << " Z' fill='#d32f2f'/>\n";
    }
  }
  // Grasps: mean bar and max tick per problem and strategy; the paper's count as a diamond.
  double gmax = 1;
  for (const auto& s : summaries)
    gmax = std::max({gmax, s.grasps.max, paperRow(s.problem) ? paperRow(s.problem)->grasps : 0.0});
  gmax = std::ceil(gmax / 5.0) * 5.0;
  auto yg = [&](double g) { return bottom - g / gmax * (bottom - top); };
  for (double g = 0; g <= gmax + 1e-9; g += 5) {
    o << "<line x1='" << right_left << "' x2='" << right_right << "' y1='" << yg(g) << "' y2='" << yg(g)
      << "' stroke='#ddd'/>\n";
    o << "<text x='" << right_left - 6 << "' y='" << yg(g) + 4 << "' text-anchor='end'>" << static_cast<int>(g)
      << "</text>\n";
  }
  o << "<text x='" << (right_left + right_right) / 2 << "' y='" << top - 6
    << "' text-anchor='middle'>grasps used (mean, max)</text>\n";
  const double gslot = (right_right - right_left) / static_cast<double>(std::max<std::size_t>(1, problems.size()));
  const double bar = gslot / static_cast<double>(strategies.size() + 1) * 0.7;
  for (std::size_t p = 0; p < problems.size(); ++p) {
    const double x0 = right_left + gslot * static_cast<double>(p);
    o << "<text x='" << x0 + gslot / 2 << "' y='" << bottom + 18 << "' text-anchor='middle' font-size='10'>"
      << problems[p] << "</text>\n";
    for (std::size_t k = 0; k < strategies.size(); ++k)
      for (const auto& s : summaries)
        if (s.problem == problems[p] && s.strategy == strategies[k]) {
          const double cx = x0 + gslot * static_cast<double>(k + 1) / static_cast<double>(strategies.size() + 1);
          const char* c = colours[k % 4];
          o << "<rect x='" << cx - bar / 2 << "' y='" << yg(s.grasps.mean) << "' width='" << bar << "' height='"
            << bottom - yg(s.grasps.mean) << "' fill='" << c << "' fill-opacity='0.6'/>\n";
          o << "<line x1='" << cx - bar / 2 << "' x2='" << cx + bar / 2 << "' y1='" << yg(s.grasps.max) << "' y2='"
            << yg(s.grasps.max) << "' stroke='" << c << "' stroke-width='2'/>\n";
        }
    if (const auto row = paperRow(problems[p])) {
      const double y = yg(row->grasps), cx = x0 + gslot / 2;
      o << "<path d='M" << cx << ' ' << y - 5 << " L" << cx + 5 << ' ' << y << " L" << cx << ' ' << y + 5 << " L"
        << cx - 5 << ' ' << y << " Z' fill='#d32f2f'/>\n";
    }
  }
  for (std::size_t k = 0; k < strategies.size(); ++k) {
    const double x = left + 120.0 * static_cast<double>(k);
    o << "<rect x='" << x << "' y='" << H - 40 << "' width='14' height='14' fill='" << colours[k % 4]
      << "' fill-opacity='0.6'/>\n";
    o << "<text x='" << x + 20 << "' y='" << H - 28 << "'>" << strategies[k] << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

nlohmann::json objectJson(const std::vector<ObjectRecord>& records) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : records)
    out.push_back({{"problem", r.problem},
                   {"planner", r.planner},
                   {"runs", r.runs},
                   {"solved", r.solved},
                   {"time_s", {{"median", r.median_s}, {"median_solved", r.median_solved_s}}},
                   {"time_limit_s", r.time_limit_s}});
  return out;
}

std::string objectTable(const std::vector<ObjectRecord>& records) {
  std::vector<std::string> problems, planners;
  for (const auto& r : records) {
    if (std::find(problems.begin(), problems.end(), r.problem) == problems.end()) problems.push_back(r.problem);
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
  }
  std::string out = "object level: solved runs, median time (a failure counts as the limit)\n";
  char buf[128];
  std::snprintf(buf, sizeof buf, "%-14s", "problem");
  out += buf;
  for (const auto& p : planners) {
    std::snprintf(buf, sizeof buf, " %18s", p.c_str());
    out += buf;
  }
  out += "\n";
  for (const auto& problem : problems) {
    std::snprintf(buf, sizeof buf, "%-14s", problem.c_str());
    out += buf;
    for (const auto& planner : planners) {
      const auto it = std::find_if(records.begin(), records.end(),
                                   [&](const auto& r) { return r.problem == problem && r.planner == planner; });
      if (it == records.end())
        std::snprintf(buf, sizeof buf, " %18s", "-");
      else if (it->median_s < 1.0)
        std::snprintf(buf, sizeof buf, " %6zu/%-3zu %5.1f ms", it->solved, it->runs, it->median_s * 1e3);
      else
        std::snprintf(buf, sizeof buf, " %6zu/%-3zu %6.1f s", it->solved, it->runs, it->median_s);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace tangle::benchmark
