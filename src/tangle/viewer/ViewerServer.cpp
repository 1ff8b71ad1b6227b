#include "tangle/viewer/ViewerServer.h"

#include <malloc.h>
#include <sys/socket.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <random>
#include <stdexcept>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/scene/SceneError.h"
#include "tangle/viewer/PlanQueue.h"
#include "tangle/viewer/ViewerData.h"

// Last: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen headers included after it.
#include <httplib.h>

namespace tangle::viewer {

namespace {

using nlohmann::json;

// A request the client got wrong: its status and message.
struct BadRequest : std::runtime_error {
  int status;
  BadRequest(int s, const std::string& m) : std::runtime_error(m), status(s) {}
};

json bodyOf(const httplib::Request& req) {
  if (req.body.empty()) return json::object();
  json j = json::parse(req.body, nullptr, false);
  if (j.is_discarded()) throw BadRequest(400, "malformed JSON in the request body");
  if (!j.is_object()) throw BadRequest(400, "the request body must be a JSON object");
  return j;
}

geometry::Pose poseField(const json& body, const std::string& field) {
  if (!body.contains(field)) throw BadRequest(400, "missing field '" + field + "'");
  try {
    return poseFromJson(body[field], field);
  } catch (const std::invalid_argument& e) {
    throw BadRequest(400, e.what());
  }
}

template <class T>
T optionalField(const json& body, const std::string& field, T fallback) {
  if (!body.contains(field)) return fallback;
  try {
    return body[field].get<T>();
  } catch (const json::exception&) {
    throw BadRequest(400, "field '" + field + "' has the wrong type");
  }
}

// Answers are sent as they are: httplib compresses the exact types "application/json" and
// "application/javascript" (Brotli first, which Chromium asks for), which on a loopback
// connection gains nothing and costs the server more CPU than planning a short problem. With
// the charset named, the type is not on httplib's list.
constexpr const char* kJson = "application/json; charset=utf-8";

void reply(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_content(j.dump(), kJson);
}

// 128 random bits as hex: the page's proof that it came from this server.
std::string newToken() {
  std::random_device device;
  std::string token;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(device()));
    token += part;
  }
  return token;
}

// Compares the whole of both (no early exit on the first differing byte), so the time taken
// says nothing about how much of a guessed token was right.
bool sameSecret(const std::string& given, const std::string& secret) {
  unsigned char diff = given.size() == secret.size() ? 0 : 1;
  for (std::size_t i = 0; i < secret.size(); ++i)
    diff |= static_cast<unsigned char>(secret[i] ^ (i < given.size() ? given[i] : 0));
  return diff == 0;
}

