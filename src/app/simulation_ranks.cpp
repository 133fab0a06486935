// A simulation on several MPI ranks (issue 19, simulation.hpp distribute /
// gather): the DEM divided into slabs; the outputs read a gathered view on
// rank 0.
#include <malloc.h>

#include <algorithm>
#include <sstream>

#include "ibdem/app/simulation.hpp"
#include "ibdem/app/rank_plan.hpp"
#include "ibdem/parallel/slab_split.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

template <int D>
std::optional<SlabSplit> Simulation<D>::plan_ranks(const Particles<D>& p, const StateReader*) {
  const int n = mpi_ranks();
  if (n == 1) return std::nullopt;
  RankPlan plan = plan_rank_slabs<D>(s_, p, n);  // what check --ranks N says and refuses
  ranks_ = n;
  decomposition_ = plan.said;  // the counts follow once the DEM has its slabs (simulation.cpp)
  return plan.split;
}

template <int D>
double Simulation<D>::all_max(double x) const {
  return ranks_ > 1 ? dem_->halo()->max(x) : x;
}

template <int D>
double Simulation<D>::all_sum(double x) const {
  return ranks_ > 1 ? dem_->halo()->sum(x) : x;
}

template <int D>
void Simulation<D>::gather(bool checkpoint) {
  if (ranks_ == 1) return;
  if (!dem_) {  // the gas alone: every rank's slab onto rank 0's whole grid (all of it for a checkpoint)
    if (gas_) gas_->gather_to(gas_out_.get(), checkpoint);
    if (gas_halo_ && ibm_) cell_alpha_out_ = gas_halo_->gather(ibm_->cell_alpha());
    return;
  }
  if (pieces_) throw RunError("a gather while the last checkpoint's pieces are still served (a bug)");
  if (gas_) gas_->gather_to(gas_out_.get(), checkpoint);  // the slabs onto rank 0's whole grid
  if (gas_halo_ && ibm_) cell_alpha_out_ = gas_halo_->gather(ibm_->cell_alpha());
  const DemSolver<D>& dem = *dem_;
  const std::size_t n = dem.owned();
  const int wf = s_.output.contact_force ? D : 0, wz = s_.output.coordination_number ? 1 : 0;
  const int width = wf + wz;
  std::vector<double> extra;
  if (width > 0) {
    extra.reserve(n * width);
    std::vector<Vec<D>> fc;
    std::vector<int> z;
    if (wf) fc = dem.contact_force_sum();
    if (wz) z = dem.coordination_numbers();
    for (std::size_t i = 0; i < n; ++i) {
      if (wf)
        for (int k = 0; k < D; ++k) extra.push_back(fc[i][k]);
      if (wz) extra.push_back(z[i]);
    }
  }
  const ParticleHalo<D>& halo = *dem.halo();
  halo.gather_to_root(dem.particles(), n, extra, width, gathered_, gathered_extra_);
  gathered_count_ = gathered_.size();
  gathered_any_ = true;
  gathered_width_ = width;
  gathered_loads_ = dem.total_wall_loads();
  gather_health();
  if (!checkpoint) return;
  // The checkpoint's rows and pair springs stay where they are: rank 0
  // fetches them in pieces while it writes (save_dem_gathered).
  pieces_ = std::make_unique<CheckpointPieces<D>>(dem);
  if (halo.rank() == 0) return;
  pieces_->serve();
  pieces_.reset();
}

template <int D>
void Simulation<D>::close_checkpoint() {
  if (!pieces_) return;
  pieces_->end();
  pieces_.reset();
}

template <int D>
void Simulation<D>::release_gathered() {
  if (ranks_ == 1) return;
  close_checkpoint();
  if (!gathered_any_) return;
  gathered_any_ = false;
  gathered_ = Particles<D>();
  std::vector<double>().swap(gathered_extra_);
  malloc_trim(0);  // glibc keeps freed heap otherwise
}

