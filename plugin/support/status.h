// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <stdexcept>
#include <string>

#include "plugin/abi/ofx_core.h"

namespace crease::ofx {

/// A host call that failed, or a host that lacks what a node needs: the status to return from
/// the action and a message for the user. Thrown inside the plug-in, never across mainEntry.
class HostError : public std::runtime_error {
 public:
  HostError(OfxStatus status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  OfxStatus status() const { return status_; }

 private:
  OfxStatus status_;
};

/// Thrown when the host asks a render to stop (the image effect suite's abort()): the action
/// returns kOfxStatFailed without a message, the host discards the image anyway.
struct RenderAborted {};

/// Throws HostError(status) naming the call unless `status` is kOfxStatOK.
inline void check(OfxStatus status, const char* call, const std::string& what = {}) {
  if (status != kOfxStatOK)
    throw HostError(status, std::string(call) + (what.empty() ? "" : " (" + what + ")") +
                                " failed with OpenFX status " + std::to_string(status));
}

}  // namespace crease::ofx
