#include "socnav/view/server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <nlohmann/json.hpp>
#include <thread>

#include "assets.h"
#include "gate.h"

namespace socnav::view {

namespace {

/// A request the server cannot answer as asked (a missing or malformed parameter).
class BadRequest : public Error {
 public:
  using Error::Error;
};

std::string parameter(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) throw BadRequest(std::string("missing parameter '") + name + "'");
  return req.get_param_value(name);
}

int step_parameter(const httplib::Request& req) {
  const std::string text = parameter(req, "step");
  // nine digits hold every step a trajectory file can have, and no int overflows
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) {
    throw BadRequest("step '" + text.substr(0, 40) + "' is not a whole number of at most 9 digits");
  }
  return std::stoi(text);
}

FrameKind kind_parameter(const httplib::Request& req) {
  const std::string kind = parameter(req, "kind");
  if (kind == "depth") return FrameKind::Depth;
  if (kind == "rgb") return FrameKind::Rgb;
  throw BadRequest("kind '" + kind.substr(0, 40) + "' is neither depth nor rgb");
}

/// Every failure becomes a status and one line of text: the client's mistakes 4xx, a
/// broken file in the run 500, never a dropped connection.
void answer_failure(const httplib::Request&, httplib::Response& res, std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const BadRequest& e) {
    res.status = 400;
    res.set_content(std::string(e.what()) + "\n", "text/plain");
  } catch (const NotFound& e) {
    res.status = 404;
    res.set_content(std::string(e.what()) + "\n", "text/plain");
  } catch (const std::exception& e) {
    res.status = 500;
    res.set_content(std::string(e.what()) + "\n", "text/plain");
  } catch (...) {
    res.status = 500;
    res.set_content("internal error\n", "text/plain");
  }
}

void add_routes(httplib::Server& server, const EvaluatedRun& run) {
  const auto asset = [&server](const char* path, std::string_view body, const char* type) {
    server.Get(path, [body, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(body.data(), body.size(), type);
    });
  };
  asset("/", assets::index_html, "text/html; charset=utf-8");
  asset("/viewer.js", assets::viewer_js, "text/javascript; charset=utf-8");
  asset("/viewer.css", assets::viewer_css, "text/css; charset=utf-8");
  server.Get("/api/episodes", [&run](const httplib::Request&, httplib::Response& res) {
    res.set_content(run.episodes_json(), "application/json");
  });
  server.Get("/api/episode", [&run](const httplib::Request& req, httplib::Response& res) {
    res.set_content(run.episode_json(parameter(req, "id")), "application/json");
  });
  server.Get("/api/frame", [&run](const httplib::Request& req, httplib::Response& res) {
    const FrameKind kind = kind_parameter(req);
    res.set_content(run.frame(parameter(req, "id"), step_parameter(req), kind), "application/octet-stream");
    res.set_header("X-Width", std::to_string(run.width_px()));
    res.set_header("X-Height", std::to_string(run.height_px()));
  });
  // a Range header of many ranges would have the whole body copied once per range into a
  // multipart answer (2,600 ranges of /api/episodes: 355 MB); one range is all a viewer asks
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.ranges.size() <= 1) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 416;
    res.set_content("one byte range at most, got " + std::to_string(req.ranges.size()) + "\n", "text/plain");
    // httplib would cut this answer into the ranges too; the request is its own, not const
    const_cast<httplib::Request&>(req).ranges.clear();
    return httplib::Server::HandlerResponse::Handled;
  });
  server.set_exception_handler(answer_failure);
  // routes that do not exist, and what httplib refuses itself (a URI over 8 kB: 414)
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        res.set_content(res.status == 404 ? "no such page: " + req.path.substr(0, 200) + "\n"
                                          : "request refused (HTTP " + std::to_string(res.status) + ")\n",
                        "text/plain");
        return httplib::Server::HandlerResponse::Handled;
      }));
}

/// cpp-httplib's routing and answers, fed by the gate (gate.h) instead of its own accept loop.
class GatedServer : public httplib::Server {
 public:
  void answer(httplib::Stream& stream) {
    bool closed = false;
    process_request(stream, true, closed, {});
  }
};

}  // namespace

void serve(const EvaluatedRun& run, const ServeOptions& options, const std::function<void(int port)>& on_listening,
           const std::function<bool()>& should_stop) {
  GatedServer server;
  add_routes(server, run);
  server.set_payload_max_length(64 * 1024);
  const detail::Listener listener(options.host, options.port);
  on_listening(listener.port());
  detail::run_gate(listener, [&](httplib::Stream& stream) { server.answer(stream); }, should_stop);
}

}  // namespace socnav::view
