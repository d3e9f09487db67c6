// SPDX-License-Identifier: Apache-2.0
// The test host's image effect suite: clips, images (converted into the layout the test asks
// for, over the region the host decided), regions of definition and abort.
#include <cmath>
#include <cstdlib>

#include "tests/ofx_host/host_state.h"

namespace crease::test::ofx_host {
namespace {

HostClip* clip_of(OfxImageClipHandle h) {
  return reinterpret_cast<HostClip*>(h);
}

OfxRectI source_pixels(const HostClip& c) {
  const Rect b = c.source.bounds();
  return {b.x0, c.top - b.y1, b.x1, c.top - b.y0};
}

OfxRectI clipped(const OfxRectI& a, const OfxRectI& b) {
  OfxRectI r{std::max(a.x1, b.x1), std::max(a.y1, b.y1), std::min(a.x2, b.x2),
             std::min(a.y2, b.y2)};
  if (r.x2 < r.x1) r.x2 = r.x1;
  if (r.y2 < r.y1) r.y2 = r.y1;
  return r;
}

OfxStatus get_property_set(OfxImageEffectHandle e, OfxPropertySetHandle* p) {
  if (!e || !p) return kOfxStatErrBadHandle;
  *p = HostEffect::from(e)->props.handle();
  return kOfxStatOK;
}

OfxStatus get_param_set(OfxImageEffectHandle e, OfxParamSetHandle* p) {
  if (!e || !p) return kOfxStatErrBadHandle;
  *p = HostEffect::from(e)->params.handle();
  return kOfxStatOK;
}

OfxStatus clip_define(OfxImageEffectHandle e, const char* name, OfxPropertySetHandle* p) {
  if (!e || !name) return kOfxStatErrBadHandle;
  auto& clips = HostEffect::from(e)->clips;
  if (clips.count(name)) return kOfxStatErrExists;
  auto c = std::make_unique<HostClip>();
  c->name = name;
  c->props.set_strings(kOfxPropType, {kOfxTypeClip});
  c->props.set_strings(kOfxPropName, {name});
  if (p) *p = c->props.handle();
  clips[name] = std::move(c);
  HostEffect::from(e)->clip_order.emplace_back(name);
  return kOfxStatOK;
}

OfxStatus clip_get_handle(OfxImageEffectHandle e, const char* name, OfxImageClipHandle* clip,
                          OfxPropertySetHandle* p) {
  if (!e || !name || !clip) return kOfxStatErrBadHandle;
  auto& clips = HostEffect::from(e)->clips;
  auto it = clips.find(name);
  if (it == clips.end()) return kOfxStatErrUnknown;
  *clip = it->second->handle();
  if (p) *p = it->second->props.handle();
  return kOfxStatOK;
}

OfxStatus clip_get_property_set(OfxImageClipHandle clip, OfxPropertySetHandle* p) {
  if (!clip || !p) return kOfxStatErrBadHandle;
  *p = clip_of(clip)->props.handle();
  return kOfxStatOK;
}

OfxStatus clip_get_image(OfxImageClipHandle handle, OfxTime, const OfxRectD* region,
                         OfxPropertySetHandle* image) {
  if (!handle || !image) return kOfxStatErrBadHandle;
  RenderContext* r = current_render();
  if (!r) return kOfxStatFailed;  // images exist only during renders here
  HostClip& c = *clip_of(handle);
  std::unique_ptr<HostImage> made;
  if (c.name == kOfxImageEffectOutputClipName) {
    made = std::make_unique<HostImage>(*r->output);
  } else {
    if (!c.connected) return kOfxStatFailed;
    OfxRectI bounds = source_pixels(c);
    // A strict host gives what the plug-in asked for in GetRegionsOfInterest and in this
    // call (and nothing beyond the input's data); a sloppy one gives the whole input.
    if (!r->sloppy) {
      auto it = r->roi.find(c.name);
      if (it != r->roi.end()) bounds = clipped(bounds, it->second);
      if (region) {
        const double s = r->scale;
        bounds = clipped(bounds,
                         {int(std::floor(region->x1 * s / c.par)), int(std::floor(region->y1 * s)),
                          int(std::ceil(region->x2 * s / c.par)), int(std::ceil(region->y2 * s))});
      }
    }
    ImageLayout layout = c.layout;
    if (r->sloppy) {
      layout.depth = r->sloppy_depth;
    } else if (auto it = r->depths.find(c.name); it != r->depths.end() && !layout.fixed_depth) {
      layout.depth = it->second;
    }
    made = std::make_unique<HostImage>(bounds, layout, c.par, r->scale);
    made->fill_from(c.source, c.top);
  }
  *image = made->handle();
  const std::lock_guard lock(host_state().mutex);
  host_state().images[*image] = std::move(made);
  return kOfxStatOK;
}

OfxStatus clip_release_image(OfxPropertySetHandle image) {
  const std::lock_guard lock(host_state().mutex);
  return host_state().images.erase(image) ? kOfxStatOK : kOfxStatErrBadHandle;
}

OfxStatus clip_get_rod(OfxImageClipHandle handle, OfxTime, OfxRectD* rod) {
  if (!handle || !rod) return kOfxStatErrBadHandle;
  const HostClip& c = *clip_of(handle);
  const double s = host_state().scale;
  if (c.name == kOfxImageEffectOutputClipName) {
    RenderContext* r = current_render();
    if (!r) return kOfxStatFailed;
    *rod = r->output_rod;
    return kOfxStatOK;
  }
  if (!c.connected) return kOfxStatFailed;
  const OfxRectI p = source_pixels(c);
  *rod = {p.x1 * c.par / s, p.y1 / s, p.x2 * c.par / s, p.y2 / s};
  return kOfxStatOK;
}

int abort_render(OfxImageEffectHandle) {
  return host_state().abort ? 1 : 0;
}

struct Memory {
  void* data;
};

OfxStatus image_memory_alloc(OfxImageEffectHandle, std::size_t n, OfxImageMemoryHandle* h) {
  if (!h) return kOfxStatErrBadHandle;
  *h = reinterpret_cast<OfxImageMemoryHandle>(new Memory{std::malloc(n)});
  return kOfxStatOK;
}
OfxStatus image_memory_free(OfxImageMemoryHandle h) {
  auto* m = reinterpret_cast<Memory*>(h);
  if (!m) return kOfxStatErrBadHandle;
  std::free(m->data);
  delete m;
  return kOfxStatOK;
}
OfxStatus image_memory_lock(OfxImageMemoryHandle h, void** p) {
  if (!h || !p) return kOfxStatErrBadHandle;
  *p = reinterpret_cast<Memory*>(h)->data;
  return kOfxStatOK;
}
OfxStatus image_memory_unlock(OfxImageMemoryHandle h) {
  return h ? kOfxStatOK : kOfxStatErrBadHandle;
}

const OfxImageEffectSuiteV1 kSuite{get_property_set,   get_param_set,         clip_define,
                                   clip_get_handle,    clip_get_property_set, clip_get_image,
                                   clip_release_image, clip_get_rod,          abort_render,
                                   image_memory_alloc, image_memory_free,     image_memory_lock,
                                   image_memory_unlock};

}  // namespace

const OfxImageEffectSuiteV1* image_effect_suite() {
  return &kSuite;
}

}  // namespace crease::test::ofx_host
