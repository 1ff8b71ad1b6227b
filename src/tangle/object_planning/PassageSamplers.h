#pragma once
/// \file
/// \brief The automatic builder's samplers, behind one interface. General narrow-passage
///        samplers serve any object among any fixtures: uniform, Gaussian (Boor et al. 1999),
///        bridge test (Hsu et al. 2003), contact with the fixtures' surfaces with a retraction
///        step, and perturbations of roadmap vertices. An object with its own passage
///        knowledge plugs in its own set, declared by its scene (SamplingPlugin; the bundled
///        ones are in src/tangle/plugins/). Poses are in the scene's reference frame.

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tangle/geometry/MeshSampling.h"
#include "tangle/geometry/Pose.h"
#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief What a sampler may read while the builder runs.
struct SamplingContext {
  const Roadmap& roadmap;
  ObjectSpace& space;
  /// A vertex to grow from, drawn by the builder (mostly from the components of unserved ends).
  std::function<std::size_t()> pick_base;
};

/// \brief Draws candidate object poses. Immutable: all randomness comes from the caller's rng.
class PoseSampler {
 public:
  virtual ~PoseSampler() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  /// \brief A candidate (the builder checks it), or nothing when this draw found none.
  [[nodiscard]] virtual std::optional<geometry::Pose> sample(std::mt19937& rng,
                                                             const SamplingContext& context) const = 0;
};

/// \brief One step of a walk from a vertex, drawn once and repeated: the next pose from the
///        current one, or nothing to stop.
using WalkStep = std::function<std::optional<geometry::Pose>(const geometry::Pose&)>;

/// \brief How walks step. A walk goes as far as the passage lets it, so its step should
///        follow the passages' own directions where the object knows them.
class WalkModel {
 public:
  virtual ~WalkModel() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  [[nodiscard]] virtual WalkStep start(const geometry::Pose& from, std::mt19937& rng) const = 0;
};

/// \brief A sampler and the share of the builder's draws it gets.
struct WeightedSampler {
  std::shared_ptr<const PoseSampler> sampler;
  double share = 0.0;
};

/// \brief Sizes the samplers are scaled by.
struct SamplerScales {
  double sigma_position = 0.004;     ///< [m]
  double sigma_angle = 0.08;         ///< [rad]
  double walk_step = 0.5;            ///< a walk's twist step, in sigma_position and sigma_angle
  double contact_gap = 0.002;        ///< [m] how far off a fixture's surface a contact sample lands
  std::size_t retraction_steps = 8;  ///< steps of contact_gap away from the surface while in collision
};

/// \brief The samplers of one build: draws go to `samplers` by share, to the walk with the
///        builder's walk share, and the rest to uniform samples.
struct PassageSampling {
  std::string name;
  std::vector<WeightedSampler> samplers;
  std::shared_ptr<const WalkModel> walk;
};

/// \brief Shares of the general samplers.
struct GeneralSamplerShares {
  double contact = 0.25;  ///< the object touching a fixture's surface, retracted until free
  double gaussian = 0.1;  ///< Gaussian pairs, the free one of a free/colliding pair
  double bridge = 0.1;    ///< the free midpoint of two colliding poses
  double perturb = 0.25;  ///< Gaussian steps from a roadmap vertex, small or ten times larger
};

/// \brief The fixtures' surfaces, in the reference frame.
geometry::SurfacePoints fixtureSurfaces(const scene::Scene& scene);

/// \brief Uniform in the space's bounds, orientation uniform.
std::shared_ptr<const PoseSampler> uniformSampler();
/// \brief Gaussian near the fixtures (Boor et al.): a pose near a fixture and a Gaussian
///        neighbour; the free one when exactly one is free.
std::shared_ptr<const PoseSampler> gaussianSampler(const scene::Scene& scene, SamplerScales scales);
/// \brief Bridge test (Hsu et al.): two colliding poses a Gaussian step apart whose midpoint is free.
std::shared_ptr<const PoseSampler> bridgeSampler(const scene::Scene& scene, SamplerScales scales);
/// \brief A point of the object's surface put against a point of a fixture's surface, the
///        normals opposed, turned at random about the normal, `contact_gap` off it, and
///        retracted along the normal while in collision. Nothing when the scene has no
///        mesh-backed fixture.
std::shared_ptr<const PoseSampler> contactSampler(const scene::Scene& scene, SamplerScales scales);
/// \brief A Gaussian twist of a roadmap vertex (the builder's pick), at one or ten times the sigmas.
std::shared_ptr<const PoseSampler> perturbSampler(SamplerScales scales);
/// \brief Walks with a constant Gaussian twist step.
std::shared_ptr<const WalkModel> twistWalk(SamplerScales scales);

/// \brief The general set, for any object.
PassageSampling generalPassageSampling(const scene::Scene& scene, SamplerScales scales, GeneralSamplerShares shares);

/// \brief A parameter of a sampler plug-in: its name in the scene's declaration, its default,
///        the range it must lie in, and what it does.
struct SamplerParameter {
  std::string name;
  double value = 0.0;
  double lower = 0.0, upper = 1.0;
  std::string doc;
};

/// \brief Parameter values by name.
using SamplerParameters = std::map<std::string, double>;

/// \brief A sampler set a scene may declare for its object (`sampling: {plugin: NAME, ...}`,
///        docs/scene-format.md): what an object with its own passage knowledge brings to the
///        automatic builder. `make` gets every parameter, the declared values over the defaults.
struct SamplingPlugin {
  std::string name;
  std::string description;
  std::vector<SamplerParameter> parameters;
  std::function<PassageSampling(const scene::Scene&, SamplerScales, const SamplerParameters&)> make;
};

/// \brief The sampler plug-ins tangle knows (src/tangle/plugins/), by name.
const std::vector<SamplingPlugin>& samplingPlugins();

/// \brief The sampler set the scene declares, its parameters the declared values over the
///        defaults and `overrides` over both; nothing when the scene declares none.
///        std::invalid_argument naming the scene's file and the plug-in or parameter that is
///        unknown or out of range.
std::optional<PassageSampling> declaredPassageSampling(const scene::Scene& scene, SamplerScales scales,
                                                       const SamplerParameters& overrides = {});

/// \brief A copy of `scene` whose object is `padding` [m] thicker all round (each shape as its
///        kind says: a primitive's radius or size, a procedural shape's own parameters, a
///        mesh's vertices moved out along their normals). The builder certifies
///        what it keeps against it. std::invalid_argument for a negative or non-finite padding.
scene::Scene withPaddedObject(const scene::Scene& scene, double padding);

}  // namespace tangle::object_planning
