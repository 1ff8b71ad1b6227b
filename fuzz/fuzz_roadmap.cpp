// libFuzzer: the roadmap loader. Loads (and then its components and distances work) or throws
// scene::SceneError.
#include "fuzz_common.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/scene/SceneError.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = tangle::fuzz::writeInput("input.json", data, size);
  try {
    const auto roadmap = tangle::object_planning::loadRoadmap(file);
    (void)roadmap.componentSizes();
    for (std::size_t v = 0; v < roadmap.vertices().size() && v < 8; ++v)
      (void)roadmap.within(roadmap.vertices()[v].pose, 0.1, 4);
  } catch (const tangle::scene::SceneError&) {
  }
  return 0;
}
