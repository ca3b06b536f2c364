#include "granflow/solvers/two_phase/modules/registry.hpp"

#include <functional>

#include "granflow/solvers/two_phase/modules/coulomb_slip_walls.hpp"
#include "granflow/solvers/two_phase/modules/gate.hpp"
#include "granflow/solvers/two_phase/modules/granular_wall_stress.hpp"
#include "granflow/solvers/two_phase/modules/porous_drag.hpp"

namespace granflow {

namespace {
struct ModuleEntry {
  const char* name;
  std::function<bool(const TwoPhaseParts&)> wanted;
  std::function<std::unique_ptr<TwoPhaseModule>(const TwoPhaseParts&)> make;
};

const std::vector<ModuleEntry>& moduleTable() {
  static const std::vector<ModuleEntry> table{
      {"gate", [](const TwoPhaseParts& p) { return p.state.config.gate.has_value(); },
       [](const TwoPhaseParts& p) { return std::make_unique<GateModule>(p.state); }},
      {"coulomb_slip_walls",
       [](const TwoPhaseParts& p) { return CoulombSlipWalls::wanted(p.state.config); },
       [](const TwoPhaseParts& p) {
         return std::make_unique<CoulombSlipWalls>(p.state, p.viscous, p.splitting);
       }},
      {"granular_wall_stress",
       [](const TwoPhaseParts& p) { return GranularWallStressModule::wanted(p.state); },
       [](const TwoPhaseParts& p) {
         return std::make_unique<GranularWallStressModule>(p.state, p.viscous);
       }},
      {"porous_drag", [](const TwoPhaseParts& p) { return p.state.porous != nullptr; },
       [](const TwoPhaseParts& p) { return std::make_unique<PorousDrag>(p.state, p.projection); }},
  };
  return table;
}
}  // namespace

std::vector<std::unique_ptr<TwoPhaseModule>> caseModules(const TwoPhaseParts& parts) {
  std::vector<std::unique_ptr<TwoPhaseModule>> modules;
  for (const ModuleEntry& entry : moduleTable())
    if (entry.wanted(parts)) modules.push_back(entry.make(parts));
  return modules;
}

}  // namespace granflow
