#include "console/http_api.h"

#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <map>

#include "console/web_assets.h"

namespace cloudrp::console {
namespace {

void send_json(httplib::Response& res, const nlohmann::json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, {{"error", message}}, status);
}

std::int64_t id_of(const httplib::Request& req) { return std::stoll(req.matches[1].str()); }

// Printable ASCII, at most 64 characters: a name for the history, never a path.
std::string clean_name(const std::string& s) {
  std::string out;
  for (const char c : s)
    if (c >= 0x20 && c < 0x7f && out.size() < 64) out += c;
  return out;
}

std::string who_of(const httplib::Request& req) {
  std::string who = req.get_header_value("X-Operator");
  if (who.empty() && req.has_param("who")) who = req.get_param_value("who");
  if (who.empty() && req.has_file("who")) who = req.get_file_value("who").content;
  who = clean_name(who);
  return who.empty() ? "operator" : who;
}

// Runs a handler, turning ApiError and any other exception into its JSON answer.
template <class F>
httplib::Server::Handler guarded(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) {
    try {
      f(req, res);
    } catch (const ApiError& e) {
      send_error(res, e.status(), e.what());
    } catch (const std::exception& e) {
      send_error(res, 500, e.what());
    }
  };
}

// Compared in time independent of where the strings first differ (no timing oracle for
// the token's prefix); only the length shows.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

bool token_ok(const httplib::Request& req, const std::string& token) {
  const std::string auth = req.get_header_value("Authorization");
  if (same_secret(auth, "Bearer " + token)) return true;
  return req.has_param("token") && same_secret(req.get_param_value("token"), token);
}

}  // namespace

HttpApi::HttpApi(ConsoleService& service, std::string token)
    : service_(service), token_(std::move(token)), server_(std::make_unique<httplib::Server>()) {
  // The live event streams each hold a thread for as long as a page is open.
  server_->new_task_queue = [] { return new httplib::ThreadPool(24); };
  server_->set_payload_max_length(service_.options().max_upload_bytes + (1u << 20));
  server_->set_read_timeout(30, 0);
  server_->set_write_timeout(30, 0);
  routes();
}

HttpApi::~HttpApi() = default;

int HttpApi::bind(const std::string& host, int port) {
  const bool ok = port == 0 ? (port = server_->bind_to_any_port(host)) > 0 : server_->bind_to_port(host, port);
  if (!ok) throw std::runtime_error(fmt::format("cannot listen on {}:{} (in use, or not an address of this host)", host, port));
  return port;
}

void HttpApi::serve() { server_->listen_after_bind(); }

void HttpApi::stop() { server_->stop(); }

void HttpApi::routes() {
  httplib::Server& s = *server_;
  ConsoleService& svc = service_;

  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (token_.empty() || token_ok(req, token_)) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("WWW-Authenticate", "Bearer");
    send_error(res, 401, "this console needs its token: Authorization: Bearer TOKEN (the --token-file's)");
    return httplib::Server::HandlerResponse::Handled;
  });
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      send_error(res, 413, "the upload is larger than this console takes (--max-upload-mb)");
    else if (res.status == 404)
      send_error(res, 404, "no such resource");
    else
      send_error(res, res.status, fmt::format("HTTP {}", res.status));
  });

  s.Get("/api/machines", guarded([&svc](const auto&, auto& res) { send_json(res, svc.machines_json()); }));
  s.Get("/api/jobs", guarded([&svc](const auto&, auto& res) { send_json(res, svc.jobs_json()); }));
  s.Get(R"(/api/jobs/(\d+))", guarded([&svc](const auto& req, auto& res) { send_json(res, svc.job_json(id_of(req))); }));
  s.Get(R"(/api/jobs/(\d+)/report\.json)",
        guarded([&svc](const auto& req, auto& res) { send_json(res, svc.report_json(id_of(req))); }));
  s.Get(R"(/api/jobs/(\d+)/layers/(\d+)\.svg)", guarded([&svc](const auto& req, auto& res) {
          res.set_content(svc.layer_svg(id_of(req), std::stoull(req.matches[2].str())), "image/svg+xml");
        }));
  s.Get(R"(/api/jobs/(\d+)/charts/(error|thickness)\.svg)", guarded([&svc](const auto& req, auto& res) {
          res.set_content(svc.chart_svg(id_of(req), req.matches[2].str()), "image/svg+xml");
        }));

  s.Post("/api/jobs", guarded([&svc](const httplib::Request& req, httplib::Response& res) {
           if (!req.is_multipart_form_data() || !req.has_file("file"))
             throw ApiError(400, "POST /api/jobs takes multipart/form-data with a 'file' and a 'machine'");
           std::map<std::string, std::string> fields;
           for (const auto& [k, v] : req.files)
             if (k != "file") fields[k] = v.content;
           const auto file = req.get_file_value("file");
           const std::string name = clean_name(file.filename.empty() ? "upload" : file.filename);
           const auto id = svc.create_job(name, file.content, fields.count("machine") ? fields["machine"] : "",
                                          fields, who_of(req));
           send_json(res, {{"id", id}}, 201);
         }));
  s.Post(R"(/api/jobs/(\d+)/(start|pause|resume|cancel|dequeue))",
         guarded([&svc](const auto& req, auto& res) {
           send_json(res, svc.command(id_of(req), *parse_command(req.matches[2].str()), who_of(req)));
         }));
  s.Post(R"(/api/jobs/(\d+)/move)", guarded([&svc](const auto& req, auto& res) {
           if (!req.has_param("to")) throw ApiError(400, "move: ?to=N, the place in the queue (0: first)");
           send_json(res, svc.move(id_of(req), std::stoull(req.get_param_value("to")), who_of(req)));
         }));

  s.Get("/api/events", [&svc](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t after = svc.hub().last();
    if (req.has_header("Last-Event-ID")) after = std::stoull(req.get_header_value("Last-Event-ID"));
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider("text/event-stream", [&svc, after](std::size_t, httplib::DataSink& sink) mutable {
      const EventHub::Batch b = svc.hub().wait_after(after, std::chrono::seconds(10));
      if (b.closed) {
        sink.done();
        return false;
      }
      std::string out;
      if (b.gap) out += "event: gap\ndata: {}\n\n";
      for (const auto& [n, text] : b.events) {
        out += fmt::format("id: {}\ndata: {}\n\n", n, text);
        after = n;
      }
      if (out.empty()) out = ": keep-alive\n\n";
      return sink.write(out.data(), out.size());
    });
  });

  s.Get(R"(/(|index\.html|console\.js|console\.css))", [](const httplib::Request& req, httplib::Response& res) {
    const auto a = web_asset(req.path);
    if (!a) {
      send_error(res, 404, "no such page");
      return;
    }
    res.set_content(std::string(a->bytes), a->content_type);
  });
}

}  // namespace cloudrp::console
