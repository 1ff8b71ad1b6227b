// `tangle roadmap ...`: grow, inspect, query and revalidate the stored object roadmap.
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "auto_build.h"
#include "commands.h"
#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/KeyConfigurations.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/object_planning/RoadmapPrune.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/Format.h"

namespace tangle::app {
namespace op = object_planning;
namespace {

std::string sizesText(const std::vector<std::size_t>& sizes) {
  std::string s = std::to_string(sizes.size()) + " component" + (sizes.size() == 1 ? "" : "s") + " [";
  for (std::size_t i = 0; i < sizes.size() && i < 12; ++i) s += (i ? " " : "") + std::to_string(sizes[i]);
  if (sizes.size() > 12) s += " ...";
  return s + "]";
}

std::filesystem::path sceneRoadmap(const scene::Scene& scene) {
  if (scene.roadmap_file.empty())
    throw std::runtime_error("scene " + scene.file.string() + " names no roadmap: give --roadmap FILE");
  return scene.roadmap_file;
}

struct GrowOptions {
  std::string scene, keys, output, from;
  bool force = false;
  op::GrowSettings grow;
  double resolution = op::ObjectSpaceSettings{}.resolution;
  unsigned seed = 1;
};

void grow(const GrowOptions& o) {
  ompl::RNG::setSeed(o.seed);
  const auto scene = scene::loadScene(o.scene);
  const auto keys = op::loadKeyConfigurations(o.keys, *scene);
  op::ObjectSpaceSettings ss;
  ss.resolution = o.resolution;
  op::ObjectSpace space(*scene, op::Obstacles::Fixtures, ss);
  const op::RoadmapProvenance prov = op::provenanceFor(space, *scene);
  op::Roadmap roadmap(prov);
  if (!o.from.empty()) {
    roadmap = op::loadRoadmap(o.from);
    if (roadmap.provenance().fingerprint != prov.fingerprint ||
        !op::fixtureDifference(roadmap.provenance().fixtures, prov.fixtures).empty())
      throw std::runtime_error(o.from + ": validated against other geometry; revalidate it first");
  }
  const std::filesystem::path out = o.output.empty() ? sceneRoadmap(*scene) : std::filesystem::path(o.output);
  auto inputs = sceneInputs(*scene);
  inputs.insert(inputs.end(), {o.keys, o.from});
  refuseInput(out, o.output.empty() ? "the scene's roadmap (no -o given)" : "-o", inputs);
  refuseOverwrite(out, o.force, o.output.empty() ? "the scene's roadmap (no -o given)" : "-o");
  std::printf("GrowRoadmap on %s: %zu pairs from %s, r = %.3f m, planner %s for at most %.1f s\n", scene->name.c_str(),
              keys.pairs.size(), keys.file.filename().c_str(), o.grow.radius, o.grow.planner.c_str(),
              o.grow.planner_time);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t step = 0;
  for (const auto& pair : keys.pairs) {
    const auto report =
        op::growRoadmap(roadmap, space, pair.start, pair.goal, o.grow, pair.start_label, pair.goal_label, pair.keep);
    if (report.added) {  // ends written in another obstacle's frame (a table goal) stay with it
      roadmap.attach(report.start_vertex, pair.start_frame, pair.start_local);
      roadmap.attach(report.goal_vertex, pair.goal_frame, pair.goal_local);
    }
    std::printf("%3zu %-22s -> %-22s %-9s %-9s +%zu v +%zu e %6.2f s  %s | %s\n", ++step, pair.start_label.c_str(),
                pair.goal_label.c_str(), report.added ? "added" : "discarded",
                report.connected ? "linked" : "NOT LINKED", report.vertices_added, report.edges_added, report.time_s,
                sizesText(report.components).c_str(), report.note.c_str());
    std::fflush(stdout);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  op::saveRoadmap(roadmap, out);
  std::printf("roadmap: %zu vertices, %zu edges, %s; grown in %.1f s; written to %s\n", roadmap.vertices().size(),
              roadmap.edges().size(), sizesText(roadmap.componentSizes()).c_str(), total, out.c_str());
}

void info(const std::string& file, const std::string& scene_file) {
  const auto roadmap = op::loadRoadmap(file);
  const auto& p = roadmap.provenance();
  std::printf(
      "roadmap %s\n  %zu vertices, %zu edges, %s\n  frame %s, resolution %.4f m, object radius %.4f m\n  fingerprint "
      "%s\n",
      file.c_str(), roadmap.vertices().size(), roadmap.edges().size(), sizesText(roadmap.componentSizes()).c_str(),
      p.frame.c_str(), p.resolution, p.object_radius, p.fingerprint.c_str());
  std::map<op::VertexSource, std::size_t> by_source;
  std::size_t labelled = 0;
  for (const auto& v : roadmap.vertices()) {
    ++by_source[v.source];
    labelled += !v.label.empty();
  }
  static const std::map<op::VertexSource, const char*> kWhere = {
      {op::VertexSource::Person, "key configurations a person placed"},
      {op::VertexSource::Grow, "on paths GrowRoadmap's planner found"},
      {op::VertexSource::Builder, "placed by the automatic builder"},
      {op::VertexSource::Detour, "on detours a query kept"},
      {op::VertexSource::Unrecorded, "of unrecorded origin (a file older than vertex sources)"}};
  std::printf("  vertices by origin:");
  for (const auto& [source, n] : by_source) std::printf(" %zu %s;", n, kWhere.at(source));
  std::printf(" %zu carry a label\n", labelled);
  if (!scene_file.empty()) {
    const auto scene = scene::loadScene(scene_file);
    const std::string why = op::roadmapStaleness(roadmap, *scene);
    const bool other_object = op::roadmapOfAnotherObject(roadmap, *scene);
    std::printf("  %s scene %s%s\n", why.empty() ? "matches" : "DOES NOT MATCH", scene->file.c_str(),
                why.empty() ? ""
                            : (": " + why +
                               (other_object ? " (another object)" : " (revalidated in memory when loaded with it)"))
                                  .c_str());
    if (!why.empty()) setExitCode(3);
  }
}

struct QueryOptions {
  std::string problem, roadmap, scene;
  bool json = false;
  op::QuerySettings query;
};

void query(const QueryOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto problem = scene::loadProblem(resolveProblem(o.problem), o.scene);
  const std::filesystem::path file =
      o.roadmap.empty() ? sceneRoadmap(*problem.scene) : std::filesystem::path(o.roadmap);
  op::RoadmapQuery q(roadmapFor(*problem.scene, file), *problem.scene);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto r = q.queryInWorld(problem, o.query);
  if (o.json) {
    nlohmann::json j = {{"problem", problem.name},
                        {"success", r.success()},
                        {"status", op::toString(r.status)},
                        {"reason", r.reason},
                        {"time_s", r.time_s},
                        {"load_s", load_s},
                        {"length_m", r.length},
                        {"waypoints", r.waypoints.size()},
                        {"dense_states", r.dense.size()},
                        {"roadmap_vertices_used", r.roadmap_vertices_used},
                        {"edges_checked", r.edges_checked},
                        {"edges_invalidated", r.edges_invalidated},
                        {"edges_repaired", r.edges_repaired},
                        {"grew", r.grew},
                        {"vertices_grown", r.vertices_grown},
                        {"grow_time_s", r.grow_time_s},
                        {"roadmap", file.string()}};
    auto& wp = j["waypoints_world"] = nlohmann::json::array();  // x y z qw qx qy qz
    for (const auto& w : r.waypoints) {
      const Eigen::Quaterniond qq = geometry::orientationOf(w);
      wp.push_back({w.translation().x(), w.translation().y(), w.translation().z(), qq.w(), qq.x(), qq.y(), qq.z()});
    }
    std::printf("%s\n", j.dump().c_str());
  } else if (r.success()) {
    std::printf(
        "%s: path of %zu waypoints (%zu roadmap vertices), length %.3f m, %zu dense states, %.2f ms "
        "(%zu edges re-checked, %zu blocked)%s\n",
        problem.name.c_str(), r.waypoints.size(), r.roadmap_vertices_used, r.length, r.dense.size(), r.time_s * 1e3,
        r.edges_checked, r.edges_invalidated,
        r.grew ? util::format("; the roadmap grown in this scene by %zu vertices in %.1f s (not saved)",
                              r.vertices_grown, r.grow_time_s)
                     .c_str()
               : "");
  } else {
    std::fprintf(stderr, "%s: no object path (%s): %s\n", problem.name.c_str(), op::toString(r.status),
                 r.reason.c_str());
  }
  if (!r.success()) setExitCode(1);
}

struct AttachOptions {
  std::string scene, roadmap, output, frame;
  std::vector<std::string> labels;
};

// Attaches the vertices of some key configurations to an obstacle's frame (their poses
// there from the scene the roadmap was grown in), so that queries in changed scenes place
// them with that obstacle: a goal on the table and the way down to it follow the table.
void attach(const AttachOptions& o) {
  const auto scene = scene::loadScene(o.scene);
  refuseInput(o.output.empty() ? o.roadmap : o.output, "-o", sceneInputs(*scene));
  auto roadmap = op::loadRoadmap(o.roadmap);
  const auto& p = roadmap.provenance();
  if (op::geometryFingerprint(*scene, p.resolution) != p.fingerprint ||
      !op::fixtureDifference(p.fixtures, op::fixturePoses(*scene)).empty())
    throw scene::SceneError(o.scene, 0, "",
                            "not the scene this roadmap was grown in (other fixtures or object): attach in that scene");
  if (o.frame != "world" && scene->findObstacle(o.frame) == nullptr)
    throw scene::SceneError("--frame", 0, "", "scene " + scene->name + " has no obstacle '" + o.frame + "'");
  const bool detach = o.frame == scene->reference_frame;
  const geometry::Pose to_frame = scene->framePose(o.frame).inverse(Eigen::Isometry) * scene->referencePose();
  std::size_t attached = 0;
  for (const auto& label : o.labels) {
    std::size_t found = 0;
    for (std::size_t v = 0; v < roadmap.vertices().size(); ++v) {
      if (roadmap.vertices()[v].label != label) continue;
      roadmap.attach(v, detach ? std::string() : o.frame, to_frame * roadmap.vertices()[v].pose);
      ++found;
    }
    if (found == 0)
      throw scene::SceneError("--label", 0, "", "no vertex of " + o.roadmap + " is labelled '" + label + "'");
    attached += found;
  }
  const std::string out = o.output.empty() ? o.roadmap : o.output;
  op::saveRoadmap(roadmap, out);
  std::printf("%s %zu vertices (%zu labels) %s '%s'; written to %s\n", detach ? "detached" : "attached", attached,
              o.labels.size(), detach ? "back to the reference frame" : "to the frame of", o.frame.c_str(),
              out.c_str());
}

void revalidate(const std::string& scene_file, const std::string& file, const std::string& output) {
  const auto scene = scene::loadScene(scene_file);
  refuseInput(output.empty() ? file : output, "-o", sceneInputs(*scene));
  auto roadmap = op::loadRoadmap(file);
  op::ObjectSpaceSettings ss;
  ss.resolution = roadmap.provenance().resolution;
  op::ObjectSpace space(*scene, op::Obstacles::Fixtures, ss);
  const auto report = op::revalidate(roadmap, space, *scene);
  const std::string out = output.empty() ? file : output;
  op::saveRoadmap(roadmap, out);
  std::printf(
      "revalidated against %s: dropped %zu vertices and %zu edges; %zu vertices, %zu edges, %s; written to %s\n",
      scene->file.c_str(), report.vertices_dropped, report.edges_dropped, roadmap.vertices().size(),
      roadmap.edges().size(), sizesText(roadmap.componentSizes()).c_str(), out.c_str());
}

// The roadmap vertices at the problems' starts and goals (the builder and the grower add
// them), as pairs to keep routes between; a problem whose end is not a vertex is an error.
std::vector<std::pair<std::size_t, std::size_t>> problemEnds(const scene::Scene& scene, const op::Roadmap& roadmap,
                                                             const std::vector<std::string>& problems) {
  std::vector<std::string> files = problems;
  if (files.empty())
    for (const auto& p : problemsOfScene(scene.file, "--problems")) files.push_back(p.string());
  const geometry::Pose to_frame = scene.framePose(scene.reference_frame).inverse(Eigen::Isometry);
  std::vector<std::pair<std::size_t, std::size_t>> ends;
  for (const auto& f : files) {
    const auto problem = scene::loadProblem(f, scene.file);
    auto vertexAt = [&](const geometry::Pose& world, const char* which) {
      const geometry::Pose pose = to_frame * world;
      const auto near = roadmap.within(pose, std::numeric_limits<double>::infinity(), 1);
      const double nearest = near.empty() ? std::numeric_limits<double>::infinity()
                                          : roadmap.distance(pose, roadmap.vertices()[near.front()].pose);
      if (!(nearest <= 1e-6))
        throw scene::SceneError(
            f, 0, which,
            "the roadmap has no vertex at problem '" + problem.name + "''s " + which +
                (near.empty() ? std::string() : " (the nearest is " + std::to_string(nearest * 1000) + " mm away)") +
                ": routes are kept between vertices; build or grow the roadmap with this problem first");
      return near.front();
    };
    // one route a leg: start, each via pose, goal
    std::size_t from = vertexAt(problem.start, "start");
    for (const auto& v : problem.via) {
      const std::size_t to = vertexAt(v, "via");
      ends.emplace_back(from, to);
      from = to;
    }
    ends.emplace_back(from, vertexAt(problem.goal, "goal"));
  }
  return ends;
}

void printPruned(const op::PruneReport& r) {
  std::printf("pruned to %zu routes and their neighbours: %zu of %zu vertices, %zu of %zu edges", r.routes, r.vertices,
              r.vertices_before, r.edges, r.edges_before);
  if (r.pairs_unserved > 0) std::printf(" (%zu problems unserved: nothing kept for them)", r.pairs_unserved);
  std::printf("\n");
}

struct BuildOptions {
  std::string scene, output;
  std::vector<std::string> problems;
  op::AutoBuildSettings build;
  op::PruneSettings prune{0};  // routes 0: keep everything
  bool force = false;
  std::vector<std::string> sets;
};

void build(BuildOptions& o) {
  applySettings(op::autoBuildSettingsTable(), o.build, o.sets);
  if (!o.output.empty()) {
    refuseInput(o.output, "-o", sceneInputs(*scene::loadScene(o.scene)));
    refuseOverwrite(o.output, o.force, "-o");
  }
  std::printf("automatic roadmap for %s: at most %.0f s, seed %u\n", o.scene.c_str(), o.build.time_limit, o.build.seed);
  const auto built = runAutoBuild(o.scene, o.problems, o.build, false);
  const auto& report = built.report;
  std::printf("%s after %.1f s: %zu vertices, %zu edges (%zu more refused by the certifying check), %s\n",
              report.served ? "served every problem" : "NOT all served", report.time_s, report.vertices, report.edges,
              report.edges_refused, sizesText(built.roadmap.componentSizes()).c_str());
  op::Roadmap roadmap = built.roadmap;
  if (o.prune.routes > 0 && report.served)
    printPruned(op::pruneToRoutes(roadmap, problemEnds(*built.scene, roadmap, o.problems), o.prune));
  if (!o.output.empty()) {
    op::saveRoadmap(roadmap, o.output);
    std::printf("written to %s\n", o.output.c_str());
  }
  if (!report.served) setExitCode(1);
}

struct PruneOptions {
  std::string scene, roadmap, output;
  std::vector<std::string> problems;
  op::PruneSettings prune;
};

void prune(const PruneOptions& o) {
  const auto scene = scene::loadScene(o.scene);
  refuseInput(o.output.empty() ? o.roadmap : o.output, "-o", sceneInputs(*scene));
  auto roadmap = op::loadRoadmap(o.roadmap);
  try {
    op::requireRoadmapFor(roadmap, *scene);
  } catch (const std::invalid_argument& e) {  // another scene's roadmap
    throw scene::SceneError(o.roadmap, 0, "", e.what());
  }
  const auto ends = problemEnds(*scene, roadmap, o.problems);  // every input checked before anything is written
  printPruned(op::pruneToRoutes(roadmap, ends, o.prune));
  const std::string out = o.output.empty() ? o.roadmap : o.output;
  op::saveRoadmap(roadmap, out);
  std::printf("%s; written to %s\n", sizesText(roadmap.componentSizes()).c_str(), out.c_str());
}

}  // namespace

AutoBuild runAutoBuild(const std::string& scene_file, const std::vector<std::string>& problems,
                       const op::AutoBuildSettings& settings, bool quiet) {
  auto scene = scene::loadScene(scene_file);
  // Against the whole scene: the goals rest on the table, and a roadmap checked against the
  // card alone can reach them only through the table (the queries then find every route
  // blocked). The stored edges are then valid in the fixtures' geometry too (a subset), and
  // a moved card re-checks them against the table lazily as for any roadmap.
  op::ObjectSpace space(*scene, op::Obstacles::All);
  std::vector<op::ServeRequest> requests;
  std::vector<std::string> files = problems;
  if (files.empty())
    for (const auto& p : problemsOfScene(scene->file, "--problems")) files.push_back(p.string());
  const geometry::Pose to_frame = space.frame().inverse(Eigen::Isometry);
  for (const auto& f : files) {
    const auto problem = scene::loadProblem(f, scene->file);
    // ends written in another obstacle's frame (a goal on the table) stay with that obstacle
    auto attach = [&](const std::string& frame, const geometry::Pose& world, std::string& name, geometry::Pose& local) {
      if (frame == scene->reference_frame) return;
      name = frame;
      local = scene->framePose(frame).inverse(Eigen::Isometry) * world;
    };
    // one request a leg (start, each via pose, goal): served when all share a component
    std::vector<std::tuple<geometry::Pose, std::string>> stops{{problem.start, problem.start_frame}};
    for (std::size_t i = 0; i < problem.via.size(); ++i) stops.emplace_back(problem.via[i], problem.via_frames[i]);
    stops.emplace_back(problem.goal, problem.goal_frame);
    for (std::size_t leg = 0; leg + 1 < stops.size(); ++leg) {
      const auto& from = std::get<0>(stops[leg]);
      const auto& to = std::get<0>(stops[leg + 1]);
      op::ServeRequest request(stops.size() == 2 ? problem.name : problem.name + " leg " + std::to_string(leg + 1),
                               to_frame * from, to_frame * to);
      attach(std::get<1>(stops[leg]), from, request.start_frame, request.start_local);
      attach(std::get<1>(stops[leg + 1]), to, request.goal_frame, request.goal_local);
      requests.push_back(std::move(request));
    }
  }
  op::Roadmap roadmap(op::provenanceFor(space, *scene));
  op::seedOmpl(settings.seed);  // the builder's planner bridges
  const scene::Scene padded = op::withPaddedObject(*scene, settings.certify_padding);
  op::ObjectSpace certify(padded, op::Obstacles::All);
  op::AutoBuildReport report;
  try {
    if (!quiet) std::fprintf(stderr, "samplers: %s\n", op::choosePassageSampling(*scene, settings).name.c_str());
    report = op::buildRoadmapAutomatically(
        roadmap, space, certify, *scene, requests, settings, [quiet](const op::AutoBuildReport& r) {
          if (quiet) return;
          std::string apart;
          for (const auto& n : r.unserved) apart += " " + n;
          std::fprintf(stderr, "\r%7.1f s  %zu samples  %zu vertices  %zu edges  unserved:%s        ", r.time_s,
                       r.samples, r.vertices, r.edges, apart.empty() ? " none" : apart.c_str());
        });
  } catch (const std::invalid_argument& e) {  // a start or goal in collision, shares over 1, a plug-in unknown
    throw scene::SceneError(scene_file, 0, "", e.what());
  }
  if (!quiet) std::fprintf(stderr, "\n");
  return {std::move(scene), std::move(roadmap), std::move(report)};
}

void addRoadmapCommands(CLI::App& app) {
  auto* cmd = app.add_subcommand("roadmap", "The stored object roadmap (level 1)");
  cmd->require_subcommand(1);

  static GrowOptions g;
  auto* grow_cmd =
      cmd->add_subcommand("grow", "Grow a roadmap from a person's start/goal pairs (the paper's Algorithm 1)");
  grow_cmd->add_option("SCENE", g.scene, "scene file")->required();
  grow_cmd->add_option("KEYS", g.keys, "key-configuration file (start/goal pairs)")->required();
  grow_cmd->add_option("-o,--output", g.output, "roadmap file to write (default: the scene's roadmap)");
  grow_cmd->add_option("--from", g.from, "grow this roadmap further instead of starting empty");
  grow_cmd->add_option("--radius", g.grow.radius, "r: neighbourhood of start and goal [m]")
      ->capture_default_str()
      ->check(finiteIn(0, 10, true));
  grow_cmd->add_flag("--force", g.force, "replace the output roadmap if it exists");
  grow_cmd->add_option("--planner", g.grow.planner, "OMPL planner of RunPlanner")->capture_default_str();
  grow_cmd->add_option("--planner-time", g.grow.planner_time, "RunPlanner's time bound [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit));
  grow_cmd->add_option("--resolution", g.resolution, "motion-check resolution [m]")
      ->capture_default_str()
      ->check(finiteIn(1e-4, 0.05));
  grow_cmd->add_option("--seed", g.seed, "random seed")->capture_default_str();
  grow_cmd->callback([] { grow(g); });

  static std::string info_file, info_scene;
  auto* info_cmd = cmd->add_subcommand("info", "Print a roadmap's size, components and provenance");
  info_cmd->add_option("ROADMAP", info_file, "roadmap file")->required();
  info_cmd->add_option("--scene", info_scene, "also say whether it matches this scene's geometry (exit 3 if not)");
  info_cmd->callback([] { info(info_file, info_scene); });

  static QueryOptions q;
  auto* query_cmd = cmd->add_subcommand("query", "Plan the object's path of a problem on the stored roadmap");
  query_cmd->add_option("PROBLEM", q.problem, "problem file, or a problem by name")->required();
  query_cmd->add_option("--roadmap", q.roadmap, "roadmap file (default: the scene's)");
  query_cmd->add_option("--scene", q.scene, "pose the problem in this scene instead (a changed scene)");
  query_cmd->add_flag("--json", q.json, "print the result as one JSON object");
  query_cmd->add_option("--radius", q.query.connect_radius, "link start and goal to vertices this near [m]")
      ->capture_default_str()
      ->check(finiteIn(0, 10, true));
  query_cmd->add_option("--seed", q.query.seed, "seed of the shortcut choices (and of growing)")->capture_default_str();
  addGrowTimeOption(query_cmd, q.query.grow_time);
  query_cmd->callback([] { query(q); });

  static BuildOptions b;
  auto* build_cmd = cmd->add_subcommand(
      "build", "Build a roadmap with no person (narrow-passage sampling) until the problems are served");
  build_cmd->add_option("SCENE", b.scene, "scene file")->required();
  build_cmd->add_option("-o,--output", b.output, "roadmap file to write");
  build_cmd->add_option("--problems", b.problems, "problems to serve (default: those of the scene's class manifest)");
  build_cmd->add_option("--time", b.build.time_limit, "time limit [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  build_cmd->add_option("--radius", b.build.radius, "connection radius [m]")
      ->capture_default_str()
      ->check(finiteIn(0, 10, true));
  build_cmd->add_flag("--force", b.force, "replace the output roadmap if it exists");
  build_cmd->add_option("--seed", b.build.seed, "random seed")->capture_default_str();
  build_cmd
      ->add_option("--sampling", b.build.sampling,
                   "samplers: auto (the plug-in the scene declares, sampling: {plugin: ...}, else the general ones) "
                   "or general")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "general"}));
  build_cmd
      ->add_option_function<std::vector<std::string>>(
          "--sampler-param",
          [](const std::vector<std::string>& items) {
            for (const auto& item : items) {
              const auto eq = item.find('=');
              double value = 0.0;
              std::size_t used = 0;
              try {
                if (eq != std::string::npos) value = std::stod(item.substr(eq + 1), &used);
              } catch (const std::exception&) {
                used = 0;
              }
              if (eq == std::string::npos || eq == 0 || used == 0 || used != item.size() - eq - 1 ||
                  !std::isfinite(value))
                throw CLI::ValidationError("--sampler-param", "'" + item + "' is not NAME=NUMBER");
              b.build.sampler_parameters[item.substr(0, eq)] = value;
            }
          },
          "a parameter of the scene's sampler plug-in, NAME=VALUE (repeatable; its names and ranges: "
          "docs/scene-format.md)")
      ->allow_extra_args(false);
  build_cmd
      ->add_option("--contact-share", b.build.general.contact,
                   "general: share of samples touching a fixture's surface, retracted until free")
      ->capture_default_str()
      ->check(finiteIn(0, 1));
  build_cmd
      ->add_option("--gaussian-share", b.build.general.gaussian,
                   "general: share of Gaussian pairs (the free one of a free and a colliding pose)")
      ->capture_default_str()
      ->check(finiteIn(0, 1));
  build_cmd
      ->add_option("--bridge-share", b.build.general.bridge,
                   "general: share of bridge tests (the free midpoint of two colliding poses)")
      ->capture_default_str()
      ->check(finiteIn(0, 1));
  build_cmd
      ->add_option("--walk-share", b.build.walk_share,
                   "share of walks (a small step from a vertex, repeated while free)")
      ->capture_default_str()
      ->check(finiteIn(0, 1));
  build_cmd
      ->add_option_function<double>(
          "--perturb-share", [](double share) { b.build.general.perturb = share; },
          "general: share of Gaussian moves of a vertex (default 0.25)")
      ->check(finiteIn(0, 1));
  build_cmd->add_option("--bridge-time", b.build.bridge_time, "planner time per unserved problem and check [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit));
  build_cmd
      ->add_option("--prune-routes", b.prune.routes,
                   "then keep only this many diverse routes per problem and their neighbours (0: keep everything; "
                   "tangle roadmap prune)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  build_cmd->add_option("--prune-hops", b.prune.hops, "... and the vertices this many edges from them")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  addSetOption(build_cmd, b.sets, op::autoBuildSettingsTable(), "build");
  build_cmd->callback([] { build(b); });

  static PruneOptions pr;
  auto* pr_cmd = cmd->add_subcommand(
      "prune",
      "Keep the short routes between the problems' starts and goals and what lies next to them; drop the rest "
      "(a sparse roadmap from a built one)");
  pr_cmd->add_option("SCENE", pr.scene, "the scene the roadmap serves")->required();
  pr_cmd->add_option("ROADMAP", pr.roadmap, "roadmap file")->required();
  pr_cmd->add_option("--problems", pr.problems,
                     "problems whose routes to keep (default: those of the scene's class manifest)");
  pr_cmd
      ->add_option("--routes", pr.prune.routes,
                   "routes kept per problem: the shortest, then each next one avoiding the earlier ones' vertices")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  pr_cmd->add_option("--penalty", pr.prune.penalty, "cost factor of edges at earlier routes' vertices")
      ->capture_default_str()
      ->check(finiteIn(1, 1e6));
  pr_cmd->add_option("--hops", pr.prune.hops, "also keep the vertices this many edges from a kept route")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  pr_cmd->add_option("-o,--output", pr.output, "write here instead of over ROADMAP");
  pr_cmd->callback([] { prune(pr); });

  static std::string rv_scene, rv_file, rv_out;
  auto* rv = cmd->add_subcommand("revalidate", "Re-check a roadmap against a scene's fixtures, drop what fails");
  rv->add_option("SCENE", rv_scene, "scene file")->required();
  rv->add_option("ROADMAP", rv_file, "roadmap file")->required();
  rv->add_option("-o,--output", rv_out, "write here instead of over ROADMAP");
  rv->callback([] { revalidate(rv_scene, rv_file, rv_out); });

  static AttachOptions at;
  auto* at_cmd =
      cmd->add_subcommand("attach",
                          "Attach the vertices of key configurations to an obstacle's frame: queries in changed scenes "
                          "place them where that obstacle is (a goal on the table and the way down to it)");
  at_cmd->add_option("SCENE", at.scene, "the scene the roadmap was grown in")->required();
  at_cmd->add_option("ROADMAP", at.roadmap, "roadmap file")->required();
  at_cmd->add_option("--frame", at.frame, "an obstacle's name, or world (the reference frame detaches)")->required();
  at_cmd->add_option("--label", at.labels, "the labels of the vertices (key configuration names); repeat")->required();
  at_cmd->add_option("-o,--output", at.output, "write here instead of over ROADMAP");
  at_cmd->callback([] { attach(at); });
}

}  // namespace tangle::app
