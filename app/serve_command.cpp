// `tangle serve`: the viewer and roadmap editor in the browser (src/tangle/viewer).
#include <ompl/util/RandomNumbers.h>

#include <csignal>
#include <cstdio>

#include "commands.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/viewer/ViewerServer.h"

namespace tangle::app {
namespace {

struct ServeOptions {
  std::string scene = (bundledProblemDir() / "scene.yaml").string(), roadmap, web, urdf = bundledUrdf().string(), srdf = bundledSrdf().string();
  viewer::ServerSettings server;
  unsigned seed = 1;
};

viewer::ViewerServer* running = nullptr;
void onSignal(int) {
  if (running) running->stop();
}

void serve(const ServeOptions& o) {
  ompl::RNG::setSeed(o.seed);
  viewer::ServerContext ctx;
  ctx.scene = scene::loadScene(o.scene);
  ctx.model = robot::RobotModel::load(o.urdf, o.srdf);
  ctx.grasps = manipulation::loadGraspSet(ctx.scene->object.grasps_file);
  viewer::ServerSettings settings = o.server;
  settings.roadmap_file = o.roadmap.empty() ? ctx.scene->roadmap_file : std::filesystem::path(o.roadmap);
  if (!o.web.empty()) settings.web_dir = o.web;
  ctx.roadmap = object_planning::loadRoadmap(settings.roadmap_file);
  // The bundled problems when serving the bundled scene; the page offers them.
  for (const char* name : kBundledProblems) {
    auto p = scene::loadProblem(bundledProblemDir() / (std::string(name) + ".yaml"), o.scene);
    ctx.problems.emplace(name, std::move(p));
  }
  viewer::ViewerServer server(std::move(ctx), settings);
  std::string error;
  if (!server.bind(error)) throw std::runtime_error(error);
  running = &server;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::printf("tangle serve: http://%s:%d/ (scene %s, roadmap %s); Ctrl-C stops\n", settings.host.c_str(), server.port(), o.scene.c_str(),
              settings.roadmap_file.c_str());
  std::fflush(stdout);
  server.run();
  running = nullptr;
  std::printf("tangle serve: stopped\n");
}

}  // namespace

void addServeCommand(CLI::App& app) {
  static ServeOptions o;
  auto* cmd = app.add_subcommand("serve", "Serve the viewer and roadmap editor (open the printed address in a browser)");
  cmd->add_option("--port", o.server.port, "TCP port (0: any free one, printed)")->capture_default_str();
  cmd->add_option("--host", o.server.host, "address to listen on (loopback by default; 0.0.0.0 exposes it)")->capture_default_str();
  cmd->add_option("--scene", o.scene, "scene file")->capture_default_str();
  cmd->add_option("--roadmap", o.roadmap, "roadmap file to load and Save to (default: the scene's)");
  cmd->add_option("--web", o.web, "folder of the built viewer (default: web/dist of the source tree)");
  cmd->add_option("--plan-time-limit", o.server.plan_time_limit, "seconds per Plan request")->capture_default_str();
  cmd->add_option("--grow-time", o.server.grow_planner_time, "seconds of RunPlanner per Grow request")->capture_default_str();
  cmd->add_option("--max-body", o.server.max_body_bytes, "largest request body [bytes]")->capture_default_str();
  cmd->add_option("--seed", o.seed, "random seed (OMPL)")->capture_default_str();
  cmd->add_option("--urdf", o.urdf, "robot URDF")->capture_default_str();
  cmd->add_option("--srdf", o.srdf, "robot SRDF")->capture_default_str();
  cmd->callback([] { serve(o); });
}

}  // namespace tangle::app
