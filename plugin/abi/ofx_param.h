// SPDX-License-Identifier: Apache-2.0
#pragma once

// The project's own declarations of the OpenFX parameter API (ofxParam.h in the specification).
// Value arguments of the variadic members travel by type: Integer, Boolean and Choice as int
// (int* to the getters, never bool*), Double as double, String as char* owned by the host; a
// multi-dimensional parameter passes one argument per dimension.

#include "plugin/abi/ofx_core.h"
#include "plugin/abi/ofx_image_effect.h"

namespace crease::ofx {

struct OfxParamStruct;
using OfxParamHandle = OfxParamStruct*;

extern "C" {

/// "OfxParameterSuite" version 1.
struct OfxParameterSuiteV1 {
  OfxStatus (*paramDefine)(OfxParamSetHandle paramSet, const char* paramType, const char* name,
                           OfxPropertySetHandle* propertySet);
  OfxStatus (*paramGetHandle)(OfxParamSetHandle paramSet, const char* name, OfxParamHandle* param,
                              OfxPropertySetHandle* propertySet);
  OfxStatus (*paramSetGetPropertySet)(OfxParamSetHandle paramSet, OfxPropertySetHandle* propHandle);
  OfxStatus (*paramGetPropertySet)(OfxParamHandle param, OfxPropertySetHandle* propHandle);
  OfxStatus (*paramGetValue)(OfxParamHandle paramHandle, ...);
  OfxStatus (*paramGetValueAtTime)(OfxParamHandle paramHandle, OfxTime time, ...);
  OfxStatus (*paramGetDerivative)(OfxParamHandle paramHandle, OfxTime time, ...);
  OfxStatus (*paramGetIntegral)(OfxParamHandle paramHandle, OfxTime time1, OfxTime time2, ...);
  OfxStatus (*paramSetValue)(OfxParamHandle paramHandle, ...);
  OfxStatus (*paramSetValueAtTime)(OfxParamHandle paramHandle, OfxTime time, ...);
  OfxStatus (*paramGetNumKeys)(OfxParamHandle paramHandle, unsigned int* numberOfKeys);
  OfxStatus (*paramGetKeyTime)(OfxParamHandle paramHandle, unsigned int nthKey, OfxTime* time);
  OfxStatus (*paramGetKeyIndex)(OfxParamHandle paramHandle, OfxTime time, int direction,
                                int* index);
  OfxStatus (*paramDeleteKey)(OfxParamHandle paramHandle, OfxTime time);
  OfxStatus (*paramDeleteAllKeys)(OfxParamHandle paramHandle);
  OfxStatus (*paramCopy)(OfxParamHandle paramTo, OfxParamHandle paramFrom, OfxTime dstOffset,
                         const OfxRangeD* frameRange);
  OfxStatus (*paramEditBegin)(OfxParamSetHandle paramSet, const char* name);
  OfxStatus (*paramEditEnd)(OfxParamSetHandle paramSet);
};

}  // extern "C"

static_assert(sizeof(OfxParameterSuiteV1) == 18 * sizeof(void*));

inline constexpr const char* kOfxParameterSuite = "OfxParameterSuite";

// Parameter types.
inline constexpr const char* kOfxParamTypeInteger = "OfxParamTypeInteger";
inline constexpr const char* kOfxParamTypeDouble = "OfxParamTypeDouble";
inline constexpr const char* kOfxParamTypeBoolean = "OfxParamTypeBoolean";
inline constexpr const char* kOfxParamTypeChoice = "OfxParamTypeChoice";
inline constexpr const char* kOfxParamTypeRGB = "OfxParamTypeRGB";
inline constexpr const char* kOfxParamTypeDouble2D = "OfxParamTypeDouble2D";
inline constexpr const char* kOfxParamTypeDouble3D = "OfxParamTypeDouble3D";
inline constexpr const char* kOfxParamTypeString = "OfxParamTypeString";
inline constexpr const char* kOfxParamTypeGroup = "OfxParamTypeGroup";
inline constexpr const char* kOfxParamTypePage = "OfxParamTypePage";

// Parameter properties.
inline constexpr const char* kOfxParamPropType = "OfxParamPropType";
inline constexpr const char* kOfxParamPropDefault = "OfxParamPropDefault";
inline constexpr const char* kOfxParamPropMin = "OfxParamPropMin";
inline constexpr const char* kOfxParamPropMax = "OfxParamPropMax";
inline constexpr const char* kOfxParamPropDisplayMin = "OfxParamPropDisplayMin";
inline constexpr const char* kOfxParamPropDisplayMax = "OfxParamPropDisplayMax";
inline constexpr const char* kOfxParamPropHint = "OfxParamPropHint";
inline constexpr const char* kOfxParamPropScriptName = "OfxParamPropScriptName";
inline constexpr const char* kOfxParamPropAnimates = "OfxParamPropAnimates";
inline constexpr const char* kOfxParamPropParent = "OfxParamPropParent";
inline constexpr const char* kOfxParamPropPageChild = "OfxParamPropPageChild";
inline constexpr const char* kOfxParamPropChoiceOption = "OfxParamPropChoiceOption";
inline constexpr const char* kOfxParamPropDimensionLabel = "OfxParamPropDimensionLabel";
inline constexpr const char* kOfxParamPropDoubleType = "OfxParamPropDoubleType";
inline constexpr const char* kOfxParamPropDefaultCoordinateSystem =
    "OfxParamPropDefaultCoordinateSystem";
inline constexpr const char* kOfxParamPropStringMode = "OfxParamPropStringMode";
inline constexpr const char* kOfxParamPropStringFilePathExists = "OfxParamPropStringFilePathExists";

// Values of the properties above.
inline constexpr const char* kOfxParamDoubleTypePlain = "OfxParamDoubleTypePlain";
inline constexpr const char* kOfxParamDoubleTypeAngle = "OfxParamDoubleTypeAngle";
inline constexpr const char* kOfxParamDoubleTypeXY = "OfxParamDoubleTypeXY";
inline constexpr const char* kOfxParamDoubleTypeXYAbsolute = "OfxParamDoubleTypeXYAbsolute";
inline constexpr const char* kOfxParamCoordinatesCanonical = "OfxParamCoordinatesCanonical";
inline constexpr const char* kOfxParamStringIsSingleLine = "OfxParamStringIsSingleLine";
inline constexpr const char* kOfxParamStringIsFilePath = "OfxParamStringIsFilePath";

}  // namespace crease::ofx
