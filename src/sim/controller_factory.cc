#include "sim/controller_factory.h"

#include <stdexcept>

#include "core/engine/posture.h"
#include "sim/engine_controller.h"
#include "sim/excite_controller.h"
#include "sim/stand_controller.h"

namespace lipmwalk::sim {

const std::vector<std::string>& ControllerNames() {
  static const std::vector<std::string> kNames = {"walk", "stand", "excite"};
  return kNames;
}

ControllerSetup MakeController(const Scenario& scenario, const Simulator& sim) {
  if (scenario.controller == "stand") {
    const StandPosture posture =
        ComputeStandPosture(sim.model(), sim.index(), sim.robot_data(), StandPostureSpec{});
    ControllerSetup setup;
    setup.initial_posture = posture.q;
    setup.initial_stiffness = StandStiffness();
    setup.controller =
        std::make_unique<StandController>(setup.initial_posture, setup.initial_stiffness);
    return setup;
  }
  if (scenario.controller == "excite") {
    const StandPosture posture =
        ComputeStandPosture(sim.model(), sim.index(), sim.robot_data(), StandPostureSpec{});
    ControllerSetup setup;
    setup.initial_posture = posture.q;
    setup.initial_stiffness = StandStiffness();
    setup.controller = std::make_unique<ExciteController>(
        setup.initial_posture, setup.initial_stiffness, scenario.cycle_s);
    return setup;
  }
  if (scenario.controller == "walk") {
    const Params params = MakeEngineParams(scenario);
    auto controller = std::make_unique<EngineController>(params);
    ControllerSetup setup;
    setup.initial_posture = FromLola(controller->engine().StandPosture());
    setup.initial_stiffness = engine::MakeStiffness(params.stiffness);
    setup.controller = std::move(controller);
    return setup;
  }
  throw std::invalid_argument("unknown controller '" + scenario.controller + "'");
}

}  // namespace lipmwalk::sim
