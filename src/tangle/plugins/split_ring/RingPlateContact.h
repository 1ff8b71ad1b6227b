#pragma once
/// \file
/// \brief An exact collision test between a split ring and a plate with round holes: the
///        object level's inner loop, which FCL's mesh-mesh traversal serves at ~15 us a
///        check because the ring wraps around the card and the trees overlap everywhere.

#include "tangle/collision/ContactTests.h"
#include "tangle/geometry/HoledPlate.h"
#include "tangle/geometry/Pose.h"
#include "tangle/geometry/SplitRing.h"

namespace tangle::collision {

/// \brief Tests the true torus segment (wire radius r around an arc, flat end caps on the
///        planes through the ring's axis) against the plate. Branch and bound along the arc
///        with the Lipschitz bound of the distance; Unknown only when a contact within a
///        ball of radius r of an end cap can be neither proved nor excluded.
ExactContact ringPlateContact(const geometry::RingParams& ring, const geometry::Pose& ring_pose,
                              const geometry::CardParams& plate, const geometry::Pose& plate_pose) noexcept;

/// \brief True when the ring is certainly more than `margin` [m] from the plate (false when
///        unsure): no point of its centreline arc comes within the wire radius plus `margin`.
bool ringPlateSeparated(const geometry::RingParams& ring, const geometry::Pose& ring_pose,
                        const geometry::CardParams& plate, const geometry::Pose& plate_pose, double margin) noexcept;

/// \brief The contact-test plug-in `split_ring_plate`: the exact ring-plate pair test and
///        its separation test, for scenes that declare it (`contact_tests:`).
ContactTestPlugin splitRingPlatePlugin();

}  // namespace tangle::collision
