// SPDX-License-Identifier: MIT
// The exceptions petmoco throws at set-up (never on a real-time path).
#pragma once

#include <stdexcept>
#include <string>

namespace petmoco {

/// Base of every petmoco exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A socket could not be opened, bound or used.
class NetworkError : public Error {
 public:
  using Error::Error;
};

/// A peer spoke something that is not the protocol.
class ProtocolError : public Error {
 public:
  using Error::Error;
};

/// A peer did not answer in time.
class TimeoutError : public Error {
 public:
  using Error::Error;
};

/// A file or a setting is invalid (the message names the file, the field and why).
class ConfigError : public Error {
 public:
  using Error::Error;
};

}  // namespace petmoco
