#include "a3syn/backends/http_client.h"

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"

namespace a3syn {

namespace {

void set_timeout(double seconds, const std::function<void(time_t, time_t)>& set) {
  const double s = std::max(seconds, 0.001);
  const auto whole = static_cast<time_t>(std::floor(s));
  set(whole, static_cast<time_t>(std::lround((s - static_cast<double>(whole)) * 1e6)));
}

std::string seconds_text(double s) { return format("%g s", s); }

std::string excerpt(const std::string& body) {
  std::string e = body.substr(0, 300);
  for (char& c : e)
    if (c == '\n' || c == '\r') c = ' ';
  return body.size() > 300 ? e + "..." : e;
}

std::string status_advice(int status) {
  if (status == 401 || status == 403)
    return "the server refused the request as unauthorised; check the API key";
  if (status == 404) return "not found; is this URL the right kind of server for this backend?";
  if (status == 413) return "the request is too large for the server";
  if (status >= 500) return "the server failed; its log says why";
  return "the server rejected the request";
}

}  // namespace

ParsedUrl parse_url(const std::string& url, const std::string& what) {
  static const std::regex re(
      R"(^(https?)://([^/:?#\s]+|\[[0-9a-fA-F:.]+\])(:([0-9]{1,5}))?(/[^?#\s]*)?$)");
  std::smatch m;
  if (!std::regex_match(url, m, re))
    throw InvalidInput(what + ": '" + url +
                       "' is not an http:// or https:// URL (http://host:port)");
  ParsedUrl p;
  const std::string scheme = m[1];
  const std::string port = m[4].matched ? std::string(m[4]) : (scheme == "https" ? "443" : "80");
  if (std::stoi(port) < 1 || std::stoi(port) > 65535)
    throw InvalidInput(what + ": '" + url + "': port out of range");
  p.origin = scheme + "://" + std::string(m[2]) + ":" + port;
  p.prefix = m[5].matched ? std::string(m[5]) : "";
  while (!p.prefix.empty() && p.prefix.back() == '/') p.prefix.pop_back();
  return p;
}

HttpClient::HttpClient(const std::string& url, const std::string& what, HttpOptions options)
    : what_(what), url_(parse_url(url, what)), options_(options) {
  client_ = std::make_unique<httplib::Client>(url_.origin);
  if (!client_->is_valid()) throw InvalidInput(what + ": '" + url + "' cannot be used as a URL");
  set_timeout(options_.connect_timeout_s,
              [this](time_t s, time_t us) { client_->set_connection_timeout(s, us); });
  set_timeout(options_.timeout_s,
              [this](time_t s, time_t us) { client_->set_read_timeout(s, us); });
  set_timeout(options_.timeout_s,
              [this](time_t s, time_t us) { client_->set_write_timeout(s, us); });
}

HttpClient::~HttpClient() = default;

void HttpClient::set_header(const std::string& name, const std::string& value) {
  headers_.emplace_back(name, value);
}

void HttpClient::add_secret(const std::string& secret) {
  if (!secret.empty()) secrets_.push_back(secret);
}

std::string HttpClient::scrub(std::string text) const {
  for (const std::string& s : secrets_)
    for (std::size_t at = text.find(s); at != std::string::npos; at = text.find(s, at))
      text.replace(at, s.size(), "***");
  return text;
}

std::string HttpClient::endpoint(const std::string& path) const {
  return url_.origin + url_.prefix + path;
}

template <typename Send>
HttpResponse HttpClient::send(const std::string& path, Send&& send_once) {
  httplib::Headers headers(headers_.begin(), headers_.end());
  const std::string full = url_.prefix + path;
  double delay = options_.retry_delay_s;
  for (int attempt = 0;; ++attempt) {
    const httplib::Result r = send_once(full, headers);
    if (r) {
      HttpResponse response{r->status, r->body, r->get_header_value("Content-Type")};
      if (response.status >= 400)
        throw BackendError(
            endpoint(path), response.status,
            scrub("HTTP " + std::to_string(response.status) + ": " +
                  status_advice(response.status) + " (answer: " + excerpt(response.body) + ")"));
      return response;
    }
    const httplib::Error e = r.error();
    const bool no_connection =
        e == httplib::Error::Connection || e == httplib::Error::ConnectionTimeout;
    if (no_connection && attempt < options_.retries) {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      delay *= 2;
      continue;
    }
    std::string what;
    if (no_connection)
      what = std::string("cannot connect (") +
             (e == httplib::Error::Connection ? "connection refused or host unreachable"
                                              : "connect time-out") +
             ", after " + std::to_string(attempt + 1) + (attempt ? " attempts" : " attempt") +
             "); is the server running there? Check " + what_;
    else if (e == httplib::Error::Read)
      what = "no answer within " + seconds_text(options_.timeout_s) +
             " (time-out, or the server closed the connection); raise --backend-timeout or "
             "check the server";
    else if (e == httplib::Error::Write)
      what = "could not send the request within " + seconds_text(options_.timeout_s) +
             "; check the server";
    else if (e == httplib::Error::SSLConnection || e == httplib::Error::SSLServerVerification ||
             e == httplib::Error::SSLLoadingCerts)
      what = "TLS failure (" + httplib::to_string(e) + "); check the https URL in " + what_;
    else
      what = "request failed (" + httplib::to_string(e) + ")";
    throw BackendError(endpoint(path), 0, scrub(what));
  }
}

HttpResponse HttpClient::get(const std::string& path) {
  return send(
      path, [this](const std::string& p, const httplib::Headers& h) { return client_->Get(p, h); });
}

HttpResponse HttpClient::post(const std::string& path, const std::string& body,
                              const std::string& content_type) {
  return send(path, [&](const std::string& p, const httplib::Headers& h) {
    return client_->Post(p, h, body, content_type);
  });
}

HttpResponse HttpClient::post_form(const std::string& path, const std::vector<FormPart>& parts) {
  httplib::MultipartFormDataItems items;
  for (const FormPart& part : parts)
    items.push_back({part.name, part.content, part.filename, part.content_type});
  return send(path, [&](const std::string& p, const httplib::Headers& h) {
    return client_->Post(p, h, items);
  });
}

nlohmann::json HttpClient::parse_json(const std::string& path, const HttpResponse& response) const {
  try {
    return nlohmann::json::parse(response.body);
  } catch (const nlohmann::json::parse_error& e) {
    throw BackendError(endpoint(path), response.status,
                       scrub("malformed JSON in the answer (" + std::string(e.what()) +
                             "; answer: " + excerpt(response.body) +
                             "); is this URL the right kind of server for this backend?"));
  }
}

nlohmann::json HttpClient::post_json(const std::string& path, const nlohmann::json& body) {
  // Replace rather than throw on invalid UTF-8 in a prompt.
  const std::string text = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return parse_json(path, post(path, text, "application/json"));
}

nlohmann::json HttpClient::get_json(const std::string& path) { return parse_json(path, get(path)); }

}  // namespace a3syn
