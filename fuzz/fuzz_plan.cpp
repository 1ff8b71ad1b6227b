// libFuzzer: the plan loader. Loads (and then writes back and reads again the same) or throws
// scene::SceneError.
#include <nlohmann/json.hpp>

#include "fuzz_common.h"
#include "tangle/plan/Plan.h"
#include "tangle/scene/SceneError.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = tangle::fuzz::writeInput("input.json", data, size);
  try {
    const auto plan = tangle::plan::loadPlan(file);
    const auto again = tangle::plan::planFromJson(tangle::plan::toJson(plan), "round trip");
    if (again.segments.size() != plan.segments.size()) __builtin_trap();
    (void)plan.duration();
  } catch (const tangle::scene::SceneError&) {
  }
  return 0;
}
