#pragma once
/// \file
/// \brief `tangle serve`: the viewer's web page and its JSON API (cpp-httplib), the human in
///        the loop: see the scene and the roadmap, place start and goal poses, grow the roadmap
///        (Algorithm 1), save it, plan and play. Loopback by default; request bodies and planning
///        times are bounded; every bad request gets a 4xx and a JSON message. The API is listed
///        in docs/viewer.md.

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "tangle/manipulation/GraspSet.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"

namespace tangle::viewer {

/// \brief Settings of the server.
struct ServerSettings {
  std::string host = "127.0.0.1";          ///< loopback unless asked otherwise
  int port = 8080;                         ///< 0: any free port (see ViewerServer::port)
  std::size_t max_body_bytes = 32u << 20;  ///< larger request bodies get 413 (a plan file is a few MB)
  double plan_time_limit = 60.0;           ///< [s] per plan request
  double grow_planner_time = 5.0;          ///< [s] RunPlanner's bound per grow request
  std::filesystem::path web_dir;           ///< the built viewer (defaultWebDir() when empty)
  std::filesystem::path roadmap_file;      ///< what Save writes (the scene's roadmap when empty)
  /// POSTs must carry the page's X-Tangle-Token (GET /api/session): no other site's page can.
  bool require_token = true;
  std::size_t max_queued_plans = 2;  ///< plan requests beyond the running one and this many waiting get 503
  /// HTTP worker threads: each connection holds one while it is open, so this many slow
  /// clients at once hold them all.
  std::size_t worker_threads = 128;
  int keep_alive_seconds = 2;  ///< an idle keep-alive connection is closed after this
};

/// \brief What the server works on. The problems list the tasks the page offers (may be none:
///        the page then places start and goal by hand).
struct ServerContext {
  std::shared_ptr<const scene::Scene> scene;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  object_planning::Roadmap roadmap;
  std::map<std::string, scene::Problem> problems;  ///< by name; the first gives the robot's start
};

/// \brief The server. Requests that change or use the roadmap are serialised.
class ViewerServer {
 public:
  ViewerServer(ServerContext context, ServerSettings settings);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// \brief Binds the socket; false (with the reason in `error`) when it cannot.
  bool bind(std::string& error);
  /// \brief The bound port (after bind()).
  [[nodiscard]] int port() const;
  /// \brief The token POST requests must carry as X-Tangle-Token (also GET /api/session).
  [[nodiscard]] const std::string& token() const;
  /// \brief Vertices Grow added since the last Save (what stopping now would lose).
  [[nodiscard]] std::size_t unsavedVertices() const;
  /// \brief Vertices deleted from the page since the last Save.
  [[nodiscard]] std::size_t unsavedDeletions() const;
  /// \brief Whether the roadmap differs from what was last saved (or loaded): Grow, Delete, Undo.
  [[nodiscard]] bool unsavedChanges() const;
  /// \brief The file Save writes.
  [[nodiscard]] const std::filesystem::path& roadmapFile() const;
  /// \brief Serves until stop() (blocks).
  void run();
  /// \brief Makes run() return; callable from another thread.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tangle::viewer