// A JSON integer in [lo, hi]: the field's value, or a 400/422 naming it (never wrapped).
std::int64_t integerField(const json& body, const std::string& field, std::int64_t fallback, std::int64_t lo,
                          std::int64_t hi) {
  if (!body.contains(field)) return fallback;
  const auto& v = body[field];
  if (!v.is_number_integer()) throw BadRequest(400, "field '" + field + "': expected an integer");
  if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                             : v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
    throw BadRequest(
        422, "field '" + field + "': expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v.get<std::int64_t>();
}

std::string lowercase(std::string text) {
  for (auto& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Answers at least this large leave freed memory in the worker's malloc arena, which the
// allocator keeps; the connection that sent one trims the heap when it ends.
constexpr std::size_t kLargeAnswerBytes = 1u << 20;

// httplib's thread pool, with the heap trimmed after a connection that sent a large answer.
class TrimmingPool : public httplib::TaskQueue {
 public:
  TrimmingPool(std::size_t threads, std::atomic<bool>& large) : pool_(threads), large_(large) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([this, fn = std::move(fn)] {
      fn();
      if (large_.exchange(false)) ::malloc_trim(0);
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
  std::atomic<bool>& large_;
};

}  // namespace

struct ViewerServer::Impl {
  ServerContext ctx;
  ServerSettings settings;
  httplib::Server http;
  std::mutex mutex;       // the roadmap and the object spaces (their scratch)
  std::mutex plan_mutex;  // one plan at a time
  PlanQueue plans;        // admission: one plans, settings.max_queued_plans wait
  std::atomic<bool> stopping{false};
  std::atomic<bool> large_answers{false};  // an answer of kLargeAnswerBytes or more since the last trim
  socket_t listening_socket = INVALID_SOCKET;
  std::atomic<bool> cancel_plan{false};  // the running plan's cancel flag (Cancel on the page, or stop())
  // What the running plan last reported, for GET /api/plan/progress (under progress_mutex).
  struct Progress {
    bool running = false;
    std::string problem, stage;
    std::size_t lines = 0;
    std::chrono::steady_clock::time_point started;
    double last_time_s = -1.0;  // the last plan's planning time (-1: none yet)
    std::string last_status;
  };
  mutable std::mutex progress_mutex;
  Progress progress;
  std::size_t unsaved_vertices = 0;   // added by Grow since the last Save (under `mutex`)
  std::size_t unsaved_deletions = 0;  // vertices deleted since the last Save (under `mutex`)
  // The roadmap before each of the last edits (Grow, Delete), newest last: Undo restores it.
  // Each edit gives the roadmap a new generation; it is unsaved when that is not the saved one.
  std::uint64_t generation = 0, saved_generation = 0, generations = 0;
  struct Snapshot {
    object_planning::Roadmap roadmap;
    std::size_t unsaved_vertices, unsaved_deletions;
    std::uint64_t generation;
  };
  std::vector<Snapshot> undo;  // under `mutex`
  static constexpr std::size_t kUndoDepth = 16;
  [[nodiscard]] Snapshot snapshot() const { return {ctx.roadmap, unsaved_vertices, unsaved_deletions, generation}; }
  // Keeps `before` for Undo; the roadmap is now a new generation.
  void remember(Snapshot before) {
    if (undo.size() >= kUndoDepth) undo.erase(undo.begin());
    undo.push_back(std::move(before));
    generation = ++generations;
  }
  object_planning::ObjectSpace all, fixtures;
  geometry::Pose frame;
  json scene_json;
  int port = -1;
  const std::string token = newToken();

  Impl(ServerContext c, ServerSettings s)
      : ctx(std::move(c)),
        settings(std::move(s)),
        plans(settings.max_queued_plans),
        all(*ctx.scene, object_planning::Obstacles::All),
        fixtures(*ctx.scene, object_planning::Obstacles::Fixtures),
        frame(all.frame()) {
    if (settings.web_dir.empty()) settings.web_dir = defaultWebDir();
    if (settings.roadmap_file.empty()) settings.roadmap_file = ctx.scene->roadmap_file;
    if (!std::filesystem::exists(settings.web_dir / "index.html"))
      throw std::runtime_error("the viewer is not built (no " + (settings.web_dir / "index.html").string() +
                               "): run scripts/setup.sh");
    scene_json = sceneJson(*ctx.scene, *ctx.model, manipulation::startConfiguration(*ctx.model, templateProblem()));
    routes();
  }

  // Every handler: a BadRequest is its status, malformed JSON 400, anything else 500, each
  // with {"error": message}.
  template <class F>
  httplib::Server::Handler guarded(F f) {
    return [this, f](const httplib::Request& req, httplib::Response& res) {
      struct Counted {  // however the handler ends
        const httplib::Response& res;
        std::atomic<bool>& large;
        ~Counted() {
          if (res.body.size() >= kLargeAnswerBytes) large = true;
        }
      } counted{res, large_answers};
      try {
        f(req, res);
      } catch (const BadRequest& e) {
        reply(res, e.status, {{"error", e.what()}});
      } catch (const json::exception& e) {
        reply(res, 400, {{"error", std::string("bad JSON: ") + e.what()}});
      } catch (const std::invalid_argument& e) {
        reply(res, 422, {{"error", e.what()}});
      } catch (const scene::SceneError& e) {  // the problem, robot or grasp files cannot do what was asked
        reply(res, 422, {{"error", e.what()}});
      } catch (const std::exception& e) {
        reply(res, 500, {{"error", e.what()}});
      }
    };
  }

  json roadmapNow() const { return roadmapJson(ctx.roadmap, frame); }

  // The first problem, or (a scene of no class) a problem of the scene with the robot's defaults.
  [[nodiscard]] scene::Problem templateProblem() const {
    if (!ctx.problems.empty()) return ctx.problems.begin()->second;
    scene::Problem p;
    p.scene = ctx.scene;
    p.file = ctx.scene->file;
    return p;
  }

  // Host names this server answers to: loopback names and the address it listens on. Any
  // other Host is a DNS-rebinding page's (its own name resolved to us), and is refused.
  [[nodiscard]] bool knownHost(const std::string& host_header) const {
    const std::string host = lowercase(host_header);
    const std::string suffix = ":" + std::to_string(port);
    if (host.size() <= suffix.size() || host.compare(host.size() - suffix.size(), suffix.size(), suffix) != 0)
      return false;
    const std::string name = host.substr(0, host.size() - suffix.size());
    if (name == "127.0.0.1" || name == "localhost" || name == "[::1]" || name == lowercase(settings.host)) return true;
    // Listening on every address (--host 0.0.0.0): any address literal of this machine is
    // ours; a name is not (a rebound name is what the check is for).
    const bool wildcard = settings.host == "0.0.0.0" || settings.host == "::";
    const bool literal =
        !name.empty() && (name.front() == '[' || name.find_first_not_of("0123456789.") == std::string::npos);
    return wildcard && literal;
  }

  // Before any route: the Host must be ours; a browser's Origin, when sent, must be ours too;
  // a request that changes or computes anything must be JSON and carry the page's token (a
  // custom header no other site's page can send without a CORS preflight we never grant).
  httplib::Server::HandlerResponse screen(const httplib::Request& req, httplib::Response& res) {
    using R = httplib::Server::HandlerResponse;
    if (large_answers.exchange(false)) ::malloc_trim(0);  // the last large answer is sent by now
    if (!knownHost(req.get_header_value("Host"))) {
      reply(res, 403,
            {{"error", "unknown Host '" + req.get_header_value("Host") + "': open the address tangle serve printed"}});
      return R::Handled;
    }
    if (req.has_header("Origin")) {
      const std::string origin = lowercase(req.get_header_value("Origin"));
      if (origin.rfind("http://", 0) != 0 || !knownHost(origin.substr(7))) {
        reply(res, 403,
              {{"error",
                "requests from another site's page are refused (Origin " + req.get_header_value("Origin") + ")"}});
        return R::Handled;
      }
    }
    if (req.get_header_value("Range").find(',') != std::string::npos) {
      reply(res, 416, {{"error", "multi-range requests are not served"}});
      return R::Handled;
    }
    if (req.method == "POST") {
      const std::string type = lowercase(req.get_header_value("Content-Type"));
      if (type.rfind("application/json", 0) != 0) {
        reply(res, 415, {{"error", "POST bodies must be Content-Type: application/json"}});
        return R::Handled;
      }
      // A chunked body has no length to check against the limit before it is read: refused
      // (this runs before any body is read).
      if (req.has_header("Transfer-Encoding") && lowercase(req.get_header_value("Transfer-Encoding")) != "identity") {
        reply(res, 411, {{"error", "chunked request bodies are not accepted: send a Content-Length"}});
        return R::Handled;
      }
      if (settings.require_token && !sameSecret(req.get_header_value("X-Tangle-Token"), token)) {
        reply(res, 403, {{"error", "missing or wrong X-Tangle-Token: the page gets it from GET /api/session"}});
        return R::Handled;
      }
    } else if (req.method != "GET" && req.method != "HEAD") {
      reply(res, 405, {{"error", "method " + req.method + " is not served"}});
      return R::Handled;
    }
    return R::Unhandled;
  }

  void routes() {
    configure();
    sceneRoutes();
    roadmapRoutes();
    planRoutes();
  }

  // Limits, workers, the page's files, and the screening of every request.
  void configure() {
    http.set_payload_max_length(settings.max_body_bytes);
    http.set_read_timeout(5, 0);
    http.set_write_timeout(30, 0);
    // An idle keep-alive connection is closed soon, so that clients that keep theirs open do
    // not hold the workers.
    http.set_keep_alive_timeout(settings.keep_alive_seconds);
    http.set_keep_alive_max_count(100);
    // Enough workers that a few slow or planning clients leave room for the page's requests;
    // each connection that got a large answer gives the memory back when it ends.
    http.new_task_queue = [this] { return new TrimmingPool(settings.worker_threads, large_answers); };
    // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, which lets a second server
    // bind the same port and take half the requests (Grow on one, Save on the other).
    http.set_socket_options([this](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
      listening_socket = sock;
    });
    // Every answer forbids framing (no other site's page can overlay the viewer and steer
    // clicks into Grow or Save) and sniffing.
    http.set_default_headers({{"X-Frame-Options", "DENY"},
                              {"Content-Security-Policy", "frame-ancestors 'none'"},
                              {"X-Content-Type-Options", "nosniff"},
                              {"Referrer-Policy", "no-referrer"}});
    if (!http.set_mount_point("/", settings.web_dir.string()))
      throw std::runtime_error("cannot serve " + settings.web_dir.string());
    http.set_file_extension_and_mimetype_mapping("js",
                                                 "application/javascript; charset=utf-8");  // not compressed (kJson)
    http.set_file_extension_and_mimetype_mapping("json", kJson);
    http.set_pre_routing_handler(
        [this](const httplib::Request& req, httplib::Response& res) { return screen(req, res); });
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      const char* what = res.status == 413   ? "request body too large"
                         : res.status == 404 ? "no such path"
                                             : "bad request";
      reply(res, res.status, {{"error", what}});
    });
  }

  // What the page reads about the scene and the robot: the session token, the scene, the
  // problems, a pose's contact, the links at joint values, a plan file played back.
  void sceneRoutes() {
    // The token for this page: readable only by a page of this origin (no CORS headers are sent,
    // and the Host check keeps rebound names out).
    http.Get("/api/session", guarded([this](const httplib::Request&, httplib::Response& res) {
               res.set_header("Cache-Control", "no-store");
               reply(res, 200, {{"token", token}});
             }));
    http.Get("/api/scene",
             guarded([this](const httplib::Request&, httplib::Response& res) { reply(res, 200, scene_json); }));
    http.Get("/api/problems", guarded([this](const httplib::Request&, httplib::Response& res) {
               json out = json::array();
               for (const auto& [name, p] : ctx.problems)
                 out.push_back({{"name", name},
                                {"start", poseJson(p.start)},
                                {"goal", poseJson(p.goal)},
                                {"start_label", p.start_label},
                                {"goal_label", p.goal_label}});
               reply(res, 200, out);
             }));
    // The robot at the joint sliders' values: each shaped link's world pose.
    http.Post(
        "/api/fk", guarded([this](const httplib::Request& req, httplib::Response& res) {
          const auto body = bodyOf(req);
          const auto& vars = ctx.model->variables();
          if (!body.contains("q") || !body["q"].is_array() || body["q"].size() != vars.size())
            throw BadRequest(400, "field 'q': expected an array of " + std::to_string(vars.size()) +
                                      " joint values (the robot's variables in order)");
          Eigen::VectorXd q(static_cast<Eigen::Index>(vars.size()));
          for (std::size_t v = 0; v < vars.size(); ++v) {
            const auto& x = body["q"][v];
            if (!x.is_number() || !std::isfinite(x.get<double>()))
              throw BadRequest(400, "field 'q[" + std::to_string(v) + "]' (" + vars[v].name + "): not a finite number");
            const double value = x.get<double>();
            if (value < vars[v].lower - 1e-9 || value > vars[v].upper + 1e-9)
              throw BadRequest(422, "field 'q[" + std::to_string(v) + "]' (" + vars[v].name +
                                        "): " + std::to_string(value) + " is outside the joint's limits [" +
                                        std::to_string(vars[v].lower) + ", " + std::to_string(vars[v].upper) + "]");
            q[static_cast<Eigen::Index>(v)] = value;
          }
          // Where the plan shown placed the robot, when it moved it.
          const auto placed =
              body.contains("robot_pose") ? ctx.model->placedAt(poseField(body, "robot_pose")) : nullptr;
          robot::RobotData data;
          robot::forwardKinematics(placed ? *placed : *ctx.model, q, data);
          json links = json::object();
          for (std::size_t l = 0; l < ctx.model->links().size(); ++l)
            if (!ctx.model->links()[l].collision.empty())
              links[ctx.model->links()[l].name] = poseJson(data.link_poses[l]);
          reply(res, 200, {{"links", std::move(links)}});
        }));
    http.Post("/api/playback", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const auto body = bodyOf(req);
                plan::Plan p;
                try {
                  p = plan::planFromJson(body, "the uploaded plan");
                } catch (const std::exception& e) {
                  throw BadRequest(400, e.what());
                }
                reply(res, 200, playbackJson(p, *ctx.model));
              }));
  }

  // The roadmap and its editing: read, Grow, delete a vertex, undo, Save.
  void roadmapRoutes() {
    http.Get("/api/roadmap", guarded([this](const httplib::Request&, httplib::Response& res) {
               std::lock_guard lock(mutex);
               reply(res, 200, roadmapNow());
             }));
    http.Post("/api/check", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const auto pose = poseField(bodyOf(req), "pose");
                std::lock_guard lock(mutex);
                const auto local = frame.inverse(Eigen::Isometry) * pose;
                const std::string contact = all.inBounds(local) ? all.contactAt(local) : "the roadmap's bounds";
                reply(res, 200, {{"valid", contact.empty()}, {"contact", contact}});
              }));
    http.Post("/api/grow", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const auto body = bodyOf(req);
                const auto start = poseField(body, "start"), goal = poseField(body, "goal");
                const bool keep = optionalField(body, "keep", false);
                object_planning::GrowSettings grow;
                grow.planner_time = std::clamp(optionalField(body, "planner_time", settings.grow_planner_time), 0.01,
                                               settings.grow_planner_time);
                std::lock_guard lock(mutex);
                const auto a = frame.inverse(Eigen::Isometry) * start, b = frame.inverse(Eigen::Isometry) * goal;
                for (const auto& [name, p] : {std::pair{"start", a}, std::pair{"goal", b}})
                  if (const auto c = fixtures.inBounds(p) ? fixtures.contactAt(p) : "the roadmap's bounds"; !c.empty())
                    throw BadRequest(422, std::string("the ") + name + " pose is not free: the object touches " + c);
                auto before = snapshot();
                const auto r = object_planning::growRoadmap(ctx.roadmap, fixtures, a, b, grow, "viewer_start",
                                                            "viewer_goal", keep);
                if (r.vertices_added > 0 || r.edges_added > 0) remember(std::move(before));
                unsaved_vertices += r.vertices_added;
                reply(res, 200,
                      {{"added", r.added},
                       {"connected", r.connected},
                       {"planner_ran", r.planner_ran},
                       {"planner_solved", r.planner_solved},
                       {"vertices_added", r.vertices_added},
                       {"edges_added", r.edges_added},
                       {"time_s", r.time_s},
                       {"components", r.components},
                       {"note", r.note},
                       {"roadmap", roadmapNow()}});
              }));
    // Deletes one vertex (and its edges); the vertices after it are renumbered.
    http.Post("/api/roadmap/delete", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const auto body = bodyOf(req);
                if (!body.contains("vertex") || !body["vertex"].is_number_integer())
                  throw BadRequest(400, "field 'vertex': expected a vertex index");
                const auto v = body["vertex"].get<long long>();
                std::lock_guard lock(mutex);
                if (v < 0 || static_cast<std::size_t>(v) >= ctx.roadmap.vertices().size())
                  throw BadRequest(422, "field 'vertex': " + std::to_string(v) +
                                            " is not a vertex of the roadmap (it has " +
                                            std::to_string(ctx.roadmap.vertices().size()) + ")");
                remember(snapshot());
                const std::string label = ctx.roadmap.vertices()[static_cast<std::size_t>(v)].label;
                ctx.roadmap.removeVerticesIf([&](std::size_t i) { return i == static_cast<std::size_t>(v); });
                ++unsaved_deletions;
                reply(res, 200,
                      {{"deleted", v},
                       {"label", label},
                       {"undo", undo.size()},
                       {"components", ctx.roadmap.componentSizes()},
                       {"roadmap", roadmapNow()}});
              }));
    // Undoes the last Grow or Delete (up to kUndoDepth of them).
    http.Post("/api/roadmap/undo", guarded([this](const httplib::Request& req, httplib::Response& res) {
                bodyOf(req);
                std::lock_guard lock(mutex);
                if (undo.empty())
                  throw BadRequest(409, "nothing to undo (the roadmap is as loaded, saved or last undone)");
                ctx.roadmap = std::move(undo.back().roadmap);
                unsaved_vertices = undo.back().unsaved_vertices;
                unsaved_deletions = undo.back().unsaved_deletions;
                generation = undo.back().generation;
                undo.pop_back();
                reply(res, 200,
                      {{"undo", undo.size()}, {"components", ctx.roadmap.componentSizes()}, {"roadmap", roadmapNow()}});
              }));
    http.Post("/api/save", guarded([this](const httplib::Request& req, httplib::Response& res) {
                bodyOf(req);
                std::lock_guard lock(mutex);
                if (settings.roadmap_file.empty())
                  throw BadRequest(409, "the scene names no roadmap file: start tangle serve with --roadmap FILE");
                object_planning::saveRoadmap(ctx.roadmap, settings.roadmap_file);
                unsaved_vertices = 0;
                unsaved_deletions = 0;
                saved_generation = generation;
                reply(res, 200,
                      {{"file", settings.roadmap_file.string()},
                       {"vertices", ctx.roadmap.vertices().size()},
                       {"edges", ctx.roadmap.edges().size()},
                       {"components", ctx.roadmap.componentSizes()}});
              }));
  }

  // Planning: a plan, its progress while it runs, Cancel.
  void planRoutes() {
    http.Post("/api/plan",
              guarded([this](const httplib::Request& req, httplib::Response& res) { plan(bodyOf(req), res); }));
    // While a plan runs (the page polls this): its last progress line, how many so far, the
    // time since it began; `queued`: plans waiting behind it.
    http.Get("/api/plan/progress", guarded([this](const httplib::Request&, httplib::Response& res) {
               std::lock_guard lock(progress_mutex);
               const double elapsed =
                   progress.running
                       ? std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.started).count()
                       : 0.0;
               res.set_header("Cache-Control", "no-store");
               reply(res, 200,
                     {{"running", progress.running},
                      {"problem", progress.problem},
                      {"stage", progress.stage},
                      {"lines", progress.lines},
                      {"elapsed_s", elapsed},
                      {"queued", std::max(0L, plans.inQueue() - (progress.running ? 1 : 0))},
                      {"last_status", progress.last_status},
                      {"last_time_s", progress.last_time_s}});
             }));
    // Cancels the running plan (it answers `timeout`, "cancelled"); nothing when none runs.
    http.Post("/api/plan/cancel", guarded([this](const httplib::Request& req, httplib::Response& res) {
                bodyOf(req);
                std::lock_guard lock(progress_mutex);
                if (progress.running) cancel_plan = true;
                reply(res, 200, {{"cancelled", progress.running}});
              }));
  }

  // A plan between the page's poses: the first problem's robot and its start, but none of its
  // via poses (only those the request gives). Every pose must lie in the roadmap's bounds.
  void posesProblem(const json& body, scene::Problem& problem) {
    problem.name = "viewer";
    problem.start = poseField(body, "start");
    problem.goal = poseField(body, "goal");
    problem.start_label = "viewer_start";
    problem.goal_label = "viewer_goal";
    problem.start_frame = problem.goal_frame = "world";
    problem.via.clear();
    problem.via_labels.clear();
    problem.via_frames.clear();
    if (body.contains("via")) {
      const auto& via = body["via"];
      if (!via.is_array()) throw BadRequest(400, "field 'via': expected an array of poses");
      if (via.size() > kMaxViaPoses)
        throw BadRequest(422, "field 'via': at most " + std::to_string(kMaxViaPoses) + " poses");
      for (std::size_t i = 0; i < via.size(); ++i) {
        const std::string name = "via[" + std::to_string(i) + "]";
        try {
          problem.via.push_back(poseFromJson(via[i], name));
        } catch (const std::invalid_argument& e) {
          throw BadRequest(400, e.what());
        }
        problem.via_labels.push_back("viewer_" + name);
        problem.via_frames.push_back("world");
      }
    }
    std::lock_guard lock(mutex);
    const auto stops = problem.stops();
    for (std::size_t i = 0; i < stops.size(); ++i)
      if (!fixtures.inBounds(frame.inverse(Eigen::Isometry) * stops[i]))
        throw BadRequest(422, std::string("the ") +
                                  (i == 0                  ? std::string("start")
                                   : i + 1 == stops.size() ? std::string("goal")
                                                           : "via[" + std::to_string(i - 1) + "]") +
                                  " pose is outside the roadmap's bounds");
  }
  static constexpr std::size_t kMaxViaPoses = 16;

  void plan(const json& body, httplib::Response& res) {
    scene::Problem problem = templateProblem();
    if (body.contains("problem")) {
      const auto name = optionalField<std::string>(body, "problem", "");
      const auto it = ctx.problems.find(name);
      if (it == ctx.problems.end()) throw BadRequest(404, "no problem '" + name + "'");
      problem = it->second;
    } else {
      posesProblem(body, problem);
    }
    manipulation::ManipulationSettings ms;
    ms.seed = static_cast<std::uint32_t>(integerField(body, "seed", 1, 0, 0xffffffffLL));
    const auto strategy = manipulation::strategyFromString(optionalField<std::string>(body, "strategy", "lazy"));
    if (!strategy) throw BadRequest(400, "field 'strategy': expected lazy or paper");
    ms.search.strategy = *strategy;
    problem.time_limit = std::min(problem.time_limit, settings.plan_time_limit);
    // Plans wait for each other (OMPL's seed generator is one per process) in a bounded queue;
    // beyond it the answer is 503 at once. They never hold the roadmap's lock while planning,
    // so checks, Grow and Save from the page go on meanwhile.
    const auto ticket = plans.admit();
    if (!ticket)
      throw BadRequest(503, "the server is busy planning (one plan runs and " +
                                std::to_string(settings.max_queued_plans) + " wait): try again later");
    std::shared_ptr<const object_planning::Roadmap> roadmap;
    {
      std::lock_guard lock(mutex);
      roadmap = std::make_shared<const object_planning::Roadmap>(ctx.roadmap);
    }
    std::lock_guard planning(plan_mutex);
    if (stopping) throw BadRequest(503, "the server is shutting down");
    {
      std::lock_guard lock(progress_mutex);
      cancel_plan = stopping.load();  // stop() sets stopping before cancel_plan: a stop now still cancels
      progress.running = true;
      progress.problem = problem.name;
      progress.stage = "planning the object's path";
      progress.lines = 0;
      progress.started = std::chrono::steady_clock::now();
    }
    ms.search.cancel =
        &cancel_plan;  // Cancel, and stop() (which sets it), end a running plan instead of waiting for it
    struct Finished {  // however the plan ends (an exception too), progress says it no longer runs
      Impl& impl;
      ~Finished() {
        std::lock_guard lock(impl.progress_mutex);
        impl.progress.running = false;
      }
    } finished{*this};
    const auto r =
        manipulation::planManipulation(problem, ctx.model, ctx.grasps, roadmap, ms, [this](const std::string& line) {
          std::lock_guard lock(progress_mutex);
          progress.stage = line.substr(0, 400);
          ++progress.lines;
        });
    {
      std::lock_guard lock(progress_mutex);
      progress.last_status = manipulation::toString(r.status);
      progress.last_time_s = r.plan.stats.total_time_s;
    }
    json out = {{"status", manipulation::toString(r.status)},
                {"reason", r.reason},
                {"total_time_s", r.plan.stats.total_time_s},
                {"validation_time_s", r.plan.stats.validation_time_s},
                {"seed", ms.seed},
                {"strategy", manipulation::toString(ms.search.strategy)},
                {"explain", manipulation::explainAttempts(r.attempts)}};
    if (r.success() || r.status == manipulation::ManipulationStatus::InvalidPlan) {
      out["valid"] = r.validation.valid();
      json violations = json::array();
      for (const auto& v : r.validation.violations)
        violations.push_back({{"time", v.time}, {"kind", v.kind}, {"message", v.message}});
      out["violations"] = std::move(violations);
      out["states_checked"] = r.validation.states_checked;
      out["playback"] = playbackJson(r.plan, *ctx.model);
      out["plan"] = plan::toJson(r.plan);
    }
    reply(res, 200, out);
  }
};