template <int D>
void Simulation<D>::gather_health() {
  if (ranks_ == 1 || !dem_) return;
  const DemSolver<D>& dem = *dem_;
  const ParticleHalo<D>& halo = *dem.halo();
  gathered_ke_ = halo.sum(dem.kinetic_energy());
  gathered_overlap_ = halo.max(dem.max_overlap_ratio());
  gathered_contacts_ = halo.sum(static_cast<std::uint64_t>(dem.active_contacts()));
  gathered_pairs_ = halo.sum(static_cast<std::uint64_t>(dem.listed_pairs()));
}

template <int D>
void Simulation<D>::save_dem_gathered(StateWriter& w) const {
  if (!pieces_) throw RunError("a checkpoint on several ranks needs gather(true) first (a bug)");
  dem_->save_gathered(w, *pieces_, gathered_loads_);
}

template <int D>
const std::vector<WallLoad<Vec<D>>>& Simulation<D>::wall_loads() const {
  return ranks_ > 1 ? gathered_loads_ : dem_->wall_loads();
}

template <int D>
double Simulation<D>::kinetic_energy() const {
  return ranks_ > 1 ? gathered_ke_ : dem_->kinetic_energy();
}

template <int D>
std::size_t Simulation<D>::active_contacts() const {
  return ranks_ > 1 ? gathered_contacts_ : dem_->active_contacts();
}

template <int D>
std::size_t Simulation<D>::listed_pairs() const {
  return ranks_ > 1 ? gathered_pairs_ : dem_->listed_pairs();
}

template <int D>
double Simulation<D>::max_overlap_ratio() const {
  return ranks_ > 1 ? gathered_overlap_ : dem_->max_overlap_ratio();
}

template <int D>
std::vector<Vec<D>> Simulation<D>::contact_force_sum() const {
  if (ranks_ == 1) return dem_->contact_force_sum();
  const int width = gathered_width_;
  std::vector<Vec<D>> f(gathered_.size(), Vec<D>::zero());
  if (!s_.output.contact_force) return f;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int k = 0; k < D; ++k) f[i][k] = gathered_extra_[i * width + k];
  return f;
}

template <int D>
std::vector<int> Simulation<D>::coordination_numbers() const {
  if (ranks_ == 1) return dem_->coordination_numbers();
  const int width = gathered_width_, at = width - 1;  // the last column
  std::vector<int> z(gathered_.size(), 0);
  if (!s_.output.coordination_number) return z;
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = static_cast<int>(gathered_extra_[i * width + at]);
  return z;
}

template std::optional<SlabSplit> Simulation<2>::plan_ranks(const Particles<2>&, const StateReader*);
template double Simulation<2>::all_max(double) const;
template double Simulation<2>::all_sum(double) const;
template void Simulation<2>::gather(bool);
template void Simulation<2>::gather_health();
template void Simulation<2>::release_gathered();
template void Simulation<2>::close_checkpoint();
template void Simulation<2>::save_dem_gathered(StateWriter&) const;
template const std::vector<WallLoad<Vec<2>>>& Simulation<2>::wall_loads() const;
template double Simulation<2>::kinetic_energy() const;
template std::size_t Simulation<2>::active_contacts() const;
template std::size_t Simulation<2>::listed_pairs() const;
template double Simulation<2>::max_overlap_ratio() const;
template std::vector<Vec<2>> Simulation<2>::contact_force_sum() const;
template std::vector<int> Simulation<2>::coordination_numbers() const;
template std::optional<SlabSplit> Simulation<3>::plan_ranks(const Particles<3>&, const StateReader*);
template double Simulation<3>::all_max(double) const;
template double Simulation<3>::all_sum(double) const;
template void Simulation<3>::gather(bool);
template void Simulation<3>::gather_health();
template void Simulation<3>::release_gathered();
template void Simulation<3>::close_checkpoint();
template void Simulation<3>::save_dem_gathered(StateWriter&) const;
template const std::vector<WallLoad<Vec<3>>>& Simulation<3>::wall_loads() const;
template double Simulation<3>::kinetic_energy() const;
template std::size_t Simulation<3>::active_contacts() const;
template std::size_t Simulation<3>::listed_pairs() const;
template double Simulation<3>::max_overlap_ratio() const;
template std::vector<Vec<3>> Simulation<3>::contact_force_sum() const;
template std::vector<int> Simulation<3>::coordination_numbers() const;

}  // namespace ibdem
