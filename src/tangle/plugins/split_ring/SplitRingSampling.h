#pragma once
/// \file
/// \brief The split ring's sampler plug-in (`sampling: {plugin: split_ring_threading}` in a
///        scene): the missing arc aimed at the fixtures' surfaces, threading coordinates
///        against plate fixtures (RingThreading.h), rolls about the ring's axis; for a plate
///        object threaded on a split ring fixture, the same samplers drawing the ring's pose
///        against the plate.

#include "tangle/object_planning/PassageSamplers.h"

namespace tangle::object_planning {

/// \brief Shares of the split ring's samplers.
struct RingSamplerShares {
  double straddle = 0.15;       ///< the missing arc across a fixture's surface
  double crossing = 0.25;       ///< drawn in threading coordinates (plate fixtures only)
  double perturb = 0.25;        ///< vertex moves: rolls about the ring's axis or twists keeping the gap on its crossing
  double walk_roll = 0.3;       ///< of the walks, those that roll the ring about its axis
  double walk_roll_step = 0.1;  ///< [rad]
};

/// \brief The split ring's set (threading coordinates where the scene has plate fixtures). For
///        a plate object among split ring fixtures, the same set per ring, drawing the ring's
///        pose against the plate (the object's pose follows). std::invalid_argument when the
///        scene is neither.
PassageSampling ringPassageSampling(const scene::Scene& scene, SamplerScales scales, RingSamplerShares shares);

/// \brief The plug-in: ringPassageSampling with the shares as its parameters.
SamplingPlugin splitRingSamplingPlugin();

}  // namespace tangle::object_planning
