// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "plugin/node.h"

namespace crease::ofx {

// One definition per node, each in its own file (plugin/*_node.cpp).
extern const NodeDefinition kNormalDifferenceNode;
extern const NodeDefinition kApplyDetailNode;
extern const NodeDefinition kShapeFromShadingNode;
extern const NodeDefinition kPhotometricStereoNode;
extern const NodeDefinition kDetailBlendNode;
extern const NodeDefinition kRelightNode;

}  // namespace crease::ofx
