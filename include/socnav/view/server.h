#pragma once
/// @file
/// `socnav view`: the replay viewer served over HTTP (routes in docs/view.md), and the
/// same page written as one self-contained file for chosen episodes.

#include <functional>
#include <string>
#include <vector>

#include "socnav/view/evaluated_run.h"

namespace socnav::view {

struct ServeOptions {
  /// Loopback unless the user says otherwise: the viewer has no authentication.
  std::string host = "127.0.0.1";
  /// 0 picks a free port.
  int port = 8470;
};

/// Serves `run` until `should_stop` (polled every 100 ms) says so; `on_listening` gets the
/// port once the socket is bound. Throws socnav::Error when the address cannot be bound.
void serve(const EvaluatedRun& run, const ServeOptions& options, const std::function<void(int port)>& on_listening,
           const std::function<bool()>& should_stop);

/// The viewer page with `episodes` (their ids) and every frame of theirs embedded: it opens
/// from file:// with no server and loads nothing from the network.
std::string export_page(const EvaluatedRun& run, const std::vector<std::string>& episodes);

}  // namespace socnav::view
