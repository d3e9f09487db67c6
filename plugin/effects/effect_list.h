// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "plugin/support/effect_definition.h"

namespace crease::ofx {

// One definition per node, each in its own file (plugin/effects/*_effect.cpp).
extern const EffectDefinition kNormalDifferenceDefinition;
extern const EffectDefinition kApplyDetailDefinition;
extern const EffectDefinition kShapeFromShadingDefinition;
extern const EffectDefinition kPhotometricStereoDefinition;
extern const EffectDefinition kDetailBlendDefinition;
extern const EffectDefinition kRelightDefinition;

}  // namespace crease::ofx