ViewerServer::ViewerServer(ServerContext context, ServerSettings settings)
    : impl_(std::make_unique<Impl>(std::move(context), std::move(settings))) {}

ViewerServer::~ViewerServer() = default;

bool ViewerServer::bind(std::string& error) {
  auto& s = impl_->settings;
  if (s.port == 0) {
    impl_->port = impl_->http.bind_to_any_port(s.host);
  } else if (impl_->http.bind_to_port(s.host, s.port)) {
    impl_->port = s.port;
  }
  // httplib listens with a backlog of 5, which resets connections a page opens at once: the
  // listening socket's backlog is raised (listen() again on it only changes the backlog).
  if (impl_->port > 0 && impl_->http.is_valid() && impl_->listening_socket != INVALID_SOCKET)
    ::listen(impl_->listening_socket, SOMAXCONN);
  if (impl_->port <= 0) {
    error =
        "cannot listen on " + s.host + ":" + std::to_string(s.port) + " (in use, or not an address of this machine)";
    return false;
  }
  return true;
}

int ViewerServer::port() const { return impl_->port; }
const std::string& ViewerServer::token() const { return impl_->token; }
std::size_t ViewerServer::unsavedVertices() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->unsaved_vertices;
}
std::size_t ViewerServer::unsavedDeletions() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->unsaved_deletions;
}
bool ViewerServer::unsavedChanges() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->generation != impl_->saved_generation;
}
const std::filesystem::path& ViewerServer::roadmapFile() const { return impl_->settings.roadmap_file; }
void ViewerServer::run() { impl_->http.listen_after_bind(); }
void ViewerServer::stop() {
  impl_->stopping = true;
  impl_->cancel_plan = true;
  impl_->http.stop();
}

}  // namespace tangle::viewer
