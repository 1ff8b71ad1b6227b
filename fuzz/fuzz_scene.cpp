// libFuzzer: the scene and problem parser. Any input either loads or throws scene::SceneError;
// nothing else (no crash, no other exception, no hang). The bundled scene's folder is the
// problem's neighbour so that a problem naming scene.yaml resolves.
#include "fuzz_common.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool neighbours = [] {
    // The files a scene or problem names, beside the input: the bundled ones.
    for (const char* f : {"scene.yaml", "ring_grasps.yaml", "roadmap.json", "key_configurations.yaml"})
      std::filesystem::copy_file(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card" / f,
                                 tangle::fuzz::scratchFile(f), std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)neighbours;
  const auto file = tangle::fuzz::writeInput("input.yaml", data, size);
  try {
    tangle::scene::loadScene(file);
  } catch (const tangle::scene::SceneError&) {
  }
  try {
    tangle::scene::loadProblem(file);
  } catch (const tangle::scene::SceneError&) {
  }
  return 0;
}
