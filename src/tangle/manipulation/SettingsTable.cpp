// Level 2's tunables by name (ManipulationSettings.h says what each does at length).
#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/ManipulationSettings.h"

namespace tangle::manipulation {
namespace {

using Field = util::SettingField<ManipulationSettings>;

// The name is the field's path in ManipulationSettings: one spelling for both.
#define TANGLE_SETTING(path) \
#path, [](auto& s) -> auto& { return s.path; }

std::vector<Field> searchFields() {
  using util::settingField;
  using S = ManipulationSettings;
  return {
      // The grasp search.
      settingField<S>(TANGLE_SETTING(search.max_grasps), 1, 10000, "", "deepest chain of grasps tried"),
      settingField<S>(TANGLE_SETTING(search.earlier_handover_points), 0, 100, "",
                      "earlier states of a transfer also tried for a handover when the last fails"),
      settingField<S>(TANGLE_SETTING(search.put_down_points), 0, 100, "",
                      "resting states of a transfer tried for putting the object down and taking it again"),
      settingField<S>(TANGLE_SETTING(stall_take_overs), 1, 100000, "",
                      "take-overs without carrying the object farther before a path is given up"),
      settingField<S>(TANGLE_SETTING(idle_stalls), 0, 1000, "",
                      "stalls in a row, with nothing left to try, before the search gives up (0: never)"),
      settingField<S>(TANGLE_SETTING(first_state_attempts), 1, 100, "",
                      "IK branches tried for a grasp's first state when one collides"),
      // Following the object path.
      settingField<S>(TANGLE_SETTING(follow.max_joint_jump), 1e-3, 3.2, "rad",
                      "largest joint change between two object path states"),
      settingField<S>(TANGLE_SETTING(follow.resolution), 1e-4, 0.1, "m",
                      "states between path states are checked when a link or the object moves more than this"),
      settingField<S>(TANGLE_SETTING(follow.ik.position_tolerance), 1e-7, 1e-2, "m", "following IK: position"),
      settingField<S>(TANGLE_SETTING(follow.ik.orientation_tolerance), 1e-6, 0.1, "rad", "following IK: orientation"),
      settingField<S>(TANGLE_SETTING(follow.ik.max_iterations), 1, 10000, "", "following IK: iterations per attempt"),
      settingField<S>(TANGLE_SETTING(follow.ik.max_restarts), 0, 10000, "",
                      "first state's global IK: restarts (0: as many as its time allows)"),
      // Other object paths and more grasps.
      settingField<S>(TANGLE_SETTING(max_object_paths), 1, 100, "", "object paths level 1 is asked for, in all"),
      settingField<S>(TANGLE_SETTING(avoid_states), 1, 10000, "",
                      "path states from the first one no grasp passed that a new path routes around"),
      settingField<S>(TANGLE_SETTING(avoid_step), 1, 1000, "", "every this many of those given to level 1"),
      settingField<S>(TANGLE_SETTING(lead_in_back), 1, 100000, "",
                      "a blocked given path: level 1 takes over this many states before the block first"),
      settingField<S>(TANGLE_SETTING(lead_in_growth), 2, 100, "", "then this many times as many, back to the start"),
      settingField<S>(TANGLE_SETTING(more_grasps), 0, 1024, "",
                      "grasps generated a batch when the given set does not do"),
      settingField<S>(TANGLE_SETTING(more_grasp_rounds), 0, 16, "", "batches of generated grasps"),
      settingField<S>(TANGLE_SETTING(squeeze_margin), 0, 0.01, "m",
                      "a given grasp pressing deeper than the validator's limit less this is left out"),
      settingField<S>(TANGLE_SETTING(hand_depth.object_spacing), 1e-5, 0.1, "m",
                      "that depth: the object's surface sampled about this far apart"),
      settingField<S>(TANGLE_SETTING(hand_depth.max_object_points), 1, 10000000, "",
                      "... with at most this many points"),
      settingField<S>(TANGLE_SETTING(hand_depth.hand_spacing), 1e-5, 0.1, "m", "... the hand's bodies this far apart"),
  };
}

std::vector<Field> levelOneAndArmFields() {
  using util::settingField;
  using S = ManipulationSettings;
  return {
      // Level 1's queries.
      settingField<S>(TANGLE_SETTING(query.connect_radius), 1e-3, 10, "m",
                      "start and goal link to roadmap vertices this near (point travel)"),
      settingField<S>(TANGLE_SETTING(query.max_connect_radius), 1e-3, 10, "m", "the radius doubled up to this"),
      settingField<S>(TANGLE_SETTING(query.max_connections), 1, 1000, "", "nearest vertices tried for start and goal"),
      settingField<S>(TANGLE_SETTING(query.simplify), 0, 1, "", "shortcut the object path (1) or not (0)"),
      settingField<S>(TANGLE_SETTING(query.shortcut_attempts), 0, 100000, "", "shortcuts tried"),
      settingField<S>(TANGLE_SETTING(query.time_limit), 1e-3, 86400, "s", "one query"),
      settingField<S>(TANGLE_SETTING(query.repair_iterations), 0, 1000000, "",
                      "planner iterations repairing a blocked route"),
      settingField<S>(TANGLE_SETTING(query.bridge_iterations), 0, 1000000, "",
                      "planner iterations bridging two roadmap components"),
      settingField<S>(TANGLE_SETTING(query.max_bridges), 0, 100, "", "bridges tried"),
      settingField<S>(TANGLE_SETTING(query.link_iterations), 0, 1000000, "",
                      "planner iterations linking start or goal out of a passage"),
      settingField<S>(TANGLE_SETTING(query.link_candidates), 1, 100, "", "vertices a link is tried to"),
      settingField<S>(TANGLE_SETTING(query.link_range), 1e-4, 1, "m", "the link planner's step"),
      settingField<S>(TANGLE_SETTING(query.grow_time), 0, 86400, "s",
                      "time the automatic builder may grow the roadmap in this scene (0: never)"),
      settingField<S>(TANGLE_SETTING(query.avoid_radius), 1e-4, 1, "m",
                      "a path routed around a pose keeps this far from it (point travel)"),
      settingField<S>(TANGLE_SETTING(query.avoid_factor), 1, 1000, "", "cost factor of roadmap edges near it"),
      settingField<S>(TANGLE_SETTING(query.certify_resolution), 1e-5, 0.01, "m",
                      "the path is checked again this finely (point travel)"),
      // Arm motions.
      settingField<S>(TANGLE_SETTING(arm.max_iterations), 0, 1000000, "",
                      "arm planner iterations per call (0: no bound)"),
      settingField<S>(TANGLE_SETTING(arm.time_limit), 1e-3, 86400, "s", "per call, behind max_iterations"),
      settingField<S>(TANGLE_SETTING(arm.resolution), 1e-4, 0.1, "m",
                      "largest arm point travel between checked states"),
      settingField<S>(TANGLE_SETTING(arm.certify_resolution), 0, 0.1, "m",
                      "planned paths checked again this finely (0: not)"),
      settingField<S>(TANGLE_SETTING(arm.simplify), 0, 1, "", "shorten arm paths (1) or not (0)"),
      settingField<S>(TANGLE_SETTING(arm.max_joint_jump), 1e-3, 3.2, "rad",
                      "straight moves: largest joint change a step"),
      settingField<S>(TANGLE_SETTING(arm.straight_step), 1e-4, 0.1, "m", "straight moves: Cartesian step"),
      settingField<S>(TANGLE_SETTING(carry_ik_attempts), 1, 1000, "",
                      "IK tries for the arm where it puts the object down"),
      settingField<S>(TANGLE_SETTING(carry_step), 1e-3, 1, "rad",
                      "carrying to a put-down: waypoints at most this far apart"),
      // Generated grasps.
      settingField<S>(TANGLE_SETTING(grasp_generation.surface_samples), 1, 1000000, "",
                      "surface points tried as one side of a grasp pair"),
      settingField<S>(TANGLE_SETTING(grasp_generation.friction_coefficient), 0.01, 2, "",
                      "each contact normal within atan(mu) of the closing line"),
      settingField<S>(TANGLE_SETTING(grasp_generation.approaches), 1, 360, "", "approach directions about each pair"),
      settingField<S>(TANGLE_SETTING(grasp_generation.grasps_per_point), 1, 360, "", "grasps kept at one pair"),
      settingField<S>(TANGLE_SETTING(grasp_generation.squeeze), 0, 0.01, "m", "closed fingers press this far in"),
      settingField<S>(TANGLE_SETTING(grasp_generation.clearance), 0, 0.05, "m",
                      "open fingers beside the object, per side"),
      settingField<S>(TANGLE_SETTING(grasp_generation.min_width), 0, 0.5, "m", "thinner pairs are skipped"),
      settingField<S>(TANGLE_SETTING(grasp_generation.pre_grasp_distance), 0.001, 0.5, "m", "the straight approach"),
      settingField<S>(TANGLE_SETTING(grasp_generation.min_position_gap), 0, 1, "m", "kept grasps differ this much ..."),
      settingField<S>(TANGLE_SETTING(grasp_generation.min_angle_gap), 0, 3.2, "rad", "... or this much"),
      settingField<S>(TANGLE_SETTING(grasp_generation.time_limit), 0.01, 86400, "s",
                      "trying grasps stops here (within the plan's own limit)"),
  };
}

std::vector<Field> putDownPlacementAndTimingFields() {
  using util::settingField;
  using S = ManipulationSettings;
  return {
      // Putting the object down.
      settingField<S>(TANGLE_SETTING(put_down.max_paths), 0, 100, "", "object paths through a placement (0: none)"),
      settingField<S>(TANGLE_SETTING(put_down.orientations), 1, 1000, "", "stable resting orientations kept"),
      settingField<S>(TANGLE_SETTING(put_down.yaws), 1, 360, "", "turns about the vertical per orientation"),
      settingField<S>(TANGLE_SETTING(put_down.grid), 1e-3, 1, "m", "between positions tried on a face"),
      settingField<S>(TANGLE_SETTING(put_down.edge_inset), 0, 1, "m", "positions this far inside a face's edge"),
      settingField<S>(TANGLE_SETTING(put_down.max_distance), 1e-3, 10, "m",
                      "placements this near where the arms got stuck"),
      settingField<S>(TANGLE_SETTING(put_down.clearance), 0, 0.01, "m", "the object is let go this high over the face"),
      settingField<S>(TANGLE_SETTING(put_down.contact_tolerance), 1e-6, 0.01, "m", "points this near the lowest touch"),
      settingField<S>(TANGLE_SETTING(put_down.min_margin), 0, 0.1, "m",
                      "the centre of mass this far inside what carries it"),
      settingField<S>(TANGLE_SETTING(put_down.max_gap), 0, 0.1, "m",
                      "a path state this near over a face may rest there"),
      settingField<S>(TANGLE_SETTING(put_down.scored), 1, 100000, "", "placements checked for one answer"),
      settingField<S>(TANGLE_SETTING(put_down.tried), 1, 1000, "", "of those, asked of level 1"),
      settingField<S>(TANGLE_SETTING(put_down.reach_grasps), 1, 1000, "", "grasps tried for reaching a placement"),
      settingField<S>(TANGLE_SETTING(put_down.reach_ik_restarts), 0, 1000, "", "IK restarts for each"),
      settingField<S>(TANGLE_SETTING(put_down.same_place_distance), 0, 1, "m",
                      "placements this near one asked for ..."),
      settingField<S>(TANGLE_SETTING(put_down.same_place_angle), 0, 3.2, "rad", "... are not asked for again"),
      settingField<S>(TANGLE_SETTING(put_down.max_down_directions), 6, 100000, "",
                      "down directions tried for resting orientations"),
      settingField<S>(TANGLE_SETTING(put_down.same_down_angle), 0, 1, "rad", "face normals this close count as one"),
      settingField<S>(TANGLE_SETTING(put_down.distinct_down_angle), 0, 3.2, "rad",
                      "kept orientations differ this much in their down direction"),
      settingField<S>(TANGLE_SETTING(put_down.turn_weight), 0, 10, "m/rad", "ranking placements: a turn as this shift"),
      // Where the robot stands.
      settingField<S>(TANGLE_SETTING(placement.candidates), 0, 100000, "", "placements drawn besides the problem's"),
      settingField<S>(TANGLE_SETTING(placement.path_samples), 1, 10000, "", "object path states each is scored on"),
      settingField<S>(TANGLE_SETTING(placement.grasps_tried), 1, 1000, "", "grasps per state and arm"),
      settingField<S>(TANGLE_SETTING(placement.ik_restarts), 0, 1000, "", "IK restarts per grasp"),
      settingField<S>(TANGLE_SETTING(placement.fallbacks), 0, 100, "", "next best placements tried on a dead end"),
      settingField<S>(TANGLE_SETTING(placement.turn_weight), 0, 10, "m/rad",
                      "ranking placements: a turn as this shift"),
      // Timing.
      settingField<S>(TANGLE_SETTING(timing.default_acceleration), 1e-3, 1000, "rad/s^2",
                      "where the joint limits give no acceleration"),
      settingField<S>(TANGLE_SETTING(timing.max_step), 1e-4, 1, "rad", "straight moves cut into steps of at most this"),
      settingField<S>(TANGLE_SETTING(timing.limit_margin), 0.1, 1, "", "the timing aims at this share of the limits"),
      // The validator the plan is checked by.
      settingField<S>(TANGLE_SETTING(validation.resolution), 1e-4, 0.003, "m",
                      "largest robot point travel between checked states (finer than the default only)"),
      settingField<S>(TANGLE_SETTING(validation.mesh_tolerance), 1e-6, 2e-5, "m",
                      "the validator's meshes within this of the true surfaces (finer only)"),
  };
}

}  // namespace

const std::vector<Field>& manipulationSettingsTable() {
  static const std::vector<Field> table = [] {
    std::vector<Field> all = searchFields();
    for (auto more : {levelOneAndArmFields(), putDownPlacementAndTimingFields()})
      all.insert(all.end(), more.begin(), more.end());
    return all;
  }();
  return table;
}

#undef TANGLE_SETTING

void checkSettings(const ManipulationSettings& settings) { checkGraspGenerationSettings(settings.grasp_generation); }

}  // namespace tangle::manipulation
