#pragma once
/// \file
/// \brief Everything of `tangle::core` a user plans with, in one include: scenes and problems,
///        the robot, level 1 (the object's roadmap: load, grow, build, query, check a path),
///        level 2 (planManipulation, replanning, the take-over steps), the plan file, its timing
///        and the independent validator. The viewer (`tangle/viewer/`) and the benchmarks
///        (`tangle/benchmark/`) are libraries of their own, included on their own.

#include "tangle/geometry/Pose.h"
#include "tangle/manipulation/Failure.h"
#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/Replan.h"
#include "tangle/manipulation/TakeOverSteps.h"
#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/Scene.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/validation/PlanValidator.h"
