// libFuzzer: grasp files, key-configuration files and problem-class manifests, each input
// tried as all three beside the bundled scene's files: each loads or throws scene::SceneError.
#include "fuzz_common.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/object_planning/KeyConfigurations.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::shared_ptr<const tangle::scene::Scene> scene = [] {
    for (const char* f : {"scene.yaml", "ring_grasps.yaml", "roadmap.json", "takeout.yaml", "flip_reinsert.yaml",
                          "change_hole.yaml", "center_hook.yaml"})
      std::filesystem::copy_file(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card" / f,
                                 tangle::fuzz::scratchFile(f), std::filesystem::copy_options::overwrite_existing);
    return tangle::scene::loadScene(tangle::fuzz::scratchFile("scene.yaml"));
  }();
  const auto grasps = tangle::fuzz::writeInput("input_grasps.yaml", data, size);
  try {
    const auto set = tangle::manipulation::loadGraspSet(grasps);
    tangle::manipulation::requireGraspsFit(set, scene->object);
  } catch (const tangle::scene::SceneError&) {
  }
  try {
    (void)tangle::object_planning::loadKeyConfigurations(grasps, *scene);
  } catch (const tangle::scene::SceneError&) {
  }
  const auto manifest = tangle::fuzz::writeInput("manifest.yaml", data, size);
  try {
    (void)tangle::scene::loadProblemClass(manifest.parent_path());
  } catch (const tangle::scene::SceneError&) {
  }
  return 0;
}
