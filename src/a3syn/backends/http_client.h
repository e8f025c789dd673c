#pragma once
// The one HTTP client wrapper of the backends (cpp-httplib underneath): a server URL with an
// optional path prefix, time-outs, retries on connection errors, and BackendError for every
// failure with a message that says what to do.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace httplib {
class Client;
}

namespace a3syn {

struct HttpOptions {
  double timeout_s = 300;        //!< read / write time-out of one request
  double connect_timeout_s = 5;  //!< to open the connection
  int retries = 2;               //!< extra tries when the connection cannot be made
  double retry_delay_s = 1;      //!< first pause between tries, doubled each time
};

struct HttpResponse {
  int status = 0;
  std::string body;
  std::string content_type;
};

//! One part of a multipart/form-data body.
struct FormPart {
  std::string name;
  std::string content;
  std::string filename;      //!< empty for a plain field
  std::string content_type;  //!< empty for a plain field
};

//! "http(s)://host[:port][/prefix]" split for the client. InvalidInput naming `what` (the flag
//! or key the URL came from) when it is not such a URL.
struct ParsedUrl {
  std::string origin;  //!< scheme://host:port
  std::string prefix;  //!< path without a trailing '/', may be empty
};
ParsedUrl parse_url(const std::string& url, const std::string& what);

class HttpClient {
 public:
  //! `url` as parse_url; `what` names its flag for error messages.
  HttpClient(const std::string& url, const std::string& what, HttpOptions options);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  //! Sent with every request (Authorization, ...). Values never appear in error messages.
  void set_header(const std::string& name, const std::string& value);
  //! Replaced by "***" in every error message (an API key a server might echo back).
  void add_secret(const std::string& secret);

  //! path is appended to the URL's prefix; query already encoded. Throw BackendError for no
  //! answer (status 0), a time-out (status 0) or an HTTP status >= 400 (that status).
  HttpResponse get(const std::string& path);
  HttpResponse post(const std::string& path, const std::string& body,
                    const std::string& content_type);
  HttpResponse post_form(const std::string& path, const std::vector<FormPart>& parts);
  //! POST of a JSON body whose answer must be JSON (BackendError "malformed JSON" otherwise).
  nlohmann::json post_json(const std::string& path, const nlohmann::json& body);
  nlohmann::json get_json(const std::string& path);

  //! The endpoint as errors name it: origin + prefix + path.
  std::string endpoint(const std::string& path) const;
  //! Parses a response body; BackendError(endpoint(path), status, "malformed JSON ...").
  nlohmann::json parse_json(const std::string& path, const HttpResponse& response) const;

 private:
  template <typename Send>
  HttpResponse send(const std::string& path, Send&& send_once);
  std::string scrub(std::string text) const;

  std::string what_;
  ParsedUrl url_;
  HttpOptions options_;
  std::vector<std::pair<std::string, std::string>> headers_;
  std::vector<std::string> secrets_;
  std::unique_ptr<httplib::Client> client_;
};

}  // namespace a3syn
