#include "tangle/viewer/ViewerServer.h"


#include <mutex>
#include <stdexcept>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/validation/PlanValidator.h"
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

void reply(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

}  // namespace

struct ViewerServer::Impl {
  ServerContext ctx;
  ServerSettings settings;
  httplib::Server http;
  std::mutex mutex;  // the roadmap, the object spaces (scratch) and planning
  object_planning::ObjectSpace all, fixtures;
  geometry::Pose frame;
  json scene_json;
  int port = -1;

  Impl(ServerContext c, ServerSettings s)
      : ctx(std::move(c)),
        settings(std::move(s)),
        all(*ctx.scene, object_planning::Obstacles::All),
        fixtures(*ctx.scene, object_planning::Obstacles::Fixtures),
        frame(all.frame()) {
    if (ctx.problems.empty()) throw std::invalid_argument("serve: no problem to take the robot's start from");
    if (settings.web_dir.empty()) settings.web_dir = defaultWebDir();
    if (settings.roadmap_file.empty()) settings.roadmap_file = ctx.scene->roadmap_file;
    if (!std::filesystem::exists(settings.web_dir / "index.html"))
      throw std::runtime_error("the viewer is not built (no " + (settings.web_dir / "index.html").string() + "): run scripts/setup.sh");
    scene_json = sceneJson(*ctx.scene, *ctx.model, manipulation::startConfiguration(*ctx.model, ctx.problems.begin()->second));
    routes();
  }

  // Every handler: a BadRequest is its status, malformed JSON 400, anything else 500, each
  // with {"error": message}.
  template <class F>
  httplib::Server::Handler guarded(F f) {
    return [this, f](const httplib::Request& req, httplib::Response& res) {
      try {
        f(req, res);
      } catch (const BadRequest& e) {
        reply(res, e.status, {{"error", e.what()}});
      } catch (const json::exception& e) {
        reply(res, 400, {{"error", std::string("bad JSON: ") + e.what()}});
      } catch (const std::invalid_argument& e) {
        reply(res, 422, {{"error", e.what()}});
      } catch (const std::exception& e) {
        reply(res, 500, {{"error", e.what()}});
      }
    };
  }

  json roadmapNow() const { return roadmapJson(ctx.roadmap, frame); }

  void routes() {
    http.set_payload_max_length(settings.max_body_bytes);
    http.set_read_timeout(10, 0);
    http.set_write_timeout(30, 0);
    if (!http.set_mount_point("/", settings.web_dir.string())) throw std::runtime_error("cannot serve " + settings.web_dir.string());
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      const char* what = res.status == 413 ? "request body too large" : res.status == 404 ? "no such path" : "bad request";
      reply(res, res.status, {{"error", what}});
    });

    http.Get("/api/scene", guarded([this](const httplib::Request&, httplib::Response& res) { reply(res, 200, scene_json); }));
    http.Get("/api/problems", guarded([this](const httplib::Request&, httplib::Response& res) {
      json out = json::array();
      for (const auto& [name, p] : ctx.problems)
        out.push_back({{"name", name}, {"start", poseJson(p.start)}, {"goal", poseJson(p.goal)}, {"start_label", p.start_label}, {"goal_label", p.goal_label}});
      reply(res, 200, out);
    }));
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
      grow.planner_time = std::clamp(optionalField(body, "planner_time", settings.grow_planner_time), 0.01, settings.grow_planner_time);
      std::lock_guard lock(mutex);
      const auto a = frame.inverse(Eigen::Isometry) * start, b = frame.inverse(Eigen::Isometry) * goal;
      for (const auto& [name, p] : {std::pair{"start", a}, std::pair{"goal", b}})
        if (const auto c = fixtures.inBounds(p) ? fixtures.contactAt(p) : "the roadmap's bounds"; !c.empty())
          throw BadRequest(422, std::string("the ") + name + " pose is not free: the object touches " + c);
      const auto r = object_planning::growRoadmap(ctx.roadmap, fixtures, a, b, grow, "viewer_start", "viewer_goal", keep);
      reply(res, 200, {{"added", r.added}, {"connected", r.connected}, {"planner_ran", r.planner_ran}, {"planner_solved", r.planner_solved},
                       {"vertices_added", r.vertices_added}, {"edges_added", r.edges_added}, {"time_s", r.time_s}, {"components", r.components},
                       {"note", r.note}, {"roadmap", roadmapNow()}});
    }));
    http.Post("/api/save", guarded([this](const httplib::Request& req, httplib::Response& res) {
      bodyOf(req);
      std::lock_guard lock(mutex);
      if (settings.roadmap_file.empty()) throw BadRequest(409, "the scene names no roadmap file: start tangle serve with --roadmap FILE");
      object_planning::saveRoadmap(ctx.roadmap, settings.roadmap_file);
      reply(res, 200, {{"file", settings.roadmap_file.string()}, {"vertices", ctx.roadmap.vertices().size()},
                       {"edges", ctx.roadmap.edges().size()}, {"components", ctx.roadmap.componentSizes()}});
    }));
    http.Post("/api/plan", guarded([this](const httplib::Request& req, httplib::Response& res) { plan(bodyOf(req), res); }));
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

  void plan(const json& body, httplib::Response& res) {
    scene::Problem problem = ctx.problems.begin()->second;
    if (body.contains("problem")) {
      const auto name = optionalField<std::string>(body, "problem", "");
      const auto it = ctx.problems.find(name);
      if (it == ctx.problems.end()) throw BadRequest(404, "no problem '" + name + "'");
      problem = it->second;
    } else {
      problem.name = "viewer";
      problem.start = poseField(body, "start");
      problem.goal = poseField(body, "goal");
      problem.start_label = "viewer_start";
      problem.goal_label = "viewer_goal";
    }
    manipulation::ManipulationSettings ms;
    ms.seed = optionalField<std::uint32_t>(body, "seed", 1);
    const auto strategy = manipulation::strategyFromString(optionalField<std::string>(body, "strategy", "lazy"));
    if (!strategy) throw BadRequest(400, "field 'strategy': expected lazy or paper");
    ms.search.strategy = *strategy;
    problem.time_limit = std::min(problem.time_limit, settings.plan_time_limit);
    std::lock_guard lock(mutex);
    object_planning::seedOmpl(ms.seed);  // the request's seed drives OMPL too, as `tangle plan --seed`
    auto roadmap = std::make_shared<const object_planning::Roadmap>(ctx.roadmap);
    const auto r = manipulation::planManipulation(problem, ctx.model, ctx.grasps, roadmap, ms);
    json out = {{"status", manipulation::toString(r.status)}, {"reason", r.reason}, {"total_time_s", r.plan.stats.total_time_s}};
    if (r.success()) {
      const auto report = validation::validatePlan(r.plan, problem, ctx.model);
      out["valid"] = report.valid();
      json violations = json::array();
      for (const auto& v : report.violations) violations.push_back({{"time", v.time}, {"kind", v.kind}, {"message", v.message}});
      out["violations"] = std::move(violations);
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
  if (impl_->port <= 0) {
    error = "cannot listen on " + s.host + ":" + std::to_string(s.port) + " (in use, or not an address of this machine)";
    return false;
  }
  return true;
}

int ViewerServer::port() const { return impl_->port; }
void ViewerServer::run() { impl_->http.listen_after_bind(); }
void ViewerServer::stop() { impl_->http.stop(); }

}  // namespace tangle::viewer
