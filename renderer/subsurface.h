// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>

#include <Eigen/Core>

#include "renderer/embree_scene.h"
#include "renderer/rgb.h"
#include "renderer/sampling.h"

namespace crease::renderer {

/// Skin's subsurface scattering: a volumetric random walk inside the mesh (the approach of
/// Chiang, Kutz & Burley, "Practical and controllable subsurface scattering for production path
/// tracing", SIGGRAPH 2016 talk), chosen because it is simple and correct for any shape — no
/// diffusion profile, no planar assumption — with the mesh as the medium's boundary.
///
/// The medium: isotropic scattering, an extinction σt = 1 / mean free path per channel, and a
/// per-channel single-scattering albedo α chosen so that a semi-infinite slab's
/// multiple-scattering albedo is the material's albedo A (Chiang et al.'s fit, which depends on
/// A alone: α = 1 − (4.09712 + 4.20863 A − √(9.59217 + 41.6808 A + 17.7126 A²))²). Entry and
/// exit are diffuse transmissions (cosine-distributed, scaled by 1 − F), so the overall albedo
/// is close to, not exactly, A.
///
/// Channels with different σt (red going further than blue) share one walk, steered by one
/// channel's medium chosen uniformly for the whole walk (the hero-wavelength idea of Wilkie et
/// al., "Hero wavelength spectral sampling", EGSR 2014, for three channels), and every channel
/// takes the one-sample balance-heuristic weight of that choice over the whole path (spectral
/// MIS): f_k / mean_j q_j, with q_j = Π_i p_j(s_i) the density of the walk's flights under
/// channel j's medium (p_j(s) = σt_j e^(−σt_j s) for a flight that scatters, e^(−σt_j t) for the
/// last one, which reaches the surface at t) and f_k = α_k^n q_k its contribution for channel k
/// after n scatterings. Each channel's weight is at most 3 α_k^n, however long the walk: a
/// weight per flight instead would multiply, up to 3^n. With one σt for all channels the walk
/// is the grey one: throughput × α per scattering.
///
/// Limits: the mesh must be closed (a walk that leaves through a hole is lost, darkening
/// open edges), and a walk ends after 256 scattering events (absorbed: a bias below 1e-3 for
/// A ≤ 0.9).
Rgb single_scattering_albedo(const Rgb& albedo);

/// Walks from `origin` (just inside the surface) along unit `direction` through a medium of
/// per-channel extinction `sigma_t` (> 0, per world unit) and single-scattering albedo `alpha`;
/// `throughput` takes each event's weight (above). Returns where the walk reaches the surface
/// (with the ray direction it arrived along in `direction`), or nothing when it ran out of
/// events.
std::optional<Hit> subsurface_walk(const EmbreeScene& scene, Eigen::Vector3f origin,
                                   Eigen::Vector3f& direction, const Rgb& sigma_t, const Rgb& alpha,
                                   SampleStream& random, Rgb& throughput);

}  // namespace crease::renderer
