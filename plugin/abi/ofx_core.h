// SPDX-License-Identifier: Apache-2.0
#pragma once

// The project's own declarations of the OpenFX C ABI (OpenFX 1.4, x86-64 Linux): the core types,
// the plug-in entry points and the generic suites (property, memory, multithread, message).
// Written from the facts of the specification (ofxCore.h, ofxProperty.h, ofxMemory.h,
// ofxMultiThread.h, ofxMessage.h as the OpenFX programming reference describes them): member
// order, argument types and string values must match the host's exactly, so each struct below
// lists its members in the specification's order. The image-effect and parameter suites are in
// plugin/abi/ofx_image_effect.h and plugin/abi/ofx_param.h.

#include <cstddef>

namespace crease::ofx {

// Handles are pointers to structs the host defines and the plug-in never looks inside.
struct OfxPropertySetStruct;
using OfxPropertySetHandle = OfxPropertySetStruct*;
struct OfxMutex;
using OfxMutexHandle = OfxMutex*;

using OfxStatus = int;
using OfxTime = double;

/// Integer rectangle, half-open [x1, x2) × [y1, y2), y up (pixel coordinates).
struct OfxRectI {
  int x1, y1, x2, y2;
};
/// Double rectangle, y up (canonical coordinates for regions of definition and interest).
struct OfxRectD {
  double x1, y1, x2, y2;
};
struct OfxPointD {
  double x, y;
};
struct OfxRangeD {
  double min, max;
};

// Status codes (ofxCore.h).
inline constexpr OfxStatus kOfxStatOK = 0;
inline constexpr OfxStatus kOfxStatFailed = 1;
inline constexpr OfxStatus kOfxStatErrFatal = 2;
inline constexpr OfxStatus kOfxStatErrUnknown = 3;
inline constexpr OfxStatus kOfxStatErrMissingHostFeature = 4;
inline constexpr OfxStatus kOfxStatErrUnsupported = 5;
inline constexpr OfxStatus kOfxStatErrExists = 6;
inline constexpr OfxStatus kOfxStatErrFormat = 7;
inline constexpr OfxStatus kOfxStatErrMemory = 8;
inline constexpr OfxStatus kOfxStatErrBadHandle = 9;
inline constexpr OfxStatus kOfxStatErrBadIndex = 10;
inline constexpr OfxStatus kOfxStatErrValue = 11;
inline constexpr OfxStatus kOfxStatReplyYes = 12;
inline constexpr OfxStatus kOfxStatReplyNo = 13;
inline constexpr OfxStatus kOfxStatReplyDefault = 14;

extern "C" {

/// What the host hands the plug-in through setHost: its property set and the suite fetcher
/// (which returns null for a suite or version it lacks).
struct OfxHost {
  OfxPropertySetHandle host;
  const void* (*fetchSuite)(OfxPropertySetHandle host, const char* suiteName, int suiteVersion);
};

using OfxPluginEntryPoint = OfxStatus(const char* action, const void* handle,
                                      OfxPropertySetHandle inArgs, OfxPropertySetHandle outArgs);

/// One plug-in of the binary, as OfxGetPlugin returns it.
struct OfxPlugin {
  const char* pluginApi;  ///< "OfxImageEffectPluginAPI"
  int apiVersion;         ///< 1
  const char* pluginIdentifier;
  unsigned int pluginVersionMajor;
  unsigned int pluginVersionMinor;
  void (*setHost)(OfxHost* host);
  OfxPluginEntryPoint* mainEntry;
};

/// "OfxPropertySuite" version 1.
struct OfxPropertySuiteV1 {
  OfxStatus (*propSetPointer)(OfxPropertySetHandle, const char* property, int index, void* value);
  OfxStatus (*propSetString)(OfxPropertySetHandle, const char* property, int index,
                             const char* value);
  OfxStatus (*propSetDouble)(OfxPropertySetHandle, const char* property, int index, double value);
  OfxStatus (*propSetInt)(OfxPropertySetHandle, const char* property, int index, int value);
  OfxStatus (*propSetPointerN)(OfxPropertySetHandle, const char* property, int count,
                               void* const* value);
  OfxStatus (*propSetStringN)(OfxPropertySetHandle, const char* property, int count,
                              const char* const* value);
  OfxStatus (*propSetDoubleN)(OfxPropertySetHandle, const char* property, int count,
                              const double* value);
  OfxStatus (*propSetIntN)(OfxPropertySetHandle, const char* property, int count, const int* value);
  OfxStatus (*propGetPointer)(OfxPropertySetHandle, const char* property, int index, void** value);
  OfxStatus (*propGetString)(OfxPropertySetHandle, const char* property, int index, char** value);
  OfxStatus (*propGetDouble)(OfxPropertySetHandle, const char* property, int index, double* value);
  OfxStatus (*propGetInt)(OfxPropertySetHandle, const char* property, int index, int* value);
  OfxStatus (*propGetPointerN)(OfxPropertySetHandle, const char* property, int count, void** value);
  OfxStatus (*propGetStringN)(OfxPropertySetHandle, const char* property, int count, char** value);
  OfxStatus (*propGetDoubleN)(OfxPropertySetHandle, const char* property, int count, double* value);
  OfxStatus (*propGetIntN)(OfxPropertySetHandle, const char* property, int count, int* value);
  OfxStatus (*propReset)(OfxPropertySetHandle, const char* property);
  OfxStatus (*propGetDimension)(OfxPropertySetHandle, const char* property, int* count);
};

/// "OfxMemorySuite" version 1.
struct OfxMemorySuiteV1 {
  OfxStatus (*memoryAlloc)(void* handle, std::size_t nBytes, void** allocatedData);
  OfxStatus (*memoryFree)(void* allocatedData);
};

using OfxThreadFunctionV1 = void(unsigned int threadIndex, unsigned int threadMax, void* customArg);

/// "OfxMultiThreadSuite" version 1.
struct OfxMultiThreadSuiteV1 {
  OfxStatus (*multiThread)(OfxThreadFunctionV1* func, unsigned int nThreads, void* customArg);
  OfxStatus (*multiThreadNumCPUs)(unsigned int* nCPUs);
  OfxStatus (*multiThreadIndex)(unsigned int* threadIndex);
  int (*multiThreadIsSpawnedThread)(void);
  OfxStatus (*mutexCreate)(OfxMutexHandle* mutex, int lockCount);
  OfxStatus (*mutexDestroy)(OfxMutexHandle mutex);
  OfxStatus (*mutexLock)(OfxMutexHandle mutex);
  OfxStatus (*mutexUnLock)(OfxMutexHandle mutex);
  OfxStatus (*mutexTryLock)(OfxMutexHandle mutex);
};

/// "OfxMessageSuite" version 1 (version 2 adds the persistent messages after this member).
struct OfxMessageSuiteV1 {
  OfxStatus (*message)(void* handle, const char* messageType, const char* messageId,
                       const char* format, ...);
};
struct OfxMessageSuiteV2 {
  OfxStatus (*message)(void* handle, const char* messageType, const char* messageId,
                       const char* format, ...);
  OfxStatus (*setPersistentMessage)(void* handle, const char* messageType, const char* messageId,
                                    const char* format, ...);
  OfxStatus (*clearPersistentMessage)(void* handle);
};

}  // extern "C"

// The layout hosts compile against (x86-64: 8-byte pointers).
static_assert(sizeof(OfxHost) == 16);
static_assert(sizeof(OfxPlugin) == 48 && offsetof(OfxPlugin, pluginVersionMajor) == 24 &&
              offsetof(OfxPlugin, setHost) == 32 && offsetof(OfxPlugin, mainEntry) == 40);
static_assert(sizeof(OfxPropertySuiteV1) == 18 * sizeof(void*));
static_assert(sizeof(OfxMultiThreadSuiteV1) == 9 * sizeof(void*));

// Suite names.
inline constexpr const char* kOfxPropertySuite = "OfxPropertySuite";
inline constexpr const char* kOfxMemorySuite = "OfxMemorySuite";
inline constexpr const char* kOfxMultiThreadSuite = "OfxMultiThreadSuite";
inline constexpr const char* kOfxMessageSuite = "OfxMessageSuite";

// Generic actions (ofxCore.h): each string is the macro's name without its leading k.
inline constexpr const char* kOfxActionLoad = "OfxActionLoad";
inline constexpr const char* kOfxActionUnload = "OfxActionUnload";
inline constexpr const char* kOfxActionDescribe = "OfxActionDescribe";
inline constexpr const char* kOfxActionCreateInstance = "OfxActionCreateInstance";
inline constexpr const char* kOfxActionDestroyInstance = "OfxActionDestroyInstance";
inline constexpr const char* kOfxActionPurgeCaches = "OfxActionPurgeCaches";

// Generic properties.
inline constexpr const char* kOfxPropType = "OfxPropType";
inline constexpr const char* kOfxPropName = "OfxPropName";
inline constexpr const char* kOfxPropLabel = "OfxPropLabel";
inline constexpr const char* kOfxPropShortLabel = "OfxPropShortLabel";
inline constexpr const char* kOfxPropLongLabel = "OfxPropLongLabel";
inline constexpr const char* kOfxPropTime = "OfxPropTime";
inline constexpr const char* kOfxPropIsInteractive = "OfxPropIsInteractive";
inline constexpr const char* kOfxPropInstanceData = "OfxPropInstanceData";
inline constexpr const char* kOfxPropPluginDescription = "OfxPropPluginDescription";
inline constexpr const char* kOfxPropVersion = "OfxPropVersion";
inline constexpr const char* kOfxPropVersionLabel = "OfxPropVersionLabel";
inline constexpr const char* kOfxPropAPIVersion = "OfxPropAPIVersion";

// Message types (ofxMessage.h).
inline constexpr const char* kOfxMessageFatal = "OfxMessageFatal";
inline constexpr const char* kOfxMessageError = "OfxMessageError";
inline constexpr const char* kOfxMessageWarning = "OfxMessageWarning";
inline constexpr const char* kOfxMessageMessage = "OfxMessageMessage";
inline constexpr const char* kOfxMessageLog = "OfxMessageLog";

}  // namespace crease::ofx
