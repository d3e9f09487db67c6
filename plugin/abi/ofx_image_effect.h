// SPDX-License-Identifier: Apache-2.0
#pragma once

// The project's own declarations of the OpenFX image-effect API (ofxImageEffect.h in the
// specification): the suite, its actions and the properties of effects, clips and images.

#include "plugin/abi/ofx_core.h"

namespace crease::ofx {

struct OfxImageEffectStruct;
using OfxImageEffectHandle = OfxImageEffectStruct*;
struct OfxImageClipStruct;
using OfxImageClipHandle = OfxImageClipStruct*;
struct OfxImageMemoryStruct;
using OfxImageMemoryHandle = OfxImageMemoryStruct*;
struct OfxParamSetStruct;
using OfxParamSetHandle = OfxParamSetStruct*;

extern "C" {

/// "OfxImageEffectSuite" version 1.
struct OfxImageEffectSuiteV1 {
  OfxStatus (*getPropertySet)(OfxImageEffectHandle imageEffect, OfxPropertySetHandle* propHandle);
  OfxStatus (*getParamSet)(OfxImageEffectHandle imageEffect, OfxParamSetHandle* paramSet);
  OfxStatus (*clipDefine)(OfxImageEffectHandle imageEffect, const char* name,
                          OfxPropertySetHandle* propertySet);
  OfxStatus (*clipGetHandle)(OfxImageEffectHandle imageEffect, const char* name,
                             OfxImageClipHandle* clip, OfxPropertySetHandle* propertySet);
  OfxStatus (*clipGetPropertySet)(OfxImageClipHandle clip, OfxPropertySetHandle* propHandle);
  OfxStatus (*clipGetImage)(OfxImageClipHandle clip, OfxTime time, const OfxRectD* region,
                            OfxPropertySetHandle* imageHandle);
  OfxStatus (*clipReleaseImage)(OfxPropertySetHandle imageHandle);
  OfxStatus (*clipGetRegionOfDefinition)(OfxImageClipHandle clip, OfxTime time, OfxRectD* bounds);
  int (*abort)(OfxImageEffectHandle imageEffect);
  OfxStatus (*imageMemoryAlloc)(OfxImageEffectHandle instanceHandle, std::size_t nBytes,
                                OfxImageMemoryHandle* memoryHandle);
  OfxStatus (*imageMemoryFree)(OfxImageMemoryHandle memoryHandle);
  OfxStatus (*imageMemoryLock)(OfxImageMemoryHandle memoryHandle, void** returnedPtr);
  OfxStatus (*imageMemoryUnlock)(OfxImageMemoryHandle memoryHandle);
};

}  // extern "C"

static_assert(sizeof(OfxImageEffectSuiteV1) == 13 * sizeof(void*));

inline constexpr const char* kOfxImageEffectPluginApi = "OfxImageEffectPluginAPI";
inline constexpr int kOfxImageEffectPluginApiVersion = 1;
inline constexpr const char* kOfxImageEffectSuite = "OfxImageEffectSuite";

// Actions.
inline constexpr const char* kOfxImageEffectActionDescribeInContext =
    "OfxImageEffectActionDescribeInContext";
inline constexpr const char* kOfxImageEffectActionGetRegionOfDefinition =
    "OfxImageEffectActionGetRegionOfDefinition";
inline constexpr const char* kOfxImageEffectActionGetRegionsOfInterest =
    "OfxImageEffectActionGetRegionsOfInterest";
inline constexpr const char* kOfxImageEffectActionGetClipPreferences =
    "OfxImageEffectActionGetClipPreferences";
inline constexpr const char* kOfxImageEffectActionIsIdentity = "OfxImageEffectActionIsIdentity";
inline constexpr const char* kOfxImageEffectActionRender = "OfxImageEffectActionRender";
inline constexpr const char* kOfxImageEffectActionBeginSequenceRender =
    "OfxImageEffectActionBeginSequenceRender";
inline constexpr const char* kOfxImageEffectActionEndSequenceRender =
    "OfxImageEffectActionEndSequenceRender";

// Property-set types.
inline constexpr const char* kOfxTypeImageEffectHost = "OfxTypeImageEffectHost";
inline constexpr const char* kOfxTypeImageEffect = "OfxTypeImageEffect";
inline constexpr const char* kOfxTypeImageEffectInstance = "OfxTypeImageEffectInstance";
inline constexpr const char* kOfxTypeClip = "OfxTypeClip";
inline constexpr const char* kOfxTypeImage = "OfxTypeImage";

// Contexts and standard clip names.
inline constexpr const char* kOfxImageEffectContextFilter = "OfxImageEffectContextFilter";
inline constexpr const char* kOfxImageEffectContextGeneral = "OfxImageEffectContextGeneral";
inline constexpr const char* kOfxImageEffectContextGenerator = "OfxImageEffectContextGenerator";
inline constexpr const char* kOfxImageEffectOutputClipName = "Output";
inline constexpr const char* kOfxImageEffectSimpleSourceClipName = "Source";

// Pixel depths and components.
inline constexpr const char* kOfxBitDepthNone = "OfxBitDepthNone";
inline constexpr const char* kOfxBitDepthByte = "OfxBitDepthByte";
inline constexpr const char* kOfxBitDepthShort = "OfxBitDepthShort";
inline constexpr const char* kOfxBitDepthHalf = "OfxBitDepthHalf";
inline constexpr const char* kOfxBitDepthFloat = "OfxBitDepthFloat";
inline constexpr const char* kOfxImageComponentNone = "OfxImageComponentNone";
inline constexpr const char* kOfxImageComponentRGBA = "OfxImageComponentRGBA";
inline constexpr const char* kOfxImageComponentRGB = "OfxImageComponentRGB";
inline constexpr const char* kOfxImageComponentAlpha = "OfxImageComponentAlpha";

// Premultiplication states (values that do not follow the macro-name rule).
inline constexpr const char* kOfxImageOpaque = "OfxImageOpaque";
inline constexpr const char* kOfxImagePreMultiplied = "OfxImageAlphaPremultiplied";
inline constexpr const char* kOfxImageUnPreMultiplied = "OfxImageAlphaUnPremultiplied";

// Fields.
inline constexpr const char* kOfxImageFieldNone = "OfxFieldNone";

// Render thread safety.
inline constexpr const char* kOfxImageEffectPluginRenderThreadSafety =
    "OfxImageEffectPluginRenderThreadSafety";
inline constexpr const char* kOfxImageEffectRenderUnsafe = "OfxImageEffectRenderUnsafe";
inline constexpr const char* kOfxImageEffectRenderInstanceSafe = "OfxImageEffectRenderInstanceSafe";
inline constexpr const char* kOfxImageEffectRenderFullySafe = "OfxImageEffectRenderFullySafe";

// Effect descriptor and instance properties.
inline constexpr const char* kOfxImageEffectPluginPropGrouping = "OfxImageEffectPluginPropGrouping";
inline constexpr const char* kOfxImageEffectPropSupportedContexts =
    "OfxImageEffectPropSupportedContexts";
inline constexpr const char* kOfxImageEffectPropSupportedPixelDepths =
    "OfxImageEffectPropSupportedPixelDepths";
inline constexpr const char* kOfxImageEffectPropSupportedComponents =
    "OfxImageEffectPropSupportedComponents";
inline constexpr const char* kOfxImageEffectPropSupportsTiles = "OfxImageEffectPropSupportsTiles";
inline constexpr const char* kOfxImageEffectPropClipPreferencesSlaveParam =
    "OfxImageEffectPropClipPreferencesSlaveParam";
inline constexpr const char* kOfxImageEffectPropSupportsMultiResolution =
    "OfxImageEffectPropSupportsMultiResolution";
inline constexpr const char* kOfxImageEffectPluginPropSingleInstance =
    "OfxImageEffectPluginPropSingleInstance";
inline constexpr const char* kOfxImageEffectPluginPropHostFrameThreading =
    "OfxImageEffectPluginPropHostFrameThreading";
inline constexpr const char* kOfxImageEffectPropTemporalClipAccess =
    "OfxImageEffectPropTemporalClipAccess";
inline constexpr const char* kOfxImageEffectPropSupportsMultipleClipDepths =
    "OfxImageEffectPropMultipleClipDepths";
inline constexpr const char* kOfxImageEffectPropSupportsMultipleClipPARs =
    "OfxImageEffectPropSupportsMultipleClipPARs";
inline constexpr const char* kOfxImageEffectPluginPropFieldRenderTwiceAlways =
    "OfxImageEffectPluginPropFieldRenderTwiceAlways";
inline constexpr const char* kOfxImageEffectPropContext = "OfxImageEffectPropContext";
inline constexpr const char* kOfxImageEffectPropProjectSize = "OfxImageEffectPropProjectSize";
inline constexpr const char* kOfxImageEffectPropProjectPixelAspectRatio =
    "OfxImageEffectPropPixelAspectRatio";
inline constexpr const char* kOfxImageEffectHostPropIsBackground =
    "OfxImageEffectHostPropIsBackground";
inline constexpr const char* kOfxImageEffectPropSupportsOverlays =
    "OfxImageEffectPropSupportsOverlays";

// Clip properties.
inline constexpr const char* kOfxImageClipPropOptional = "OfxImageClipPropOptional";
inline constexpr const char* kOfxImageClipPropIsMask = "OfxImageClipPropIsMask";
inline constexpr const char* kOfxImageClipPropConnected = "OfxImageClipPropConnected";
inline constexpr const char* kOfxImageEffectPropPixelDepth = "OfxImageEffectPropPixelDepth";
inline constexpr const char* kOfxImageEffectPropComponents = "OfxImageEffectPropComponents";
inline constexpr const char* kOfxImageEffectPropPreMultiplication =
    "OfxImageEffectPropPreMultiplication";
inline constexpr const char* kOfxImageClipPropUnmappedComponents =
    "OfxImageClipPropUnmappedComponents";
inline constexpr const char* kOfxImageClipPropFieldExtraction = "OfxImageClipPropFieldExtraction";

// Image properties.
inline constexpr const char* kOfxImagePropData = "OfxImagePropData";
inline constexpr const char* kOfxImagePropBounds = "OfxImagePropBounds";
inline constexpr const char* kOfxImagePropRegionOfDefinition = "OfxImagePropRegionOfDefinition";
inline constexpr const char* kOfxImagePropRowBytes = "OfxImagePropRowBytes";
inline constexpr const char* kOfxImagePropPixelAspectRatio = "OfxImagePropPixelAspectRatio";
inline constexpr const char* kOfxImagePropField = "OfxImagePropField";

// Action arguments.
inline constexpr const char* kOfxImageEffectPropRenderScale = "OfxImageEffectPropRenderScale";
inline constexpr const char* kOfxImageEffectPropRenderWindow = "OfxImageEffectPropRenderWindow";
inline constexpr const char* kOfxImageEffectPropFieldToRender = "OfxImageEffectPropFieldToRender";
inline constexpr const char* kOfxImageEffectPropRegionOfDefinition =
    "OfxImageEffectPropRegionOfDefinition";
inline constexpr const char* kOfxImageEffectPropRegionOfInterest =
    "OfxImageEffectPropRegionOfInterest";
inline constexpr const char* kOfxImageEffectPropFrameRange = "OfxImageEffectPropFrameRange";
inline constexpr const char* kOfxImageEffectPropFrameStep = "OfxImageEffectPropFrameStep";
inline constexpr const char* kOfxImageEffectPropSequentialRenderStatus =
    "OfxImageEffectPropSequentialRenderStatus";
inline constexpr const char* kOfxImageEffectPropInteractiveRenderStatus =
    "OfxImageEffectPropInteractiveRenderStatus";
inline constexpr const char* kOfxImageEffectPropRenderQualityDraft =
    "OfxImageEffectPropRenderQualityDraft";

// Per-clip out-arguments of GetClipPreferences and GetRegionsOfInterest: prefix + clip name.
inline constexpr const char* kOfxImageClipPropComponentsPrefix = "OfxImageClipPropComponents_";
inline constexpr const char* kOfxImageClipPropDepthPrefix = "OfxImageClipPropDepth_";
inline constexpr const char* kOfxImageClipPropParPrefix = "OfxImageClipPropPAR_";
inline constexpr const char* kOfxImageClipPropRoIPrefix = "OfxImageClipPropRoI_";

}  // namespace crease::ofx
