// Your own scene from C++, level 1: load a scene file (docs/scene-format.md), build its object
// roadmap from empty for one start and goal (two of the scene's named poses), query it, check
// the object's path independently and store the roadmap:
//   own_scene SCENE.yaml START GOAL [SECONDS] [SEED]   (writes roadmap.json)
// Build against an installed tangle: examples/cpp/CMakeLists.txt (find_package(tangle)).
#include <ompl/util/Console.h>

#include <cstdio>
#include <string>

#include "tangle/tangle.h"

int main(int argc, char** argv) {
  using namespace tangle;
  namespace op = tangle::object_planning;
  if (argc < 4) {
    std::fprintf(stderr, "usage: own_scene SCENE.yaml START GOAL [SECONDS] [SEED]\n");
    return 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto scene = scene::loadScene(argv[1]);  // a bad file throws scene::SceneError naming it and the field
  op::ObjectSpace space(*scene, op::Obstacles::All);
  const geometry::Pose to_frame = space.frame().inverse(Eigen::Isometry);  // the roadmap lives in the reference frame
  const op::ServeRequest request("own", to_frame * scene->worldPose(argv[2]), to_frame * scene->worldPose(argv[3]));

  op::AutoBuildSettings settings;  // plain values with defaults
  settings.time_limit = argc > 4 ? std::stod(argv[4]) : 120.0;
  settings.seed = argc > 5 ? static_cast<std::uint32_t>(std::stoul(argv[5])) : 1;
  op::seedOmpl(settings.seed);  // the builder's bridging planner draws from OMPL's stream
  op::Roadmap roadmap(op::RoadmapProvenance{op::geometryFingerprint(*scene, space.settings().resolution),
                                            op::fixturePoses(*scene), scene->reference_frame,
                                            space.settings().resolution, space.objectRadius()});
  op::ObjectSpace certify(op::withPaddedObject(*scene, settings.certify_padding), op::Obstacles::All);
  const auto built = op::buildRoadmapAutomatically(roadmap, space, certify, *scene, {request}, settings);
  std::printf("samplers: %s; %zu vertices, %zu edges after %.1f s: %s\n", built.sampling.c_str(), built.vertices,
              built.edges, built.time_s, built.served ? "served" : "not served");
  if (!built.served) return 1;

  op::RoadmapQuery query(std::make_shared<const op::Roadmap>(roadmap), *scene);
  const auto path = query.query(request.start, request.goal);
  if (!path.success()) {
    std::printf("no object path: %s\n", path.reason.c_str());
    return 1;
  }
  std::vector<geometry::Pose> world;
  for (const auto& p : path.waypoints) world.push_back(query.fullSpace().frame() * p);
  const auto check = op::checkObjectPath(*scene, world);  // its own meshes, finely
  std::printf("object path: %zu poses, %s\n", world.size(), check.valid ? "checked: free" : check.reason.c_str());
  op::saveRoadmap(roadmap, "roadmap.json");
  return check.valid ? 0 : 1;
}
