#include "ibdem/app/report.hpp"

#include <filesystem>
#include <fstream>

#include "ibdem/io/json.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

std::string limits_json(const std::vector<StepLimit>& limits) {
  std::vector<std::string> items;
  for (const auto& l : limits)
    items.push_back(Json::Object()
                        .str("name", l.name)
                        .num("limit", l.limit)
                        .num("used", l.used)
                        .add("hard", l.hard ? "true" : "false")
                        .str("detail", l.detail)
                        .dump(4));
  return Json::array(items);
}

template <int D>
std::string vec_json(const Vec<D>& v) {
  std::vector<std::string> c;
  for (int a = 0; a < D; ++a) c.push_back(Json::number(v[a]));
  return Json::array(c);
}

}  // namespace

template <int D>
void write_report(const std::string& dir, const Scene& s, const Simulation<D>& sim, const RunOutputs<D>& out,
                  const RunRecord& rec) {
  const GasSolver<D>* gas = sim.gas();
  const bool dem = sim.has_particles();
  const double dt = sim.dem_time_step(), sim_time = static_cast<double>(rec.step) * dt;
  std::vector<std::string> warnings = rec.warnings;
  const DemTimings tm = dem ? sim.dem().timings() : DemTimings{};
  const OutputTimings& ot = out.timings();
  Json::Object timings;
  timings.num("setup", rec.setup_wall).num("contacts", tm.contacts).num("neighbor", tm.neighbor)
      .num("integration", tm.integration).num("probes", ot.probes);
  const GasRunStats& gst = sim.gas_stats();
  Json::Object gas_json;
  if (gas) {
    timings.num("coupling", gst.coupling_seconds).num("gas", gst.gas_seconds);
    const auto& gt = gas->timings();
    Json::Object gas_phases;
    gas_phases.num("momentum", gt.momentum).num("assembly", gt.assembly).num("linear_solver", gt.linear)
        .num("update", gt.update);
    timings.add("gas_phases", gas_phases.dump(4));
    const double n = gst.steps ? static_cast<double>(gst.steps) : 1.0;
    const bool multigrid = s.gas->solver.linear_solver == LinearSolverKind::Multigrid;
    gas_json.integer("steps", static_cast<std::int64_t>(gst.steps))
        .str("linear_solver", multigrid ? "multigrid (hypre PFMG + BiCGSTAB)" : "bicgstab (diagonal preconditioner)")
        .str("viscous", s.gas->solver.implicit_viscous ? "implicit" : "explicit")
        .num("simple_iterations_mean", gst.simple_iterations / n)
        .integer("simple_iterations_max", gst.max_simple_iterations)
        .num("linear_iterations_mean", gst.linear_iterations / n)
        .num("viscous_iterations_mean", gst.viscous_iterations / n)
        .integer("linear_fallbacks", static_cast<std::int64_t>(gas->linear_fallbacks()))
        .num("residual_max", gst.max_residual)
        .integer("unconverged_steps", static_cast<std::int64_t>(gst.unconverged))
        .num("cfl_max", gst.max_cfl)
        .num("mass_initial", rec.gas_mass0)
        .num("mass_final", sim.gas_view()->total_mass());  // the whole grid's (gathered when divided)
    if (s.gas->has_drive()) gas_json.num("drive_pressure_gradient", gas->drive_gradient());
    if (const auto* c = sim.coupling()) {  // cells held at the 0.05 floor, at worst in one gas step of this run
      gas_json.integer("void_fraction_floor_cells_max", static_cast<std::int64_t>(c->max_floored_cells()));
      if (sim.ibm()) gas_json.integer("real_void_fraction_floor_cells_max", static_cast<std::int64_t>(c->max_real_floored_cells()));
    }
    if (gst.unconverged > 0)
      warnings.push_back(std::to_string(gst.unconverged) + " gas steps ended the SIMPLE loop above [gas] tolerance " +
                         "(largest residual " + std::to_string(gst.max_residual) + "); raise max_iterations");
  }
  if (out.writes_frames()) timings.num("output", ot.frames);
  if (ot.checkpoint_count) timings.num("checkpoint", ot.checkpoints);
  std::vector<std::string> bodies_json;
  if (!sim.bodies().empty()) {
    const double ibm_seconds = sim.ibm() ? sim.ibm()->update_seconds() : 0.0;
    timings.num("bodies", sim.body_seconds() + ibm_seconds);
    for (const auto& b : sim.bodies()) {
      Json::Object bo;
      bo.str("name", b.name()).str("shape", b.shape().describe()).add("centre", vec_json<D>(b.center()))
          .add("velocity", vec_json<D>(b.velocity())).add("force_gas", vec_json<D>(b.gas_force))
          .add("force_contact", vec_json<D>(b.contact_force));
      if (b.is_free()) bo.num("mass", b.mass());
      bodies_json.push_back(bo.dump(4));
    }
  }
  Json::Object probes_json;
  for (const auto& p : out.probes()) {
    Json::Object po;
    for (const auto& [k, v] : p->summary()) po.num(k, v);
    probes_json.add(p->spec().name, po.dump(4));
  }
  std::vector<std::string> warn_json;
  for (const auto& w : warnings) warn_json.push_back(Json::quote(w));
  const SetupReport& su = sim.setup();
  Json::Object setup;
  setup.integer("settle_steps", static_cast<std::int64_t>(su.settle_steps))
      .num("settle_time", su.settle_time)
      .num("settle_wall_seconds", su.settle_wall)
      .integer("relax_steps", static_cast<std::int64_t>(su.relax_steps))
      .num("overlap_initial", su.overlap_initial)
      .num("overlap_relaxed", su.overlap_relaxed);
  const double steps_run = static_cast<double>(rec.step - rec.step0);
  Json::Object r;
  r.str("scene", s.name)
      .str("status", rec.status)
      .num("sim_time", sim_time)
      .num("wall_seconds", rec.wall)
      .num("loop_wall_seconds", rec.loop_wall)
      .integer("dem_steps", static_cast<std::int64_t>(rec.step))
      .integer("dem_steps_this_run", static_cast<std::int64_t>(rec.step - rec.step0))
      .integer("gas_steps", static_cast<std::int64_t>(gst.steps))
      .num("dem_time_step", dt);
  if (gas) r.num("gas_time_step", gas->dt()); else r.null("gas_time_step");
  r.integer("particles", static_cast<std::int64_t>(sim.particle_count()))
      .integer("cells", gas ? static_cast<std::int64_t>(gas->grid().cells) : 0)
      .num("particle_steps_per_second", rec.loop_wall > 0 ? sim.particle_count() * steps_run / rec.loop_wall : 0);
  if (rec.resumed) r.num("resumed_from", static_cast<double>(rec.step0) * dt); else r.null("resumed_from");
  if (out.checkpoint_time() >= 0) r.num("checkpoint_time", out.checkpoint_time()); else r.null("checkpoint_time");
  // Relative change of the gas mass where no gas crosses the boundary.
  if (gas && rec.gas_closed) r.num("gas_mass_drift", (gas->total_mass() - rec.gas_mass0) / rec.gas_mass0);
  else r.null("gas_mass_drift");
  r.integer("threads", rec.threads)
      .integer("ranks", sim.ranks())
      .integer("frames", static_cast<std::int64_t>(out.frames()))
      .integer("neighbor_builds", dem ? sim.dem().neighbor_builds() : 0)
      .integer("listed_pairs", dem ? static_cast<std::int64_t>(sim.listed_pairs()) : 0)
      .integer("active_contacts", dem ? static_cast<std::int64_t>(sim.active_contacts()) : 0)
      .num("kinetic_energy_final", dem ? sim.kinetic_energy() : 0.0)
      .add("setup", setup.dump(2))
      .add("timings", timings.dump(2))
      .add("warnings", Json::array(warn_json))
      .add("stability", limits_json(rec.limits))
      .add("probes", probes_json.dump(2));
  if (gas) r.add("gas", gas_json.dump(2));
  if (!bodies_json.empty()) r.add("bodies", Json::array(bodies_json));
  if (!rec.message.empty()) r.str("error", rec.message);
  const std::string path = (std::filesystem::path(dir) / "report.json").string();
  std::ofstream rep(path);
  rep << r.dump() << "\n";
  rep.close();
  if (!rep) throw RunError(path + ": cannot write the report" + os_reason());
}

template void write_report<2>(const std::string&, const Scene&, const Simulation<2>&, const RunOutputs<2>&,
                              const RunRecord&);
template void write_report<3>(const std::string&, const Scene&, const Simulation<3>&, const RunOutputs<3>&,
                              const RunRecord&);

}  // namespace ibdem
