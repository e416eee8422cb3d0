#include "loadersim/live/io.hpp"

namespace loadersim {

Status SimulatedIo::start(const Simulator& sim, const Vector2& s0) {
  sim_ = &sim;
  rng_ = Rng{sim.params().seed};
  const Status st = sim.plant().rest_state(s0, x_);
  if (st != Status::kOk) return st;
  pin_ = PlantInputs{};
  pin_.valve = x_.segment<2>(state::kSpool);  // the valve starts where the rest state holds it
  return Status::kOk;
}

Status SimulatedIo::read(IoInputs& in) noexcept {
  if (!sim_) return Status::kNonFiniteInput;
  measure(*sim_, x_, pin_.supply_on, rng_, in.s_m, in.pressure_pa, in.supply_pressure_pa);
  in.spool = x_.segment<2>(state::kSpool);
  in.estop = estop;
  in.door_closed = door_closed, in.seat_belt = seat_belt, in.operator_present = operator_present;
  return Status::kOk;
}

Status SimulatedIo::write(const IoOutputs& out) noexcept {
  if (!sim_) return Status::kNonFiniteInput;
  // this sample runs on the command written last sample; the new one acts from the next
  const SimulationParams& sp = sim_->params();
  const Status st =
      step(sim_->plant(), data_, x_, pin_, sim_->controller().dt_s(), sp.plant_substeps, sp.mechanism_update, sp.integrator);
  pin_.valve = out.enable ? out.valve : Vector2::Zero();
  pin_.supply_on = out.enable || pin_.supply_on;  // the pump keeps running; a dropped enable nulls the valves
  return st;
}

}  // namespace loadersim
