// SPDX-License-Identifier: Apache-2.0
#pragma once

// OpenColorIO's types, seen only by io/: what convert_colour() applies and colour_program()
// describes come from the one function below, so the two cannot disagree.

#include <OpenColorIO/OpenColorIO.h>

#include "io/colour.h"

namespace crease {

struct ColourConfig::Impl {
  OCIO_NAMESPACE::ConstConfigRcPtr config;
};

/// The processor `options` asks for, or null for a copy (a data space at either end, or the same
/// space twice). Throws BadInput naming the spaces and view for a transform the config cannot
/// build.
OCIO_NAMESPACE::ConstProcessorRcPtr colour_processor(const ColourConfig& config,
                                                     const ColourTransformOptions& options);

/// Throws BadInput for an OCIO error while building or taking apart the transform `options` asks
/// for: the spaces, the view and OCIO's message.
[[noreturn]] void throw_colour_transform_error(const ColourTransformOptions& options,
                                               const OCIO_NAMESPACE::Exception& e);

}  // namespace crease
