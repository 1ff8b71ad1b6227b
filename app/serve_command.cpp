// `tangle serve`: the viewer and roadmap editor in the browser (src/tangle/viewer).
#include <malloc.h>
#include <ompl/util/RandomNumbers.h>

#include <csignal>
#include <cstdio>

#include "commands.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/viewer/ViewerServer.h"

namespace tangle::app {
namespace {

struct ServeOptions {
  std::string scene, roadmap, web;
  RobotChoice robot;
  viewer::ServerSettings server;
  unsigned seed = 1;
};

viewer::ViewerServer* running = nullptr;
void onSignal(int) {
  if (running) running->stop();
}

void serve(const ServeOptions& o) {
#ifdef M_ARENA_MAX
  // Each of the 128 workers would otherwise get an arena of its own that keeps large answers.
  mallopt(M_ARENA_MAX, 4);
#endif
  ompl::RNG::setSeed(o.seed);
  // The scene: the one given, else the first bundled class's.
  std::filesystem::path scene_file = o.scene;
  if (scene_file.empty()) {
    if (problemClasses().empty())
      throw scene::SceneError("--scene", 0, "", "no scene given and no bundled problem class found");
    scene_file = problemClasses().front().scene_file;
  }
  viewer::ServerContext ctx;
  ctx.scene = scene::loadScene(scene_file);
  const auto robot_files = o.robot.files(ctx.scene.get());
  ctx.model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits)
                  ->placedAt(ctx.scene->robot_pose);
  ctx.grasps = manipulation::loadGraspSetFor(*ctx.scene);
  viewer::ServerSettings settings = o.server;
  settings.roadmap_file = o.roadmap.empty() ? ctx.scene->roadmap_file : std::filesystem::path(o.roadmap);
  if (!o.web.empty()) settings.web_dir = o.web;
  std::error_code missing;
  if (!std::filesystem::exists(settings.roadmap_file, missing)) {
    // A scene without a roadmap yet: the person grows one here (Grow), and Save writes the file.
    object_planning::ObjectSpace space(*ctx.scene, object_planning::Obstacles::Fixtures);
    ctx.roadmap = object_planning::Roadmap(object_planning::provenanceFor(space, *ctx.scene));
    std::printf("tangle serve: %s does not exist yet: an empty roadmap (Grow adds to it, Save writes it)\n",
                settings.roadmap_file.c_str());
  } else {
    // Fixtures that changed are revalidated here; Save writes the revalidated roadmap.
    ctx.roadmap = *roadmapFor(*ctx.scene, settings.roadmap_file);
  }
  // The problems of the class the scene belongs to (its folder's manifest), planned in this
  // scene; a scene of no class offers none, and the page places start and goal by hand.
  if (const auto c = scene::findClassOfScene(scene_file, problemClasses())) {
    for (const auto& entry : c->problems) ctx.problems.emplace(entry.name, scene::loadProblem(entry.file, scene_file));
    std::printf("tangle serve: the %zu problems of class %s (%s)\n", c->problems.size(), c->name.c_str(),
                c->folder.c_str());
  } else {
    std::printf(
        "tangle serve: the scene belongs to no problem class (no manifest.yaml beside it or above it, none on the "
        "search path): no problems offered, start and goal are placed by hand\n");
  }
  viewer::ViewerServer server(std::move(ctx), settings);
  std::string error;
  if (!server.bind(error)) throw scene::SceneError("--host/--port", 0, "", error);  // bad input: exit 2
  running = &server;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::printf("tangle serve: http://%s:%d/ (scene %s, roadmap %s); Ctrl-C stops\n", settings.host.c_str(),
              server.port(), scene_file.c_str(), settings.roadmap_file.c_str());
  std::fflush(stdout);
  server.run();
  running = nullptr;
  if (server.unsavedChanges())
    std::fprintf(stderr,
                 "tangle serve: warning: the roadmap changed since the last Save (%zu vertices grown, %zu deleted, or "
                 "an Undo) and was not saved to %s\n",
                 server.unsavedVertices(), server.unsavedDeletions(), server.roadmapFile().c_str());
  std::printf("tangle serve: stopped\n");
}

}  // namespace

void addServeCommand(CLI::App& app) {
  static ServeOptions o;
  auto* cmd =
      app.add_subcommand("serve", "Serve the viewer and roadmap editor (open the printed address in a browser)");
  cmd->add_option("--port", o.server.port, "TCP port (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", o.server.host, "address to listen on (loopback by default; 0.0.0.0 exposes it)")
      ->capture_default_str();
  cmd->add_option("--scene", o.scene,
                  "scene file (default: the first bundled class's); its class's problems are offered");
  cmd->add_option("--roadmap", o.roadmap, "roadmap file to load and Save to (default: the scene's)");
  cmd->add_option("--web", o.web, "folder of the built viewer (default: web/dist of the source tree)");
  cmd->add_option("--plan-time-limit", o.server.plan_time_limit, "seconds per Plan request")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  cmd->add_option("--grow-time", o.server.grow_planner_time, "seconds of RunPlanner per Grow request")
      ->capture_default_str()
      ->check(finiteIn(0, 3600, true));
  cmd->add_option("--max-body", o.server.max_body_bytes, "largest request body [bytes]")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  cmd->add_option("--seed", o.seed, "random seed (OMPL)")->capture_default_str();
  o.robot.addOptions(cmd);
  cmd->callback([] { serve(o); });
}

}  // namespace tangle::app
