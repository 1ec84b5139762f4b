// http_api.h — the console's HTTP server: the JSON API, the live events and the page.
//
// Routes (docs/console.md has every key and curl examples):
//   GET  /api/machines                 [{"id","name","uri","state","variable","job",...}]
//   GET  /api/jobs                     [{"id","name","machine","state","layers","layers_built","eta_s",...}]
//   GET  /api/jobs/{id}                the same object plus "plan" and "events"
//   POST /api/jobs                     multipart: file, machine, [tol, method, min_layer,
//                                      max_layer, build_dir] -> {"id"}; 400 with the reader's line
//   POST /api/jobs/{id}/start|pause|resume|cancel|dequeue   -> the job; 409 on a wrong state
//   POST /api/jobs/{id}/move?to=N      place N (0: first) in its machine's queue
//   GET  /api/jobs/{id}/layers/{k}.svg planned layer k; /api/jobs/{id}/charts/{error|thickness}.svg
//   GET  /api/jobs/{id}/report.json    the job, its plan, events and layer table
//   GET  /api/events                   Server-Sent Events: one JSON object per change
//   GET  /, /console.js, /console.css  the page (web_assets.h)
// Errors are {"error": one line} with the status. The operator named in the history is
// the X-Operator header (or form field / query "who"), "operator" when absent.
// Access: with a token (token_file), every request must carry it — header
// "Authorization: Bearer TOKEN", or "?token=TOKEN" (the page's EventSource cannot set
// headers) — else 401. Uploads over max_upload_bytes: 413.
// serve() blocks until stop() (from any thread, or a signal handler's thread).
#pragma once

#include <memory>
#include <string>

#include "console/console_service.h"

namespace httplib {
class Server;
}

namespace cloudrp::console {

class HttpApi {
 public:
  // token: "" for none (loopback only; the caller enforces that rule).
  HttpApi(ConsoleService& service, std::string token);
  ~HttpApi();

  // Binds host:port (0: an ephemeral port). Returns the port bound; throws
  // std::runtime_error naming the address when it cannot bind.
  int bind(const std::string& host, int port);
  void serve();   // blocks
  void stop();

 private:
  void routes();
  ConsoleService& service_;
  std::string token_;
  std::unique_ptr<httplib::Server> server_;
};

}  // namespace cloudrp::console
