#pragma once
// What a run refuses before it settles or steps, and `ibdem check` refuses
// the same way (exit 2): probe ids beyond the particle count, a memory
// estimate above the machine's memory, a body whose solid fills the domain.
// (The trial insertion itself is scene_particles, simulation.hpp.)
#include <cstddef>
#include <vector>

#include "ibdem/ibm/periodic_images.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

// Bytes a run of n particles (and the scene's gas cells) needs, from the
// measured 0.55 kB per particle (W1 tiled to 3.6e5) and 0.77 kB per gas
// cell (256^3: 12.9 GB), with a 20 % margin.
double memory_estimate(const Scene& s, std::size_t n_particles);

// Physical memory of the machine in bytes (0 if unknown).
double machine_memory();

// Refuses a scene whose memory estimate (the inserted counts; particle
// files are not read for it) exceeds the machine's memory; before insertion.
void refuse_memory(const Scene& s);

// Refuses a body whose solid fills the whole domain; before insertion.
template <int D>
void refuse_filling_bodies(const Scene& s, const std::vector<RigidBody<D>>& bodies, const PeriodicFrame<D>& frame);

// After insertion: probes that name particles that do not exist.
template <int D>
void refuse_static(const Scene& s, std::size_t n_particles);

}  // namespace ibdem
