#pragma once
// The few exception types of a3syn (DESIGN.md section 4). Libraries throw, the CLI catches at
// the top, prints one line and maps the type to an exit code.
#include <stdexcept>
#include <string>

namespace a3syn {

//! Bad input from the user: a malformed file, an out-of-range accessor, an unknown clip name.
//! The message names the file (when there is one) and what is wrong.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A file could not be read or written (missing, permission, disk full).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A rig that loads but cannot be used (rig checks failed).
class UnusableRig : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A model server or model file failed; carries the endpoint and status.
class BackendError : public std::runtime_error {
 public:
  BackendError(const std::string& endpoint, int status, const std::string& what)
      : std::runtime_error(endpoint + " (status " + std::to_string(status) + "): " + what),
        endpoint_(endpoint),
        status_(status) {}
  const std::string& endpoint() const { return endpoint_; }
  int status() const { return status_; }

 private:
  std::string endpoint_;
  int status_;
};

//! An optimiser or numerical solver failed (NaN, divergence).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace a3syn
